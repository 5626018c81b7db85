// locshade-paint SCENE [--log STROKES.json] [options]: paint light and shade
// in a browser on the engine, and save the stroke log locshade-replay replays.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "common.h"
#include "edit/stroke_log.h"
#include "error.h"
#include "gpu/context.h"
#include "gpu/host_allocator.h"
#include "paint/guard.h"
#include "paint/protocol.h"
#include "paint/server.h"
#include "replay/export_target.h"
#include "replay/replay.h"
#include "replay/version.h"
#include "scene/load.h"
#include "session/memory.h"

namespace fs = std::filesystem;
using namespace locshade;

namespace {

constexpr const char* kFooter = R"(
Open the printed URL in a browser on this machine (from another machine,
forward the port over SSH: ssh -L 8080:127.0.0.1:PORT HOST, then open the URL
with localhost:8080 in place of 127.0.0.1:PORT). Drag on the character to
paint with the chosen brush; Alt+drag or right-drag orbits, Shift+drag pans,
the wheel zooms; Ctrl+Z / Ctrl+Shift+Z undo and redo, Ctrl+S saves the log.
Strokes are recorded as {"triangle", "barycentric"} samples, so the saved log
replays from any camera:

  locshade-paint assets/LeePerrySmith/LeePerrySmith.glb --log my-strokes.json
  locshade-replay my-strokes.json assets/LeePerrySmith/LeePerrySmith.glb

The server listens on 127.0.0.1 only (unless --host says otherwise) and
answers only requests that carry the random token in the printed URL, with a
Host and Origin naming this server. It writes only the --log and --export
paths. The messages are in docs/painter-protocol.md, for other
front ends.
Ctrl+C stops it (strokes not saved are lost).

Exit codes: 0 stopped cleanly, 2 invalid input or usage, 1 other failure.
The guide: README.md ("Paint your first stroke"); the protocol: docs/painter-protocol.md.)";

// The command line, as given.
struct Arguments {
  std::string scenePath, logPath, exportPath, size = "960x540", host = "127.0.0.1",
                                              validation = "off", device, up = "auto", animation,
                                              maxMemory = "4GiB";
  int port = 0, frames = 0;
  bool overwrite = false;
};

void addOptions(CLI::App& app, Arguments& a) {
  app.add_option("scene", a.scenePath, "the scene to paint on (.gltf or .glb)")->required();
  app.add_option("--log", a.logPath,
                 "the stroke log: loaded and shown if it exists, written by Save (atomically); "
                 "without it the page cannot save");
  app.add_option("--export", a.exportPath,
                 "where Export writes the edited scene (.glb, or .gltf + .bin), as "
                 "locshade-replay --export writes it");
  app.add_flag("--overwrite", a.overwrite,
               "let Export replace an existing --export file that is not a locshade export "
               "(never the scene or the log)");
  app.add_option("--port", a.port, "the port to listen on; 0 (the default): any free port")
      ->check(CLI::Range(0, 65535));
  app.add_option("--host", a.host,
                 "the address to listen on (default 127.0.0.1: this machine only; another "
                 "address lets other machines in, token still required)");
  app.add_option("--size", a.size,
                 "frame size WIDTHxHEIGHT (also the aspect strokes are painted in)")
      ->capture_default_str();
  app.add_option("--frames", a.frames,
                 "frames on the timeline (default: the animation's; 48 for a scene without "
                 "animation, so shading can still be keyframed; always enough for the log)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--up", a.up,
                 "the default camera's up axis when neither the log nor the scene has a camera: "
                 "auto (from the scene's bounds), y or z")
      ->capture_default_str();
  app.add_option("--max-memory", a.maxMemory,
                 "the memory the painter may need, estimated from the sizes the scene declares "
                 "before it is decoded (as locshade-replay --max-memory)")
      ->capture_default_str();
  app.add_option("--animation", a.animation,
                 "the clip to paint on, by name or index (as locshade-replay --animation; "
                 "'locshade-replay info SCENE' lists them): a log without \"animation\" gets "
                 "it, so the saved log plays it; a log naming another clip is refused");
  app.add_option("--device", a.device, "a substring of the Vulkan device name to use");
  app.add_option("--validation", a.validation,
                 "run under the Khronos validation layer: off, core, sync or gpuav (messages "
                 "are printed, and counted in the protocol's state)")
      ->capture_default_str();
}

