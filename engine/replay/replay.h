#pragma once
// locshade-replay's engine entry point: replays a stroke log against a glTF
// animation and renders frames, a report and (optionally) an edited scene.
// Everything the CLI prints comes back through ReplayResult or the progress
// callback; the engine itself never prints or exits.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gpu/context.h"
#include "render/renderer.h"
#include "replay/frames.h"

namespace locshade::replay {

enum class ImageFormat { Png, Exr };
enum class View { Toon, Offset, Contours, BeforeAfter, Classes };

struct Progress {
  std::size_t framesDone = 0;
  std::size_t framesTotal = 0;
  double elapsedSeconds = 0.0;
};

struct ReplayOptions {
  std::filesystem::path strokes;  // the stroke log (JSON)
  std::filesystem::path scene;    // .gltf or .glb
  std::filesystem::path outDir = "locshade-out";
  FrameSelection frames;  // default: every frame of the animation
  std::uint32_t width = 1280;
  std::uint32_t height = 720;
  ImageFormat format = ImageFormat::Png;
  View view = View::Toon;
  std::optional<std::filesystem::path> exportPath;  // edited .glb
  std::string device;                               // device name substring, empty: by capability
  bool cpuReference = false;     // evaluate edits with the fp64 CPU path (checking)
  bool skipNoopStrokes = false;  // boundary strokes with no constraint are skipped, not errors
  bool writeFrames = true;
  gpu::Validation validation = gpu::Validation::Off;
  std::function<void(const Progress&)> progress;  // called after every frame
};

// Per stroke: what the paper's Table 1 reports, and more.
struct StrokeRecord {
  std::size_t index = 0;
  int frame = 0;
  std::string brush;
  std::string channel;
  int light = 0;
  int instance = 0;
  std::size_t cVertices = 0;         // welded vertices in C
  std::size_t dVertices = 0;         // welded vertices in D (the stroke region)
  std::size_t constraintPoints = 0;  // l: constraint points of the last solve (refinement's too)
  std::size_t constraints = 0;       // RBF centres (|{w_i}|): l for a dense solve, fewer greedy
  std::string solver;                // how the last solve ran (edit::RbfFit::method)
  std::size_t refinePasses = 0;
  double residual = 0.0;
  double condition = 0.0;
  double fracCOk = 0.0;
  double regionError = 0.0;
  bool skipped = false;
  std::string note;
  // Milliseconds.
  double poseMs = 0.0, footprintMs = 0.0, constraintsMs = 0.0, solveMs = 0.0, evalMs = 0.0,
         smoothMs = 0.0, transferMs = 0.0, totalMs = 0.0;
};

struct FrameRecord {
  int frame = 0;
  double blendMs = 0.0;
  render::FrameTimings gpu;
  double renderMs = 0.0;  // CPU wall time of pose + blend + render + readback
  double writeMs = 0.0;   // image encoding + write (on a writer thread)
  bool reused = false;    // identical to the previous frame: not re-rendered
};

struct ReplayResult {
  gpu::DeviceInfo device;
  std::string strokesSha256, sceneSha256;
  int frameCount = 0;  // frames in the shot
  std::vector<int> keyframes;
  std::vector<StrokeRecord> strokes;
  std::vector<FrameRecord> frames;
  std::vector<std::filesystem::path> outputs;
  std::vector<std::string> notes;
  // Messages of the Vulkan validation layer (only with options.validation).
  std::vector<std::string> validationMessages;
  double loadMs = 0.0, strokesMs = 0.0, framesMs = 0.0, totalMs = 0.0;
};

// Runs the whole replay. Invalid input (log, scene, options) throws
// locshade::Error with Kind::InvalidInput before anything is written.
ReplayResult runReplay(const ReplayOptions& options);

// Name of frame f's image: "frame.0042.png" (4 digits, more when needed).
std::string frameFileName(int frame, ImageFormat format);

}  // namespace locshade::replay
