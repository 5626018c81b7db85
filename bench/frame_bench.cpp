// locshade-bench-frames: frame throughput at 1280x720 (docs/performance.md,
// "Frame replay", "Scaling", "Memory"). Prints medians next to the targets:
//   per frame (deform + keyframe blend + shading terms + raster + readback)
//   <= 1.2x a bare raster of the same triangles in the same run (the yardstick),
//   a 120-frame 720p PNG replay <= 3.5 s wall, its peak RSS <= 250 MB,
// the per-frame cost for N = 30k, 100k, 300k, 1M vertices, and with --curves
// the sweep of triangles x image sizes, plotted.
//
// Every mesh gets the same two-joint skin and a 120-frame bend animation
// (written as a .glb to a temporary folder), and a stroke log with two
// intensity strokes on keyframes 0 and 119, so each frame skins (in the
// vertex stage, or through deform.comp on the A/B row), blends the keyframes
// (t changes every frame), shades, rasterises and reads back, exactly as
// locshade-replay does.
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bandwidth.h"
#include "bare_raster.h"
#include "bench_meshes.h"
#include "bench_plot.h"
#include "bench_stats.h"
#include "clock.h"
#include "edit/stroke_log.h"
#include "gpu/context.h"
#include "gpu/host_allocator.h"
#include "render/renderer.h"
#include "replay/replay.h"
#include "scene/load.h"
#include "session/session.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace locshade;
using bench::cpuMs;
using bench::median;
using nlohmann::json;

// Target: a frame within 1.2x of what lavapipe needs to draw the same
// triangles at all (the bare-raster yardstick measured in the same run);
// round 2's target was 1.5x, met at 1.39-1.45x.
constexpr double kFrameTargetRatio = 1.2;
constexpr double kReplayTargetS = 3.5;
constexpr double kRssTargetMb = 250.0;
constexpr int kShotFrames = 120;  // the animation: frames 0..119 at 24 fps
constexpr double kFps = 24.0;

struct Options {
  fs::path ogre = "/work/shared/assets/gltf/static/ogre.glb";
  fs::path replayBinary = LOCSHADE_REPLAY_BINARY;
  std::string csv;
  std::uint32_t width = 1280, height = 720;
  int frames = 120;        // timed frames per mesh
  int scalingFrames = 24;  // timed frames per scaling mesh
  int replayRuns = 3;      // timed replays (after one warm-up run)
  bool skipReplay = false, skipScaling = false, keep = false;
  std::string curvePlot;        // the triangles x sizes sweep's PNG (empty: no sweep)
  int curveFrames = 8;          // timed frames per sweep cell
  bool computeSkinning = true;  // also time each mesh with skinning through deform.comp
};

// ---- the benchmark scene: a mesh with a two-joint bend, as a .glb ----------

// GLB writer for one skinned triangle primitive: positions, normals, uint32
// indices, JOINTS_0/WEIGHTS_0, a root joint and a bend joint at the mesh's
// centre whose rotation swings +-25 degrees once over the 120 frames.
class GlbBuilder {
 public:
  // Appends a bufferView + accessor; returns the accessor index.
  int accessor(const void* data, std::size_t bytes, int componentType, const char* type,
               std::size_t count, json extra = json::object()) {
    const std::size_t offset = bin_.size();
    const auto* p = static_cast<const std::uint8_t*>(data);
    bin_.insert(bin_.end(), p, p + bytes);
    bin_.resize((bin_.size() + 3) & ~std::size_t{3}, 0);
    gltf_["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
    json a = {{"bufferView", gltf_["bufferViews"].size() - 1},
              {"componentType", componentType},
              {"type", type},
              {"count", count}};
    a.update(extra);
    gltf_["accessors"].push_back(std::move(a));
    return static_cast<int>(gltf_["accessors"].size() - 1);
  }
  json& gltf() { return gltf_; }

  void write(const fs::path& path) {
    gltf_["buffers"] = json::array({{{"byteLength", bin_.size()}}});
    std::string text = gltf_.dump();
    text.resize((text.size() + 3) & ~std::size_t{3}, ' ');
    std::ofstream out(path, std::ios::binary);
    const auto u32 = [&](std::uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
    u32(0x46546C67u);  // "glTF"
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin_.size()));
    u32(static_cast<std::uint32_t>(text.size()));
    u32(0x4E4F534Au);  // JSON
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    u32(static_cast<std::uint32_t>(bin_.size()));
    u32(0x004E4942u);  // BIN
    out.write(reinterpret_cast<const char*>(bin_.data()),
              static_cast<std::streamsize>(bin_.size()));
    if (!out) throw std::runtime_error("cannot write " + path.string());
  }

