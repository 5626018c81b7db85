// locshade-replay: replays a stroke log against a glTF animation. This file
// only parses arguments into ReplayOptions, prints, and picks the exit code:
// 0 success, 2 invalid input or usage, 1 any other failure.
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <malloc.h>
#include <cstdio>
#include <iostream>
#include <string>

#include "error.h"
#include "replay/replay.h"
#include "replay/version.h"

namespace {

using locshade::replay::ReplayOptions;
using locshade::replay::ReplayResult;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitInvalid = 2;

const char* kExamples = R"(Examples:
  Replay a log over every frame of the animation into ./locshade-out:
    locshade-replay strokes/cesiumman-shade.json assets/CesiumMan/CesiumMan.gltf
  Only the keyframes, at 640x360, with the per-stroke profile:
    locshade-replay strokes.json scene.glb --frames keys --size 640x360 --profile
  One chunk of a render-farm split (frames 0..49, then 50..99 elsewhere):
    locshade-replay strokes.json scene.glb --frames 0-49 -o shot/
  Unedited and edited shading side by side, every 4th frame:
    locshade-replay strokes.json scene.glb --frames 0-96:4 --view before-after
  Export the edits for other tools:
    locshade-replay strokes.json scene.glb --frames keys --export edited.glb

Outputs: DIR/frame.NNNN.png (or .exr) per frame, DIR/report.json.
Exit codes: 0 success, 2 invalid input or usage, 1 other failure.)";

void parseSize(const std::string& text, ReplayOptions& options) {
  unsigned w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    throw locshade::Error("--size: expected WIDTHxHEIGHT such as 1280x720, got '" + text + "'");
  options.width = w;
  options.height = h;
}

void printProfile(const ReplayResult& result) {
  // The columns of the paper's Table 1, then the rest of the split.
  std::printf("%6s %6s %-9s %7s %7s %6s %6s %8s %8s %8s %8s %8s %9s %9s\n", "stroke", "frame",
              "brush", "#C", "#Verts", "l", "|w|", "solve", "eval", "smooth", "transfer", "total",
              "frac_C_ok", "region_err");
  for (const auto& s : result.strokes) {
    // Region fidelity applies to the boundary brushes only.
    char fidelity[64] = "        -         -";
    if (locshade::edit::isBoundary(s.brush))
      std::snprintf(fidelity, sizeof(fidelity), "%9.4f %9.4f", s.fracCOk, s.regionError);
    std::printf("%6zu %6d %-9s %7zu %7zu %6zu %6zu %8.3f %8.3f %8.3f %8.3f %8.3f %s\n", s.index,
                s.frame, locshade::edit::describe(s.brush).c_str(), s.cVertices, s.dVertices,
                s.constraintPoints, s.constraints, s.solveMs, s.evalMs, s.smoothMs, s.transferMs,
                s.totalMs, fidelity);
  }
  std::printf(
      "(milliseconds; #Verts = vertices in the stroke region D, l = constraint points, |w| = RBF "
      "weights: fewer than l when the greedy solver chose a subset)\n");
}

}  // namespace

