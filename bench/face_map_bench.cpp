// The face-map bake's cost (docs/face-map.md, "Cost"): the orbiting-light
// sample (strokes/lee-light-orbit.json on LeePerrySmith) baked by the
// product's own bakeFaceMap at each size, ROUNDS times after one warm-up
// (shader compilation), printing the median of FaceMap::ms and of its parts
// (raster: the normals pass and the UV raster of each channel; sweep: the
// sweep and dilation submit; encode: the mirror check, quantisation and PNG
// encoding), and how many texels the sweep swept with the edit (the rest
// take the closed form).
//
// usage: locshade-bench-face-map [--sizes 1024,2048] [--rounds 5] [--device NAME]
#include <CLI/CLI.hpp>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "bake/face_map.h"
#include "bench_stats.h"
#include "edit/stroke_log.h"
#include "gpu/context.h"
#include "scene/load.h"
#include "session/session.h"

using namespace locshade;

int main(int argc, char** argv) {
  CLI::App app{"locshade-bench-face-map: medians of the face-map bake's cost"};
  std::string sizes = "1024,2048", device;
  int rounds = 5;
  app.add_option("--sizes", sizes, "texels per side, comma separated")->default_str("1024,2048");
  app.add_option("--rounds", rounds, "timed bakes per size (after one warm-up)")->default_val(5);
  app.add_option("--device", device, "Vulkan device name substring");
  CLI11_PARSE(app, argc, argv);

  const std::string root = LOCSHADE_SOURCE_DIR;
  const edit::StrokeLog log = edit::loadStrokeLog(root + "/strokes/lee-light-orbit.json");
  const scene::Scene lee = scene::load(root + "/assets/LeePerrySmith/LeePerrySmith.glb");
  gpu::ContextOptions contextOptions;
  contextOptions.deviceName = device;
  gpu::Context context(contextOptions);
  session::SessionSettings settings;
  settings.render.width = 320;
  settings.render.height = 180;
  session::Session session(context, lee, log, settings);
  session.applyLog(log, "lee-light-orbit.json");
  std::printf("device: %s\n", context.info().describe().c_str());
  std::printf("%6s %6s %10s %10s %10s %10s %10s\n", "size", "rounds", "total_ms", "raster_ms",
              "sweep_ms", "encode_ms", "covered");
  std::stringstream list(sizes);
  for (std::string item; std::getline(list, item, ',');) {
    bake::FaceMapOptions options;
    options.texture.size = static_cast<std::uint32_t>(std::stoul(item));
    bake::bakeFaceMap(context, session, options);  // warm-up: pipelines and shader caches
    std::vector<double> total, raster, sweep, encode;
    std::uint64_t covered = 0;
    for (int r = 0; r < rounds; ++r) {
      const bake::FaceMap map = bake::bakeFaceMap(context, session, options);
      total.push_back(map.ms);
      raster.push_back(map.rasterMs);
      sweep.push_back(map.sweepMs);
      encode.push_back(map.encodeMs);
      covered = map.covered;
    }
    std::printf("%6s %6d %10.1f %10.1f %10.1f %10.1f %10llu\n", item.c_str(), rounds,
                bench::median(total), bench::median(raster), bench::median(sweep),
                bench::median(encode), static_cast<unsigned long long>(covered));
  }
  return 0;
}