 private:
  json gltf_ = {{"asset", {{"version", "2.0"}, {"generator", "locshade-bench-frames"}}}};
  std::vector<std::uint8_t> bin_;
};

void writeRiggedGlb(const fs::path& path, const scene::Primitive& prim) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : prim.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const glm::vec3 centre = 0.5f * (lo + hi), extent = hi - lo;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
  const glm::vec3 bendAxis = axis == 2 ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
  // Weight of the bend joint: a smooth ramp over the middle fifth of the long axis.
  std::vector<std::uint16_t> joints(prim.vertexCount() * 4, 0);
  std::vector<glm::vec4> weights(prim.vertexCount());
  for (std::size_t v = 0; v < prim.vertexCount(); ++v) {
    const float t = (prim.positions[v][axis] - lo[axis]) / std::max(extent[axis], 1e-12f);
    const float w = glm::smoothstep(0.4f, 0.6f, t);
    joints[4 * v + 1] = 1;
    weights[v] = glm::vec4(1.0f - w, w, 0.0f, 0.0f);
  }
  GlbBuilder b;
  const int pos =
      b.accessor(prim.positions.data(), prim.positions.size() * 12, 5126, "VEC3",
                 prim.vertexCount(), {{"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}});
  const int nrm =
      b.accessor(prim.normals.data(), prim.normals.size() * 12, 5126, "VEC3", prim.vertexCount());
  const int idx =
      b.accessor(prim.indices.data(), prim.indices.size() * 4, 5125, "SCALAR", prim.indices.size());
  const int jnt = b.accessor(joints.data(), joints.size() * 2, 5123, "VEC4", prim.vertexCount());
  const int wgt = b.accessor(weights.data(), weights.size() * 16, 5126, "VEC4", prim.vertexCount());
  const std::vector<glm::mat4> inverseBind{glm::mat4(1.0f),
                                           glm::translate(glm::mat4(1.0f), -centre)};
  const int ibm = b.accessor(inverseBind.data(), inverseBind.size() * 64, 5126, "MAT4", 2);
  std::vector<float> times, rotations;
  for (int f = 0; f < kShotFrames; ++f) {
    times.push_back(static_cast<float>(f / kFps));
    const double angle = glm::radians(25.0) * std::sin(2.0 * M_PI * f / kShotFrames);
    const glm::quat q = glm::angleAxis(static_cast<float>(angle), bendAxis);
    rotations.insert(rotations.end(), {q.x, q.y, q.z, q.w});
  }
  const int in = b.accessor(times.data(), times.size() * 4, 5126, "SCALAR", times.size(),
                            {{"min", {times.front()}}, {"max", {times.back()}}});
  const int out = b.accessor(rotations.data(), rotations.size() * 4, 5126, "VEC4", times.size());

  json& g = b.gltf();
  g["scene"] = 0;
  g["scenes"] = json::array({{{"nodes", {0, 1}}}});
  g["nodes"] = json::array({{{"name", "mesh"}, {"mesh", 0}, {"skin", 0}},
                            {{"name", "root"}, {"children", {2}}},
                            {{"name", "bend"}, {"translation", {centre.x, centre.y, centre.z}}}});
  g["meshes"] = json::array(
      {{{"name", "mesh"},
        {"primitives",
         {{{"attributes",
            {{"POSITION", pos}, {"NORMAL", nrm}, {"JOINTS_0", jnt}, {"WEIGHTS_0", wgt}}},
           {"indices", idx}}}}}});
  g["skins"] = json::array({{{"joints", {1, 2}}, {"inverseBindMatrices", ibm}}});
  g["animations"] = json::array(
      {{{"name", "bend"},
        {"samplers", {{{"input", in}, {"output", out}, {"interpolation", "LINEAR"}}}},
        {"channels", {{{"sampler", 0}, {"target", {{"node", 2}, {"path", "rotation"}}}}}}}});
  b.write(path);
}

// Two intensity strokes on diffuse, keyframes 0 and 119: every frame between
// blends a different t, so no frame is reused and the blend runs each frame.
void writeStrokeLog(const fs::path& path, std::size_t vertices) {
  const auto v0 = static_cast<std::uint32_t>(vertices / 3);
  const auto v1 = static_cast<std::uint32_t>(2 * vertices / 3);
  const json log = {{"locshade", 1},
                    {"fps", kFps},
                    {"units", "diagonal"},
                    {"strokes",
                     {{{"frame", 0},
                       {"brush", "intensity"},
                       {"magnitude", 0.4},
                       {"radius", 0.15},
                       {"samples", {{{"vertex", v0}}}}},
                      {{"frame", kShotFrames - 1},
                       {"brush", "intensity"},
                       {"magnitude", -0.4},
                       {"radius", 0.15},
                       {"samples", {{{"vertex", v1}}}}}}}};
  std::ofstream(path) << log.dump(1) << "\n";
}

struct BenchCase {
  std::string name;
  std::size_t vertices = 0, triangles = 0;
  fs::path glb, log;
};

BenchCase makeCase(const fs::path& dir, const std::string& name, const scene::Primitive& prim) {
  BenchCase c{name, prim.vertexCount(), prim.triangleCount(), dir / (name + ".glb"),
              dir / (name + ".json")};
  writeRiggedGlb(c.glb, prim);
  writeStrokeLog(c.log, prim.vertexCount());
  return c;
}

// ---- per-frame medians, in process -----------------------------------------

// Every figure is a CPU wall clock (steady_clock) around one step, as the
// renderer's FrameTimings: deform (the deform.comp submit, 0 when the vertex
// stage skins), blend (the editor's keyframe-blend submit), raster (the
// raster submit: vertex stage, rasterisation, copy to the host buffer),
// readback (copying the pixels out), render (the whole Renderer::render
// call) and wall (pose + blend + render, the frame as locshade-replay runs
// it, encoding aside).
struct FrameStats {
  std::size_t frames = 0;
  double deform = 0, blend = 0, raster = 0, readback = 0, render = 0, wall = 0;
  // The yardstick (bench/bare_raster.h): the same triangles drawn with a
  // trivial shader, interleaved with the frames; ratio: median of wall / bare.
  double bare = 0, ratio = 0;
  // The same two as process CPU time (every thread: the queue thread that runs
  // the vertex stage, llvmpipe's rasteriser threads, ours): steadier than the
  // walls when other processes share the cores.
  double cpu = 0, bareCpu = 0, cpuRatio = 0;
  std::uint32_t deformDispatches = 0;
};

// Renders frames as runReplay does (pose, keyframe blend, render), after
// `warmup` untimed frames; medians over `frames`. skinInVertexStage false:
// the compute-skinning path (RenderSettings), for the A/B in one run.
FrameStats measureFrames(gpu::Context& context, const BenchCase& c, const Options& o, int frames,
                         bool skinInVertexStage = true) {
  const edit::StrokeLog log = edit::loadStrokeLog(c.log);
  const scene::Scene scene = scene::load(c.glb);
  session::SessionSettings settings;
  settings.render.width = o.width;
  settings.render.height = o.height;
  settings.render.skinInVertexStage = skinInVertexStage;
  session::Session edits(context, scene, log, settings);
  edits.applyLog(log, c.log.string());
  const session::Shot& shot = edits.shot();
  const render::Renderer& renderer = edits.renderer();

  bench::BareRaster bare(context, o.width, o.height);
  std::vector<std::uint8_t> barePixels;
  const auto drawBare = [&](const render::FrameState& state) {
    const glm::dmat4 viewProj =
        render::projectionMatrix(state.camera, renderer.aspect(), state.bounds) *
        render::viewMatrix(state.camera);
    double ms = 0.0;
    for (std::size_t k = 0; k < scene.instances.size(); ++k) {
      const render::InstanceBuffers& b = renderer.gpuScene().instances()[k];
      // Rest positions through the instance matrix: the same triangles, unbent.
      const glm::dmat4 model(scene::instanceMatrix(scene, *state.pose, scene.instances[k]));
      ms += bare.draw(b.restPos, b.indices, b.indexCount, glm::mat4(viewProj * model), barePixels);
    }
    return ms;
  };

  std::vector<double> deform, blend, raster, readback, render, wall, bareMs, ratio, cpu, bareCpu,
      cpuRatio;
  FrameStats s;
  const int warmup = 4;
  for (int i = 0; i < warmup + frames; ++i) {
    const int f = (i * 7) % shot.frameCount;  // distinct poses, out of order
    // The yardstick before the frame on even iterations, after it on odd ones,
    // so neither always runs on a cache or allocator the other left warm.
    double bareFrame = 0.0, bareCpuMs = 0.0;
    const auto timeBare = [&](const render::FrameState& state) {
      const double cpu0 = cpuMs();
      bareFrame = drawBare(state);
      bareCpuMs = cpuMs() - cpu0;
    };
    if (i % 2 == 0) timeBare(shot.frame(f).state());
    const double cpuStart = cpuMs();
    const auto start = Clock::now();
    const session::PosedFrame frame = shot.frame(f);
    double blendMs = 0.0;
    render::FrameTimings t;
    const render::FrameImage image =
        edits.render(frame, session::View::Toon, nullptr, &t, &blendMs);
    const double ms = msSince(start);
    const double frameCpuMs = cpuMs() - cpuStart;
    if (i % 2 == 1) timeBare(frame.state());
    if (i < warmup) continue;
    deform.push_back(t.deformMs);
    blend.push_back(blendMs);
    raster.push_back(t.rasterMs);
    readback.push_back(t.readbackMs);
    render.push_back(t.submitWaitMs);
    wall.push_back(ms);
    bareMs.push_back(bareFrame);
    ratio.push_back(ms / bareFrame);
    cpu.push_back(frameCpuMs);
    bareCpu.push_back(bareCpuMs);
    cpuRatio.push_back(frameCpuMs / bareCpuMs);
    s.deformDispatches = std::max(s.deformDispatches, t.deformDispatches);
  }
  s.frames = wall.size();
  s.deform = median(deform);
  s.blend = median(blend);
  s.raster = median(raster);
  s.readback = median(readback);
  s.render = median(render);
  s.wall = median(wall);
  s.bare = median(bareMs);
  s.ratio = median(ratio);
  s.cpu = median(cpu);
  s.bareCpu = median(bareCpu);
  s.cpuRatio = median(cpuRatio);
  return s;
}

// ---- the 120-frame replay in a child process -------------------------------

struct ReplayStats {
  std::size_t runs = 0;
  double wallS = 0, framesS = 0, rssMb = 0, maxRssMb = 0;
  int exitCode = 0;
};

// Runs locshade-replay on the case into `out` and returns (wall seconds,
// peak RSS MB, exit code) of the child alone (wait4's rusage).
std::tuple<double, double, int> runChild(const Options& o, const BenchCase& c,
                                         const fs::path& out) {
  std::vector<std::string> args{
      o.replayBinary.string(), c.log.string(), c.glb.string(), "-o", out.string(), "-q"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto start = Clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("cannot start " + args[0]);
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid) throw std::runtime_error("wait4 failed");
  const double wall = msSince(start) / 1000.0;
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return {wall, static_cast<double>(usage.ru_maxrss) / 1024.0, code};  // ru_maxrss: KiB
}

ReplayStats measureReplay(const Options& o, const BenchCase& c, const fs::path& dir) {
  ReplayStats s;
  std::vector<double> wall, frames, rss;
  for (int run = 0; run <= o.replayRuns; ++run) {  // run 0 warms the shader cache
    const fs::path out = dir / ("replay-" + c.name);
    fs::remove_all(out);
    const auto [w, mb, code] = runChild(o, c, out);
    s.exitCode = code;
    if (code != 0) return s;
    std::size_t pngs = 0;
    for (const auto& e : fs::directory_iterator(out)) pngs += e.path().extension() == ".png";
    if (pngs != kShotFrames) {
      s.exitCode = -1;
      return s;
    }
    const json report = json::parse(std::ifstream(out / "report.json"));
    if (run == 0) continue;
    wall.push_back(w);
    rss.push_back(mb);
    frames.push_back(report["totals"]["frames_ms"].get<double>() / 1000.0);
  }
  s.runs = wall.size();
  s.wallS = median(wall);
  s.framesS = median(frames);
  s.rssMb = median(rss);
  s.maxRssMb = *std::max_element(rss.begin(), rss.end());
  return s;
}

// ---- output ----------------------------------------------------------------

// The 1-minute load average, for the header (the machine is shared).
std::string loadAverage() {
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) != 3) return "unknown";
  char text[64];
  std::snprintf(text, sizeof(text), "%.2f %.2f %.2f", load[0], load[1], load[2]);
  return text;
}