int main(int argc, char** argv) {
  // llvmpipe frees and re-allocates its per-frame memory; without this glibc
  // returns it to the kernel every frame (~4,000 page faults per 720p frame,
  // 16.7 ms instead of 11.7 ms; ../shared/guide/pitfalls.md).
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
  // Setting the trim threshold freezes glibc's mmap threshold at 128 KiB, so
  // every large Eigen matrix of an RBF solve would be a fresh mmap whose pages
  // fault in (measured: about half the time of a dense solve at l = 2,900).
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);

  CLI::App app{
      "locshade-replay: replays a stroke log (locally controllable stylized shading, Todo et al. "
      "2007)\n"
      "against a glTF animation and writes toon-shaded frames, a report and optionally the edited "
      "scene."};
  app.footer(kExamples);
  ReplayOptions options;
  std::string strokes, scene, frames = "all", size = "1280x720", format = "png", view = "toon",
                              device, exportPath;
  bool profile = false, quiet = false;
  app.add_option("STROKES", strokes, "stroke log (JSON, see the stroke-log spec)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("SCENE", scene, "glTF scene (.gltf or .glb) with the animation")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("-o,--out", options.outDir, "output folder (created if missing)")
      ->default_str("./locshade-out");
  app.add_option(
         "--frames", frames,
         "frames to render: all (every frame of the animation at the log's fps; a static scene "
         "renders frame 0), keys (keyframes only), A-B, A-B:step or A")
      ->default_str("all");
  app.add_option("--size", size, "image size WIDTHxHEIGHT (also the aspect of screen samples)")
      ->default_str("1280x720");
  app.add_option("--format", format, "png (8-bit sRGB) or exr (half-float linear)")
      ->check(CLI::IsMember({"png", "exr"}))
      ->default_str("png");
  app.add_option(
         "--view", view,
         "toon (the shading), offset (heat map of the offset: blue negative, red positive), "
         "contours "
         "(lines of L.N + o every 0.1 over the shading, as the paper's Figure 4), before-after "
         "(unedited | edited side by side), classes (lit / shade / highlight of lights 0-2 in "
         "R, G, B: 0, 128 or 255, for comparing renderers)")
      ->check(CLI::IsMember({"toon", "offset", "contours", "before-after", "classes"}))
      ->default_str("toon");
  app.add_flag("--profile", profile,
               "print the per-stroke timing table (the paper's Table 1 columns)");
  app.add_option("--export", exportPath,
                 "write the edited scene as .glb (offsets as vertex attributes)");
  app.add_option("--device", device,
                 "Vulkan device name substring (default: a GPU if present, else lavapipe)");
  app.add_flag("--cpu-reference", options.editor.cpuReference,
               "evaluate edits with the fp64 CPU path (for checking)");
  app.add_flag(
      "--skip-noop-strokes", options.editor.skipNoopStrokes,
      "skip boundary strokes whose painted area is already in the intended state (default: error)");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.set_version_flag("--version", std::string("locshade-replay ") + locshade::replay::kVersion);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitInvalid;
  }

  try {
    options.strokes = strokes;
    options.scene = scene;
    options.frames = locshade::replay::parseFrames(frames);
    parseSize(size, options);
    options.format =
        format == "exr" ? locshade::replay::ImageFormat::Exr : locshade::replay::ImageFormat::Png;
    options.view = view == "offset"         ? locshade::replay::View::Offset
                   : view == "contours"     ? locshade::replay::View::Contours
                   : view == "before-after" ? locshade::replay::View::BeforeAfter
                   : view == "classes"      ? locshade::replay::View::Classes
                                            : locshade::replay::View::Toon;
    options.device = device;
    if (!exportPath.empty()) options.exportPath = exportPath;
    if (!quiet && isatty(STDERR_FILENO)) {
      options.progress = [](const locshade::replay::Progress& p) {
        const double eta = p.framesDone ? p.elapsedSeconds / double(p.framesDone) *
                                              double(p.framesTotal - p.framesDone)
                                        : 0.0;
        std::fprintf(stderr, "\rframe %zu/%zu  %.1f s elapsed  ~%.1f s left   ", p.framesDone,
                     p.framesTotal, p.elapsedSeconds, eta);
        if (p.framesDone == p.framesTotal) std::fprintf(stderr, "\n");
      };
    }
    const ReplayResult result = locshade::replay::runReplay(options);
    if (!quiet) {
      std::printf("device: %s\n", result.device.describe().c_str());
      for (const auto& note : result.notes) std::printf("note: %s\n", note.c_str());
      std::printf("%zu stroke(s), %zu keyframe(s), %zu frame(s) in %.2f s -> %s\n",
                  result.strokes.size(), result.keyframes.size(), result.frames.size(),
                  result.totalMs / 1000.0, options.outDir.string().c_str());
      if (profile) printProfile(result);
    }
    return kExitOk;
  } catch (const locshade::Error& e) {
    std::fprintf(stderr, "locshade-replay: error: %s\n", e.what());
    return e.kind() == locshade::Error::Kind::InvalidInput ? kExitInvalid : kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "locshade-replay: error: %s\n", e.what());
    return kExitFailure;
  }
}
