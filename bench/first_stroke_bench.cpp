// locshade-bench-first-stroke: what the first stroke of a fresh process
// costs against a warm one. Each run is a child process (this program with
// --child) with Mesa's shader cache off (MESA_SHADER_CACHE_DISABLE=true, so
// every pipeline compiles as on a first run), which opens a session on the
// scene and log (timed), applies the log's first stroke (the first stroke),
// then opens a second session on the same device and applies it again (a
// warm stroke: pipelines compiled, but pose, BVH and topology made anew, as
// for a stroke on a new frame). The parent prints medians over the runs, with
// the session's warm-up on (the product) and off (what it saves), and with
// Mesa's disk cache on and warm for comparison; and what lavapipe keeps in a
// VkPipelineCache (what a pipeline cache on disk could add on top).
// Built with the project: ./build/bench/locshade-bench-first-stroke
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_stats.h"
#include "clock.h"
#include "edit/stroke_log.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "scene/load.h"
#include "session/session.h"
#include "shaders/layout.h"
#include "shaders/rbf_eval_comp.h"

using namespace locshade;

namespace {

struct Sample {
  double openMs = 0.0, firstMs = 0.0, warmMs = 0.0;
  session::StrokeRecord first, warm;  // where the time went
};

// One measurement in this process: open, first stroke, a second session's stroke.
Sample measure(const std::string& scenePath, const std::string& logPath, bool warm) {
  edit::StrokeLog log = edit::loadStrokeLog(logPath);
  if (log.strokes.empty()) throw std::runtime_error(logPath + ": the log has no stroke");
  const edit::Stroke stroke = log.strokes.front();
  log.strokes.clear();
  const scene::Scene scene = scene::load(scenePath);
  gpu::Context context;
  session::SessionSettings settings;
  settings.warmPipelines = warm;
  Sample s;
  auto t = Clock::now();
  auto first = std::make_unique<session::Session>(context, scene, log, settings);
  s.openMs = msSince(t);
  t = Clock::now();
  s.first = first->apply(stroke);
  s.firstMs = msSince(t);
  first.reset();
  session::Session second(context, scene, log, settings);
  t = Clock::now();
  s.warm = second.apply(stroke);
  s.warmMs = msSince(t);
  return s;
}

// What the driver stores in a VkPipelineCache after making the largest of a
// session's compute pipelines (rbf_eval) through it, in bytes.
std::size_t pipelineCacheBytes() {
  gpu::Context context;
  VkPipelineCacheCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
  VkPipelineCache cache = VK_NULL_HANDLE;
  if (vkCreatePipelineCache(context.device(), &info, nullptr, &cache) != VK_SUCCESS) return 0;
  // The largest of the session's compute shaders, made with the cache.
  VkShaderModuleCreateInfo moduleInfo{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  moduleInfo.codeSize = sizeof(locshade_spv_rbf_eval_comp);
  moduleInfo.pCode = locshade_spv_rbf_eval_comp;
  VkShaderModule module = VK_NULL_HANDLE;
  vkCreateShaderModule(context.device(), &moduleInfo, nullptr, &module);
  // rbf_eval's own layout (session/rbf_pass.cpp): 4 storage buffers and its push constants.
  const gpu::PipelineLayout layout(context, 4, sizeof(gpu::layout::RbfPush),
                                   VK_SHADER_STAGE_COMPUTE_BIT);
  VkComputePipelineCreateInfo pipelineInfo{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  pipelineInfo.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  pipelineInfo.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pipelineInfo.stage.module = module;
  pipelineInfo.stage.pName = "main";
  pipelineInfo.layout = layout.handle();
  VkPipeline pipeline = VK_NULL_HANDLE;
  vkCreateComputePipelines(context.device(), cache, 1, &pipelineInfo, nullptr, &pipeline);
  std::size_t bytes = 0;
  vkGetPipelineCacheData(context.device(), cache, &bytes, nullptr);
  if (pipeline) vkDestroyPipeline(context.device(), pipeline, nullptr);
  vkDestroyShaderModule(context.device(), module, nullptr);
  vkDestroyPipelineCache(context.device(), cache, nullptr);
  return bytes;
}

// Runs this program as a child with `env` set; its one line of JSON.
nlohmann::json child(const std::string& self, const std::string& args, const std::string& env) {
  const std::string command = env + " '" + self + "' --child " + args;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run " + command);
  std::string out;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  const int status = pclose(pipe);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("child failed: " + command + "\n" + out);
  return nlohmann::json::parse(out);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "locshade-bench-first-stroke: the first stroke of a fresh process against a warm one"};
  std::string scenePath =
      std::string(LOCSHADE_SOURCE_DIR) + "/assets/LeePerrySmith/LeePerrySmith.glb";
  std::string logPath = std::string(LOCSHADE_SOURCE_DIR) + "/strokes/lee-shade-below-eye.json";
  int runs = 7;
  bool isChild = false, noWarm = false;
  app.add_option("--scene", scenePath, "the scene")->capture_default_str();
  app.add_option("--log", logPath, "a log whose first stroke is measured")->capture_default_str();
  app.add_option("--runs", runs, "fresh processes per configuration")->capture_default_str();
  app.add_flag("--child", isChild, "(internal) measure once and print JSON");
  app.add_flag("--no-warm", noWarm, "(with --child) the session's pipeline warm-up off");
  CLI11_PARSE(app, argc, argv);
  try {
    if (isChild) {
      const Sample s = measure(scenePath, logPath, !noWarm);
      const auto split = [](const session::StrokeRecord& r) {
        return nlohmann::json{
            {"pose", r.poseMs},   {"footprint", r.footprintMs}, {"constraints", r.constraintsMs},
            {"solve", r.solveMs}, {"evaluation", r.evalMs},     {"smoothing", r.smoothMs}};
      };
      std::printf("%s\n", nlohmann::json{{"open_ms", s.openMs},
                                         {"first_ms", s.firstMs},
                                         {"warm_ms", s.warmMs},
                                         {"first", split(s.first)},
                                         {"warm", split(s.warm)},
                                         {"cache_bytes", pipelineCacheBytes()}}
                              .dump()
                              .c_str());
      return 0;
    }
    const std::string self = std::filesystem::canonical("/proc/self/exe").string();
    const std::string args = "--scene '" + scenePath + "' --log '" + logPath + "'";
    const std::string cacheDir =
        std::filesystem::temp_directory_path() / "locshade-bench-mesa-cache";
    std::filesystem::remove_all(cacheDir);
    struct Config {
      const char* name;
      std::string env, extra;
      bool prime;  // one run first to fill the cache
    } configs[] = {
        {"warm-up on, no shader cache", "MESA_SHADER_CACHE_DISABLE=true", "", false},
        {"warm-up off, no shader cache", "MESA_SHADER_CACHE_DISABLE=true", " --no-warm", false},
        {"warm-up off, Mesa's disk cache warm", "MESA_SHADER_CACHE_DIR='" + cacheDir + "'",
         " --no-warm", true},
    };
    std::printf("%s, first stroke of %s; medians of %d fresh processes each\n", scenePath.c_str(),
                logPath.c_str(), runs);
    std::printf("%-38s %10s %12s %12s %8s\n", "configuration", "open ms", "first ms", "warm ms",
                "first/warm");
    std::size_t cacheBytes = 0;
    for (const Config& c : configs) {
      if (c.prime) child(self, args + c.extra, c.env);
      std::vector<double> open, first, warm;
      for (int r = 0; r < runs; ++r) {
        const nlohmann::json j = child(self, args + c.extra, c.env);
        open.push_back(j.at("open_ms"));
        first.push_back(j.at("first_ms"));
        warm.push_back(j.at("warm_ms"));
        cacheBytes = j.at("cache_bytes");
      }
      const double f = bench::median(first), w = bench::median(warm);
      std::printf("%-38s %10.1f %12.2f %12.2f %8.2f\n", c.name, bench::median(open), f, w,
                  w > 0.0 ? f / w : 0.0);
    }
    std::printf(
        "VkPipelineCache data after creating rbf_eval through it: %zu bytes (its header is "
        "32)\n",
        cacheBytes);
    std::filesystem::remove_all(cacheDir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "locshade-bench-first-stroke: %s\n", e.what());
    return 1;
  }
  return 0;
}