const char* verdict(double value, double target) {
  return value <= target ? "met" : "NOT met";
}

void printFrameHeader() {
  std::printf("%-22s %9s %9s %6s | %7s %6s %7s %7s %7s | %7s | %7s %6s  %-14s | %7s %7s %6s\n",
              "mesh", "vertices", "triangles", "frames", "deform", "blend", "raster", "readbk",
              "render", "wall", "bare", "ratio", "target (ratio)", "cpu", "bare", "ratio");
}

void printFrameRow(const std::string& name, const BenchCase& c, const FrameStats& s) {
  char target[64];
  std::snprintf(target, sizeof(target), "<= %.1fx %s", kFrameTargetRatio,
                verdict(s.ratio, kFrameTargetRatio));
  std::printf(
      "%-22s %9zu %9zu %6zu | %7.2f %6.2f %7.2f %7.2f %7.2f | %7.2f | %7.2f %6.2f  %-14s | %7.2f "
      "%7.2f %6.2f\n",
      name.c_str(), c.vertices, c.triangles, s.frames, s.deform, s.blend, s.raster, s.readback,
      s.render, s.wall, s.bare, s.ratio, target, s.cpu, s.bareCpu, s.cpuRatio);
}

std::string csvRow(const char* section, const std::string& name, const BenchCase& c,
                   const FrameStats& s) {
  char row[512];
  std::snprintf(row, sizeof(row),
                "%s,%s,%zu,%zu,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,,,",
                section, name.c_str(), c.vertices, c.triangles, s.frames, s.deform, s.blend,
                s.raster, s.readback, s.render, s.wall, s.bare, s.ratio, s.cpu, s.bareCpu,
                s.cpuRatio);
  return row;
}

