// `locshade-replay assemble DIR [options]`: the last step of a render-farm
// split (docs/farm.md). Parses arguments into AssembleOptions, runs
// replay::assemble, prints. The checks and the merge are the engine's.
#include <cstdio>
#include <string>

#include "bake_options.h"
#include "commands.h"
#include "common.h"
#include "replay/assemble.h"
#include "replay/version.h"

namespace locshade::cli {
namespace {

// Every example runs as written from a clone of the repository, in order
// (tests/cli_assemble_test.cpp runs each one).
const char* kExamples = R"(Examples (from a clone of the repository):
  Two chunks of frames 0-7 (a farm runs each on its own worker, into one shared folder):
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf --frames 0-3 --size 320x180 --chunk -o farm-shot
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf --frames 4-7 --size 320x180 --chunk -o farm-shot
  Then, once every chunk has finished, check and merge them and write the edited scene once:
    locshade-replay assemble farm-shot --frames 0-7 --export farm-shot/edited.glb

What it checks: every frame of --frames is in DIR and is the very file a chunk report of the
shot recorded (SHA-256), and DIR's chunk reports (report.A-B.json) are of one shot (same log
and scene by SHA-256, size, view, format, background, up axis, edit settings, locshade
version). Anything else is refused, naming the missing or foreign frames or the reports of each
shot, and nothing is written. Then: the export (--export, --bake: the strokes replayed once
here, with the chunks' size and settings), DIR/report.json (one run's report of the whole
shot, plus chunks[] with each chunk's device and times), and removes the temporaries (.tmp-*)
of killed chunks.
Exit codes: 0 assembled, 2 refused or invalid usage (or a warning with --strict), 1 other failure.)";

}  // namespace

int runAssembleCommand(int argc, char** argv) {
  CLI::App app{
      "locshade-replay assemble: checks that the chunks of a render-farm split (locshade-replay "
      "... --frames A-B --chunk -o DIR)\nall arrived and belong to one shot, merges their reports "
      "into DIR/report.json and writes the --export / --bake outputs once.",
      "locshade-replay assemble"};
  app.footer(kExamples);
  replay::AssembleOptions options;
  std::string dir, frames = "all", exportPath, strokes, scene;
  bool quiet = false;
  BakeArguments bakeArguments;
  app.add_option("DIR", dir, "the folder the chunks wrote (their -o)")->required();
  app.add_option("--frames", frames,
                 "the shot's frames, as one run of the whole shot would take them: all (every "
                 "frame of the animation), keys, A-B, A-B:step or A")
      ->default_str("all");
  app.add_option("--export", exportPath,
                 "write the edited scene once: .glb or .gltf (+ .bin), as locshade-replay "
                 "--export; empty: none");
  addBakeOptions(app, bakeArguments);
  app.add_option("--strokes", strokes,
                 "the stroke log the export replays (default: the path the chunk reports "
                 "record; its SHA-256 must be the chunks')");
  app.add_option("--scene", scene,
                 "the scene the export replays (default: the path the chunk reports record; its "
                 "SHA-256 must be the chunks')");
  app.add_option("--device", options.device,
                 "Vulkan device name substring for the export (default: a GPU if present, else "
                 "lavapipe)");
  app.add_flag("--strict", options.strict,
               "make every warning an error (exit 2), e.g. chunks rendered on different devices");
  app.add_flag("-q,--quiet", quiet, "no summary (errors and warnings still print)");
  app.set_version_flag("--version", std::string("locshade-replay ") + replay::kVersion);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return handleParseError(app, e);
  }
  return guarded([&] {
    options.dir = dir;
    options.frames = replay::parseFrames(frames);
    if (!exportPath.empty()) options.exportPath = exportPath;
    if (!strokes.empty()) options.strokes = strokes;
    if (!scene.empty()) options.scene = scene;
    const BakeRequest bake = bakeFrom(bakeArguments);
    if (bake.faceMap)
      throw Error(
          "--bake face-map: not in assemble; bake it from the shot's log and scene: "
          "locshade-replay LOG SCENE --frames F --bake face-map --bake-frame F");
    options.mtoon = bake.mtoon;
    options.onWarning = [](const std::string& w) { printWarning(w); };
    const replay::AssembleResult result = replay::assemble(options);
    if (!quiet) {
      std::printf("assembled %zu frame(s) of %zu chunk(s) in %.2f s -> %s\n", result.frames,
                  result.chunks.size(), result.totalMs / 1000.0,
                  (options.dir / "report.json").string().c_str());
      for (const replay::AssembledChunk& c : result.chunks)
        std::printf("  %s: frames %s, %zu used, %.2f s on %s\n",
                    c.report.filename().string().c_str(), c.frames.c_str(), c.framesUsed,
                    c.totalMs / 1000.0, c.device.c_str());
      if (options.exportPath) std::printf("exported %s\n", options.exportPath->string().c_str());
      if (result.temporariesRemoved)
        std::printf("removed %zu temporary file(s) of killed chunks\n", result.temporariesRemoved);
    }
    return kExitOk;
  });
}

}  // namespace locshade::cli
