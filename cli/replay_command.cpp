// `locshade-replay STROKES SCENE [options]`: parses arguments into
// ReplayOptions, runs the replay, prints. Nothing here edits or renders.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bake_options.h"
#include "commands.h"
#include "common.h"
#include "edit/stroke_log.h"
#include "replay/output_folder.h"
#include "replay/replay.h"
#include "replay/version.h"

namespace locshade::cli {
namespace {

using replay::ReplayOptions;
using replay::ReplayResult;

// Every example runs as written from a clone of the repository (a test runs
// each one: tests/replay_cli_test.cpp); each writes its own folder.
const char* kExamples = R"(Examples (from a clone of the repository):
  Replay the sample walk cycle, every frame, into ./locshade-out:
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf
  Only the keyframes, at 640x360, with the per-stroke profile:
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf --frames keys --size 640x360 --profile -o keys-out
  A render-farm split: two chunks (on two machines, into one shared folder), then the assemble
  step that checks and merges them (see 'locshade-replay assemble --help', docs/farm.md):
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf --frames 0-11 --chunk -o shot
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf --frames 12-23 --chunk -o shot
    locshade-replay assemble shot --frames 0-23
  Unedited and edited shading side by side:
    locshade-replay strokes/lee-remove-dark.json assets/LeePerrySmith/LeePerrySmith.glb --view before-after -o compare
  Export the edits for other tools (the web player, Blender, three.js):
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf --frames keys -o export --export export/edited.glb
  Bake frame 12's edits into VRM MToon materials (shading-shift textures) for VRM players:
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf --frames 12 -o mtoon --export mtoon/cesiumman-mtoon.glb --bake mtoon --bake-frame 12
  What a scene holds (targets, clips, lights, cameras, edge lengths) and how a replay sees it:
    locshade-replay info assets/Fox/Fox.glb
  Play another clip of the scene (by name or index):
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf --animation 0 --frames keys -o clip
  Bake the orbiting light's keys into a face threshold map for SDF face shaders (face-map.png, .json, flags):
    locshade-replay strokes/lee-light-orbit.json assets/LeePerrySmith/LeePerrySmith.glb --frames 0 -o facemap --bake face-map --bake-size 512
  Find where to paint: what lies under the image's centre at frame 0 (see 'locshade-replay pick --help'):
    locshade-replay pick assets/static/spot.glb --frame 0 --screen 0.5,0.5

Outputs: DIR/frame.NNNN.png (or .exr) per frame, DIR/report.json (DIR/report.A-B.json with --chunk).
Exit codes: 0 success, 2 invalid input or usage (or a warning with --strict), 1 other failure.
The guide: README.md ("Bring your own asset" walks from info to an export on the bundled fox);
every format and contract: docs/ (stroke-log.md, report-json.md, ...).)";

// "transparent", "#rrggbb", "#rrggbbaa" or "r,g,b" (sRGB in [0, 1]).
glm::vec4 parseBackground(const std::string& text) {
  if (text == "transparent") return glm::vec4(0.0f);
  unsigned r = 0, g = 0, b = 0, a = 255;
  char extra = 0;
  if (text.size() == 7 && std::sscanf(text.c_str(), "#%2x%2x%2x%c", &r, &g, &b, &extra) == 3)
    return glm::vec4(r, g, b, 255.0f) / 255.0f;
  if (text.size() == 9 && std::sscanf(text.c_str(), "#%2x%2x%2x%2x%c", &r, &g, &b, &a, &extra) == 4)
    return glm::vec4(r, g, b, a) / 255.0f;
  float fr = 0, fg = 0, fb = 0;
  if (std::sscanf(text.c_str(), "%f,%f,%f%c", &fr, &fg, &fb, &extra) == 3 && fr >= 0 && fr <= 1 &&
      fg >= 0 && fg <= 1 && fb >= 0 && fb <= 1)
    return glm::vec4(fr, fg, fb, 1.0f);
  throw Error("--background: expected transparent, #rrggbb, #rrggbbaa or r,g,b in [0, 1], got '" +
              text + "'");
}

void printProfile(const ReplayResult& result) {
  // The columns of the paper's Table 1, then the rest of the split.
  std::printf("%6s %6s %-9s %7s %7s %6s %6s %8s %8s %8s %8s %8s %9s %9s\n", "stroke", "frame",
              "brush", "#C", "#Verts", "l", "|w|", "solve", "eval", "smooth", "transfer", "total",
              "frac_C_ok", "region_err");
  for (const auto& s : result.strokes) {
    // Region fidelity applies to the boundary brushes only.
    char fidelity[64] = "        -         -";
    if (edit::isBoundary(s.brush))
      std::snprintf(fidelity, sizeof(fidelity), "%9.4f %9.4f", s.fracCOk, s.regionError);
    std::printf("%6zu %6d %-9s %7zu %7zu %6zu %6zu %8.3f %8.3f %8.3f %8.3f %8.3f %s\n", s.index,
                s.frame, edit::describe(s.brush).c_str(), s.cVertices, s.dVertices,
                s.constraintPoints, s.constraints, s.solveMs, s.evalMs, s.smoothMs, s.transferMs,
                s.totalMs, fidelity);
  }
  std::printf(
      "(milliseconds; #Verts = vertices in the stroke region D, l = constraint points, |w| = RBF "
      "weights: fewer than l when the greedy solver chose a subset)\n");
}

// Progress on stderr. On a terminal one line, rewritten after every frame;
// elsewhere (a pipe, a farm's log, CI) a line at every 10 % of the frames and
// at least every 10 s, and the last, so a long run shows it is alive.
std::function<void(const replay::Progress&)> progressPrinter() {
  const bool terminal = isatty(STDERR_FILENO);
  auto next = std::make_shared<std::pair<std::size_t, double>>(0, 10.0);  // tenth, seconds
  return [terminal, next](const replay::Progress& p) {
    const double eta = p.framesDone ? p.elapsedSeconds / double(p.framesDone) *
                                          double(p.framesTotal - p.framesDone)
                                    : 0.0;
    const bool last = p.framesDone == p.framesTotal;
    if (terminal) {
      std::fprintf(stderr, "\rframe %zu/%zu  %.1f s elapsed  ~%.1f s left   %s", p.framesDone,
                   p.framesTotal, p.elapsedSeconds, eta, last ? "\n" : "");
      return;
    }
    const std::size_t tenth = p.framesDone * 10 / std::max<std::size_t>(p.framesTotal, 1);
    if (!last && tenth <= next->first && p.elapsedSeconds < next->second) return;
    next->first = tenth;
    next->second = p.elapsedSeconds + 10.0;
    std::fprintf(stderr, "frame %zu/%zu (%zu %%), %.1f s elapsed, ~%.1f s left\n", p.framesDone,
                 p.framesTotal, p.framesDone * 100 / std::max<std::size_t>(p.framesTotal, 1),
                 p.elapsedSeconds, eta);
  };
}

// Every file the run wrote: the frames as a range, then the others.
void printWritten(const ReplayResult& result) {
  std::vector<std::string> frames, others;
  for (const auto& path : result.outputs)
    (replay::isFrameFileName(path.filename().string()) ? frames : others).push_back(path.string());
  std::string text;
  if (frames.size() == 1) text = frames.front();
  if (frames.size() > 1) text = frames.front() + " .. " + frames.back();
  for (const std::string& other : others) text += (text.empty() ? "" : ", ") + other;
  if (!text.empty()) std::printf("wrote %s\n", text.c_str());
}

// A scene given where the log belongs: say so.
std::string withArgumentHint(const std::string& message, const std::string& strokes) {
  if (message.starts_with(strokes + ": expected a stroke log") &&
      message.find("glTF") != std::string::npos)
    return message + "\n(the stroke log comes first: locshade-replay STROKES.json SCENE.gltf)";
  return message;
}

}  // namespace