// ---- cost curves: triangles x image size ------------------------------------

// The bytes a frame must move at least, at the host's memory bandwidth:
// every vertex's attributes fetched once by the vertex stage (position and
// normal 12 B each, colour, joints, weights and the four keyframe vec4s 16 B
// each: 136 B), every index once (4 B), and every pixel written once and
// read out once (8 B). Depth, clears and the copies inside lavapipe are left
// out, so real frames sit well above it: it says how far a frame is from
// what no renderer could beat, the bare raster what lavapipe cannot beat.
constexpr double kVertexBytes = 136.0, kIndexBytes = 4.0, kPixelBytes = 8.0;

struct CurveSize {
  std::uint32_t width, height;
  std::string name() const { return std::to_string(width) + "x" + std::to_string(height); }
};

void runCurves(gpu::Context& context, const Options& o, const fs::path& dir,
               std::vector<std::string>& csv) {
  const bench::Bandwidth bw = bench::measureBandwidth();
  const std::size_t triangles[] = {10'000, 32'000, 100'000, 316'000, 1'000'000, 2'000'000};
  const CurveSize sizes[] = {{640, 360}, {1280, 720}, {1920, 1080}, {3840, 2160}};
  std::printf(
      "\nCost curves: per-frame wall against triangles (cube spheres, the same rig and strokes) "
      "and image size, %d frames a cell; floor: the frame's bytes at the host's memory "
      "bandwidth, %.1f GB/s (memcpy, %d threads, best of 5)\n",
      o.curveFrames, bw.gbPerS(), bw.threads);
  printFrameHeader();
  bench::PlotSpec spec;
  spec.title = "Frame cost against triangles and image size (medians)";
  spec.xLabel = "triangles";
  spec.lines = bench::PlotLines::SeriesByX;
  bench::PlotPanel wall{"ms per frame: locshade, the bare raster, the bandwidth floor", 1e-2, {}};
  bench::PlotPanel ratio{"frame wall / bare raster (target <= 1.2)", 1.0, {}};
  for (const CurveSize& size : sizes) {
    spec.series.push_back(size.name() + " locshade");
    spec.series.push_back(size.name() + " bare raster");
  }
  spec.series.push_back("floor 640x360 (bandwidth)");
  spec.series.push_back("floor 3840x2160 (bandwidth)");
  for (const std::size_t t : triangles) {
    const scene::Scene sphere = bench::sphereScene(t / 2);
    const BenchCase c = makeCase(dir, "curve-" + std::to_string(t / 1000) + "k",
                                 sphere.primitive(sphere.instances.at(0)));
    for (std::size_t k = 0; k < std::size(sizes); ++k) {
      Options at = o;
      at.width = sizes[k].width;
      at.height = sizes[k].height;
      const FrameStats f = measureFrames(context, c, at, o.curveFrames);
      printFrameRow(c.name + " " + sizes[k].name(), c, f);
      csv.push_back(csvRow("curves", c.name + "@" + sizes[k].name(), c, f));
      const double x = double(c.triangles);
      const int series = 2 * static_cast<int>(k);
      wall.points.push_back({x, f.wall, series});
      wall.points.push_back({x, f.bare, series + 1});
      ratio.points.push_back({x, f.ratio, series});
      if (k == 0 || k + 1 == std::size(sizes)) {
        const double bytes = kVertexBytes * double(c.vertices) +
                             kIndexBytes * 3.0 * double(c.triangles) +
                             kPixelBytes * double(at.width) * double(at.height);
        wall.points.push_back({x, bw.floorMs(bytes), k == 0 ? 8 : 9});
      }
    }
    if (!o.keep) fs::remove(c.glb);
  }
  spec.panels = {wall, ratio};
  std::string error;
  if (bench::writePlot(o.curvePlot, spec, error))
    std::printf("curve plot: %s\n", o.curvePlot.c_str());
  else
    std::printf("curve plot not written: %s\n", error.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  // As the CLI does (gpu/host_allocator.h), so the frames measured are the CLI's.
  gpu::tuneHostAllocator();
  Options o;
  CLI::App app{"locshade-bench-frames: per-frame cost, 120-frame replay wall time and peak RSS"};
  app.add_option("--ogre", o.ogre, "the 62k-vertex ogre .glb (skipped when missing)");
  app.add_option("--csv", o.csv, "also write every measured row to this CSV file");
  app.add_option("--frames", o.frames, "timed frames per mesh (after 4 warm-up frames)");
  app.add_option("--scaling-frames", o.scalingFrames, "timed frames per scaling mesh");
  app.add_option("--replay-runs", o.replayRuns, "timed replays per mesh (after one warm-up)");
  app.add_option("--replay-binary", o.replayBinary, "the locshade-replay executable");
  app.add_flag("--skip-replay", o.skipReplay, "no replay wall time / RSS");
  app.add_flag("--skip-scaling", o.skipScaling, "no N = 30k..1M series");
  app.add_flag("!--no-compute-skinning", o.computeSkinning,
               "no second row per mesh with skinning through deform.comp (the A/B)");
  app.add_option("--curves", o.curvePlot,
                 "also sweep triangles (10k-2M) x sizes (640x360-3840x2160) and write the plot "
                 "to this PNG (~3 min)");
  app.add_option("--curve-frames", o.curveFrames, "timed frames per sweep cell");
  app.add_flag("--keep", o.keep, "keep the generated scenes and stroke logs (folder printed)");
  CLI11_PARSE(app, argc, argv);

  char dirTemplate[] = "/tmp/locshade-bench-frames-XXXXXX";
  if (!mkdtemp(dirTemplate)) {
    std::perror("mkdtemp");
    return 1;
  }
  const fs::path dir = dirTemplate;
  std::vector<std::string> csv{
      "section,mesh,vertices,triangles,samples,deform_ms,blend_ms,raster_ms,readback_ms,"
      "render_ms,wall_ms,bare_ms,wall_over_bare,cpu_ms,bare_cpu_ms,cpu_over_bare,replay_wall_s,"
      "replay_frames_s,peak_rss_mb"};
  try {
    // The frame meshes: spot midpoint-subdivided twice, and the ogre by path.
    std::vector<BenchCase> cases;
    const scene::Scene spot =
        bench::subdividedScene(fs::path(LOCSHADE_SOURCE_DIR) / "assets/static/spot.glb", 40000);
    cases.push_back(makeCase(dir, "spot-sub2", spot.primitive(spot.instances.at(0))));
    if (fs::exists(o.ogre)) {
      const scene::Scene ogre = scene::load(o.ogre);
      cases.push_back(makeCase(dir, "ogre", ogre.primitive(ogre.instances.at(0))));
    } else {
      std::printf("ogre: %s not found, skipped (--ogre PATH)\n", o.ogre.c_str());
    }

    gpu::Context context{gpu::ContextOptions{}};
    std::printf(
        "device: %s (%s)\n%ux%u, medians in ms, every one a CPU wall (steady_clock): deform "
        "(deform.comp submit; 0: the vertex\nstage skins), blend (the editor's keyframe-blend "
        "submit), raster (raster submit: vertex stage, raster, copy to\nhost), readbk (pixels "
        "out of the mapped buffer), render (Renderer::render), wall (pose + blend + render);\n"
        "bare: the yardstick, the same triangles with a trivial shader at the same size, "
        "interleaved; ratio: wall / bare;\ncpu: process CPU time of the frame (all threads) and "
        "of the yardstick, and their ratio (load: %s)\n\n",
        context.info().name.c_str(), context.info().driverInfo.c_str(), o.width, o.height,
        loadAverage().c_str());
    printFrameHeader();
    for (const BenchCase& c : cases) {
      const FrameStats s = measureFrames(context, c, o, o.frames);
      printFrameRow(c.name, c, s);
      csv.push_back(csvRow("frame", c.name, c, s));
      if (o.computeSkinning) {  // the A/B: skinning through deform.comp, the path the vertex stage
                                // replaced
        const FrameStats k = measureFrames(context, c, o, o.frames, false);
        printFrameRow(c.name + " deform.comp", c, k);
        csv.push_back(csvRow("frame-compute-skinning", c.name, c, k));
      }
    }

    if (!o.skipReplay) {
      std::printf("\n120-frame %ux%u PNG replay (%s, child process, %d runs after a warm-up)\n",
                  o.width, o.height, o.replayBinary.filename().c_str(), o.replayRuns);
      std::printf("%-14s %8s %9s %-16s %9s %9s %-18s\n", "mesh", "wall s", "frames s", "target",
                  "RSS MB", "max MB", "target");
      for (const BenchCase& c : cases) {
        const ReplayStats r = measureReplay(o, c, dir);
        if (r.exitCode != 0) {
          std::printf("%-14s replay failed (exit %d)\n", c.name.c_str(), r.exitCode);
          continue;
        }
        char t1[64], t2[64];
        std::snprintf(t1, sizeof(t1), "<= %.1f s %s", kReplayTargetS,
                      verdict(r.wallS, kReplayTargetS));
        std::snprintf(t2, sizeof(t2), "<= %.0f MB %s", kRssTargetMb,
                      verdict(r.maxRssMb, kRssTargetMb));
        std::printf("%-14s %8.2f %9.2f %-16s %9.1f %9.1f %-18s\n", c.name.c_str(), r.wallS,
                    r.framesS, t1, r.rssMb, r.maxRssMb, t2);
        char row[512];
        std::snprintf(row, sizeof(row), "replay,%s,%zu,%zu,%zu,,,,,,,,,,,,%.4f,%.4f,%.2f",
                      c.name.c_str(), c.vertices, c.triangles, r.runs, r.wallS, r.framesS,
                      r.maxRssMb);
        csv.push_back(row);
      }
      std::printf(
          "(wall: process start to exit, load + strokes + frames + writes; frames: "
          "report.json totals.frames_ms)\n");
    }

    if (!o.skipScaling) {
      std::printf("\nScaling (cube spheres, same rig and strokes; per-frame medians)\n");
      printFrameHeader();
      double firstPerVertex = 0.0;
      std::vector<std::pair<std::size_t, double>> series;
      for (std::size_t n : {30000u, 100000u, 300000u, 1000000u}) {
        const scene::Scene sphere = bench::sphereScene(n);
        const BenchCase c = makeCase(dir, "sphere-" + std::to_string(n / 1000) + "k",
                                     sphere.primitive(sphere.instances.at(0)));
        const FrameStats s = measureFrames(context, c, o, o.scalingFrames);
        printFrameRow(c.name, c, s);
        series.emplace_back(c.vertices, s.wall);
        csv.push_back(csvRow("scaling", c.name, c, s));
        if (!o.keep) fs::remove(c.glb);
      }
      std::printf("wall per 1k vertices:");
      for (const auto& [v, ms] : series) {
        const double per = ms / (static_cast<double>(v) / 1000.0);
        if (firstPerVertex == 0.0) firstPerVertex = per;
        std::printf("  %zuk %.3f ms", v / 1000, per);
      }
      std::printf("\n");
    }
    if (!o.curvePlot.empty()) runCurves(context, o, dir, csv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "locshade-bench-frames: %s\n", e.what());
    fs::remove_all(dir);
    return 1;
  }
  if (o.keep)
    std::printf("kept %s\n", dir.c_str());
  else
    fs::remove_all(dir);
  if (!o.csv.empty()) {
    std::ofstream out(o.csv);
    for (const std::string& line : csv) out << line << "\n";
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", o.csv.c_str());
      return 1;
    }
  }
  return 0;
}
