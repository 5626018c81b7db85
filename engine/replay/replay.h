#pragma once
// locshade-replay's engine entry point: replays a stroke log against a glTF
// animation and renders frames, a report and (optionally) an edited scene.
// It is one user of the editing session (session/session.h): the log's
// strokes are applied to a session one by one, then the frames rendered.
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
#include "session/record.h"
#include "session/settings.h"

namespace locshade::replay {

enum class ImageFormat { Png, Exr };
enum class View { Toon, Offset, Contours, BeforeAfter };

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
  session::EditorSettings editor;                   // --cpu-reference, --skip-noop-strokes
  bool writeFrames = true;
  gpu::Validation validation = gpu::Validation::Off;
  std::function<void(const Progress&)> progress;  // called after every frame
};

// Per stroke: what the paper's Table 1 reports, and more (session/record.h).
using session::StrokeRecord;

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