int runReplayCommand(int argc, char** argv) {
  CLI::App app{
      "locshade-replay: replays a stroke log (locally controllable stylized shading, Todo et al. "
      "2007)\nagainst a glTF animation and writes toon-shaded frames, a report and optionally the "
      "edited scene.\nSubcommands: locshade-replay info SCENE ... says what a scene holds and "
      "how a replay sees it; locshade-replay pick SCENE ... finds where to paint; "
      "locshade-replay assemble DIR ... checks and merges the chunks of a render-farm split; "
      "locshade-replay compare GOLDEN_DIR RUN_DIR ... checks frames against goldens.",
      "locshade-replay"};
  app.footer(kExamples);
  ReplayOptions options;
  std::string strokes, scene, frames = "all", size = "1280x720", format = "png", view = "toon",
                              background = "#333333", up = "auto", device, exportPath, animation;
  bool profile = false, quiet = false;
  BakeArguments bakeArguments;
  app.add_option("STROKES", strokes, "stroke log (JSON, docs/stroke-log.md)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("SCENE", scene, "glTF scene (.gltf or .glb) with the animation")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("-o,--out", options.outDir,
                 "output folder (created if missing; frames of another run there are refused "
                 "unless --overwrite)")
      ->default_str("./locshade-out");
  app.add_option("--frames", frames,
                 "frames to render: all (every frame of the animation at the log's fps; a static "
                 "scene renders frame 0), keys (keyframes only), A-B, A-B:step or A")
      ->default_str("all");
  app.add_option("--size", size, "image size WIDTHxHEIGHT (also the aspect of screen samples)")
      ->default_str("1280x720");
  app.add_option("--format", format, "png (8-bit sRGB) or exr (half-float linear)")
      ->default_str("png");
  app.add_option("--view", view,
                 "toon (the shading), offset (heat map of light 0's diffuse offset o, "
                 "clamped to [-1, 1]: blue -1, white 0, red +1, darker where L.N is low), contours "
                 "(lines of L.N + o every 0.1 over the shading, as the "
                 "paper's Figure 4), before-after (unedited | edited side by side), classes "
                 "(lit / shade / highlight of lights 0-2 in R, G, B: 0, 128 or 255, for "
                 "comparing renderers)")
      ->default_str("toon");
  app.add_option("--background", background,
                 "where no surface is drawn: #rrggbb, #rrggbbaa, r,g,b in [0, 1] (sRGB) or "
                 "transparent")
      ->default_str("#333333");
  app.add_option("--animation", animation,
                 "the clip to play, by name or index ('locshade-replay info SCENE' lists them); "
                 "a log without \"animation\" plays it, a log naming another clip is refused "
                 "(default: the log's, else the first)");
  app.add_option("--up", up,
                 "the default camera's up axis when neither the log nor the scene has a camera: "
                 "auto (glTF's +Y; +Z only for a static scene tallest along Z), y or z")
      ->default_str("auto");
  app.add_flag("--profile", profile,
               "print the per-stroke timing table (the paper's Table 1 columns), also with -q");
  app.add_option("--export", exportPath,
                 "write the edited scene: .glb (one file) or .gltf (JSON with a .bin beside it)");
  addBakeOptions(app, bakeArguments);
  app.add_option("--device", device,
                 "Vulkan device name substring (default: a GPU if present, else lavapipe)");
  app.add_flag("--cpu-reference", options.editor.cpuReference,
               "evaluate edits with the fp64 CPU path (for checking)");
  app.add_flag("--skip-noop-strokes", options.editor.skipNoopStrokes,
               "skip boundary strokes whose painted area is already in the intended state "
               "(default: error)");
  app.add_flag("--strict", options.strict,
               "make every warning an error (exit 2), e.g. a stroke past the animation's end");
  app.add_flag("--overwrite", options.overwrite,
               "remove frames of another run from the output folder instead of refusing");
  app.add_flag("--chunk", options.chunk,
               "one chunk of a render-farm split (docs/farm.md): needs --frames A-B; writes its "
               "frames and DIR/report.A-B.json (not report.json), leaves other frames to "
               "'locshade-replay assemble DIR', which checks and merges them and writes the "
               "export once");
  app.add_flag("-q,--quiet", quiet,
               "no progress and no summary (errors, warnings and --profile still print)");
  app.set_version_flag("--version", std::string("locshade-replay ") + replay::kVersion);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return handleParseError(app, e);
  }
  return guarded([&] {
    options.strokes = strokes;
    options.scene = scene;
    options.frames = replay::parseFrames(frames);
    parseSize(size, options.width, options.height);
    options.format = chooseFrom("--format", format, {"png", "exr"}) == "exr"
                         ? replay::ImageFormat::Exr
                         : replay::ImageFormat::Png;
    options.view = *session::findView(
        chooseFrom("--view", view, {"toon", "offset", "contours", "before-after", "classes"}));
    options.background = parseBackground(background);
    options.up = parseUpAxis(up);
    if (!animation.empty()) options.animation = animation;
    options.device = device;
    if (!exportPath.empty()) options.exportPath = exportPath;
    const BakeRequest bake = bakeFrom(bakeArguments);
    options.mtoon = bake.mtoon;
    options.faceMap = bake.faceMap;
    if (!quiet)
      options.onDevice = [](const gpu::DeviceInfo& d) {
        std::printf("device: %s\n", d.describe().c_str());
        std::fflush(stdout);
      };
    options.onWarning = [](const std::string& w) { printWarning(w); };
    if (!quiet) options.progress = progressPrinter();
    ReplayResult result;
    try {
      result = replay::runReplay(options);
    } catch (const Error& e) {
      throw Error(withArgumentHint(e.what(), strokes), e.kind());
    }
    if (!quiet) {
      for (const auto& note : result.notes) std::printf("note: %s\n", note.c_str());
      std::printf("%zu stroke(s), %zu keyframe(s), %zu frame(s) in %.2f s -> %s\n",
                  result.strokes.size(), result.keyframes.size(), result.frames.size(),
                  result.totalMs / 1000.0, options.outDir.string().c_str());
      printWritten(result);
      if (!result.keptFrames.empty())
        std::printf("kept %zu frame(s) of an earlier run of the same shot in %s\n",
                    result.keptFrames.size(), options.outDir.string().c_str());
      if (!result.removedFrames.empty())
        std::printf("removed %zu frame(s) of another run (--overwrite)\n",
                    result.removedFrames.size());
    }
    if (profile) printProfile(result);
    return kExitOk;
  });
}

}  // namespace locshade::cli