gpu::ContextOptions contextOptionsOf(const Arguments& a) {
  const std::string mode =
      cli::chooseFrom("--validation", a.validation, {"off", "core", "sync", "gpuav"});
  gpu::ContextOptions options;
  options.deviceName = a.device;
  options.validation = mode == "core"    ? gpu::Validation::Core
                       : mode == "sync"  ? gpu::Validation::Synchronization
                       : mode == "gpuav" ? gpu::Validation::GpuAssisted
                                         : gpu::Validation::Off;
  return options;
}

// The painter's settings; refuses what would only fail later, at the first
// save or export.
paint::PainterSettings painterSettingsOf(const Arguments& a) {
  paint::PainterSettings settings;
  settings.scenePath = a.scenePath;
  if (a.frames > 0) settings.session.timeline = a.frames;
  // locshade-replay's default background, so a saved log replays to the
  // page's frames byte for byte.
  settings.session.render.background = replay::kDefaultBackground;
  cli::parseSize(a.size, settings.session.render.width, settings.session.render.height);
  settings.session.up = cli::parseUpAxis(a.up);
  for (const auto& [option, path] : {std::pair{"--log", a.logPath}, {"--export", a.exportPath}}) {
    if (path.empty()) continue;
    const fs::path parent = fs::absolute(path).parent_path();
    if (!fs::is_directory(parent))
      throw Error(std::string(option) + " " + path + ": the folder " + parent.string() +
                  " does not exist");
  }
  if (!a.logPath.empty()) settings.logPath = a.logPath;
  if (!a.exportPath.empty()) settings.exportPath = a.exportPath;
  settings.overwrite = a.overwrite;
  if (settings.exportPath)
    replay::checkExportTarget("--export", *settings.exportPath, paint::exportInputs(settings),
                              settings.overwrite);
  settings.onValidationMessage = [](const std::string& m) {
    cli::printWarning("validation: " + m);
  };
  return settings;
}

int serve(const Arguments& a) {
  paint::PainterSettings settings = painterSettingsOf(a);
  const gpu::ContextOptions contextOptions = contextOptionsOf(a);
  edit::StrokeLog log;
  if (settings.logPath && fs::exists(*settings.logPath)) log = edit::loadStrokeLog(a.logPath);
  // Frames at --size, the before-after view twice as wide.
  const std::uint64_t budget = cli::parseMemorySize("--max-memory", a.maxMemory);
  session::MemoryEstimate estimate;
  const scene::Scene scene = session::loadScene(
      a.scenePath, budget,
      {settings.session.render.width, settings.session.render.height, false, true}, &estimate);
  settings.session.strokeMemory = session::strokeMemory(budget, estimate);
  if (!a.animation.empty())
    log = session::withAnimation(std::move(log), a.animation, scene,
                                 a.logPath.empty() ? "the log" : a.logPath);
  gpu::Context context(contextOptions);
  paint::Painter painter(context, scene, log, std::move(settings));

  paint::ServerOptions serverOptions;
  serverOptions.host = a.host;
  serverOptions.port = static_cast<std::uint16_t>(a.port);
  serverOptions.token = paint::randomToken();
  paint::Server server(
      serverOptions, [&](std::string_view message) { return painter.handle(message); },
      [](const std::string& line) { std::fprintf(stderr, "locshade-paint: %s\n", line.c_str()); });
  std::printf("locshade-paint: %s on %s, %zu stroke(s) applied\n", a.scenePath.c_str(),
              context.info().name.c_str(), painter.session().strokeCount());
  std::printf("locshade-paint: open %s in a browser (Ctrl+C stops the server)\n",
              server.url().c_str());
  std::fflush(stdout);
  server.run();
  return cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  // As locshade-replay: llvmpipe's per-frame memory and each frame's 2 MB
  // copies stay in the heap instead of faulting in again every frame
  // (gpu/host_allocator.h).
  gpu::tuneHostAllocator();
  cli::setProgramName("locshade-paint");
  CLI::App app{
      "locshade-paint: paint toon light and shade on a glTF scene in a browser "
      "(Todo et al. 2007), on the same engine as locshade-replay",
      "locshade-paint"};
  app.footer(kFooter);
  app.set_version_flag("--version", std::string("locshade-paint ") + replay::kVersion);
  Arguments arguments;
  addOptions(app, arguments);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli::handleParseError(app, e);
  }
  return cli::guarded([&] { return serve(arguments); });
}
