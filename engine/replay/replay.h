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

#include "bake/face_map.h"
#include "bake/mtoon.h"
#include "gpu/context.h"
#include "render/renderer.h"
#include "render/view.h"
#include "replay/frames.h"
#include "replay/info.h"
#include "session/memory.h"
#include "session/record.h"
#include "session/settings.h"
#include "session/views.h"

namespace locshade::replay {

enum class ImageFormat { Png, Exr };

// Strokes from which a replay announces how many it is about to apply and
// shows their progress (ReplayOptions::strokeProgress): about 2 to 15 s of
// strokes, where a run would otherwise sit silent before its first frame.
inline constexpr std::size_t kAnnounceStrokes = 1000;

// The most frames a run renders without an explicit --frames: over an hour
// of 24 fps animation, about 30 min of rendering at 720p here. A longer shot
// (a 1 KB glTF may hold a 27-hour animation) is refused with a message
// naming --frames: a render farm splits such a shot (docs/farm.md), and
// --frames all renders it whole when that is meant.
inline constexpr int kMaxDefaultFrames = 100'000;
// The views of --view (session/views.h: one table for the replay and the painter).
using session::View;

// #333333: far from both tones of a white mesh (lit 1.0, shade 0.4 linear =
// 0.66 sRGB) and from black ink lines, and neutral in hue.
inline constexpr glm::vec4 kDefaultBackground{0.2f, 0.2f, 0.2f, 1.0f};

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
  // Whether --frames was given. Without it, a shot of more than
  // kMaxDefaultFrames frames is refused rather than rendered whole.
  bool framesGiven = false;
  std::uint32_t width = 1280;
  std::uint32_t height = 720;
  ImageFormat format = ImageFormat::Png;
  View view = View::Toon;
  std::optional<std::filesystem::path> exportPath;  // edited .glb
  // --bake mtoon: the export's materials also get VRMC_materials_mtoon with
  // the offsets of mtoon->frame baked (bake/mtoon.h); needs exportPath.
  std::optional<bake::MToonOptions> mtoon;
  // --bake face-map: the face threshold map of faceMap->face at
  // faceMap->frame (bake/face_map.h), written into outDir as face-map.*
  // and, with exportPath, into the export too.
  std::optional<bake::FaceMapOptions> faceMap;
  std::string device;              // device name substring, empty: by capability
  session::EditorSettings editor;  // --cpu-reference, --skip-noop-strokes
  // Where no surface is drawn, sRGB and alpha (--background): opaque by
  // default, so that light meshes show against any viewer's page; alpha 0
  // (--background transparent) leaves the background out.
  glm::vec4 background = kDefaultBackground;
  // --animation: the clip to play, by name or index (session::withAnimation:
  // a log without "animation" plays it, a log naming another is refused).
  std::optional<std::string> animation;
  // The default camera's up axis (no camera in the log or the scene):
  // nullopt chooses it by the spec's rule (render::chooseUpAxis).
  std::optional<render::UpAxis> up;
  // The memory the run may need, estimated before the scene is decoded
  // (--max-memory, session/memory.h); a scene past it is refused.
  std::uint64_t maxMemory = session::kDefaultMaxMemory;
  bool strict = false;  // every warning is an error (Kind::InvalidInput)
  // Remove frames of another run from outDir (see runReplay), and let the
  // export replace a file that is not an earlier export (replay/export_target.h).
  bool overwrite = false;
  // One chunk of a render-farm split (--chunk, docs/farm.md): the report is
  // named by the range (chunkReportFileName in replay/output_folder.h) and
  // records each frame's SHA-256; frames of other chunks in outDir are left
  // for the assemble step (replay/assemble.h) to check, as are temporaries
  // (their writer may be alive on another host); no export, which the
  // assemble step writes once. Needs a Range of frames.
  bool chunk = false;
  bool writeFrames = true;  // false: no frame rendered or written (an export-only run)
  bool writeReport = true;  // false: no report (the assemble step writes the merged one)
  gpu::Validation validation = gpu::Validation::Off;
  std::function<void(const gpu::DeviceInfo&)> onDevice;  // once the device is open
  std::function<void(const std::string&)> onWarning;     // each warning as it is found
  std::function<void(const Progress&)> progress;         // called after every frame
  // A log of at least kAnnounceStrokes strokes: called with (0, total)
  // before the first is applied and (done, total) after each.
  std::function<void(std::size_t done, std::size_t total)> strokeProgress;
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
  std::string sha256;     // of the file written; chunks only (the assemble step checks it)
};

// Consecutive rendered frames that share a camera and lights, as resolved
// (report.json "views").
struct ViewRange {
  int first = 0, last = 0;  // frames, inclusive, in render order
  render::CameraState camera;
  std::vector<render::LightState> lights;
};

struct ReplayResult {
  gpu::DeviceInfo device;
  std::string strokesSha256, sceneSha256;
  int frameCount = 0;  // frames in the shot
  std::vector<int> keyframes;
  std::vector<StrokeRecord> strokes;
  std::vector<FrameRecord> frames;
  std::vector<std::filesystem::path> outputs;  // every file this run wrote
  // Frames in outDir from an earlier run: of the same shot (another chunk),
  // left in place; of another shot, removed with --overwrite.
  std::vector<std::filesystem::path> keptFrames, removedFrames;
  std::vector<std::string> notes;
  std::vector<std::string> warnings;      // also sent to ReplayOptions::onWarning
  std::string cameraSource, lightSource;  // "log", "scene" or "default"
  std::string upAxis;                     // of the default camera: "y" or "z"
  // What the scene holds and how the shot sees it (report.json "scene").
  SceneInfo scene;
  std::vector<ViewRange> views;
  std::optional<bake::MToonBake> mtoon;  // --bake mtoon: what was baked
  std::optional<bake::FaceMap> faceMap;  // --bake face-map: what was baked
  // Messages of the Vulkan validation layer (only with options.validation).
  std::vector<std::string> validationMessages;
  double loadMs = 0.0, strokesMs = 0.0, framesMs = 0.0, totalMs = 0.0;
};

// Runs the whole replay. Invalid input (log, scene, options) throws
// locshade::Error with Kind::InvalidInput before anything is written.
// Warnings (a stroke or requested frame past the shot's last frame: the pose
// is held) go to the result and onWarning; with `strict` the first one is an
// error instead. outDir: frames there that this run will not write are
// another run's; they are left in place when outDir/report.json shows the
// same shot (log, scene, size, view, format and background: another chunk of
// a render-farm split), removed with `overwrite`, and refused otherwise (an
// error naming --overwrite), so a report never sits beside frames it does
// not describe. A chunk (options.chunk) leaves that check to the assemble
// step, since other chunks may be writing the folder at the same time.
ReplayResult runReplay(const ReplayOptions& options);

// Name of frame f's image: "frame.0042.png" (4 digits, more when needed).
std::string frameFileName(int frame, ImageFormat format);

}  // namespace locshade::replay
