#include "replay/replay.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <set>
#include <thread>
#include <tuple>

#include "clock.h"
#include "edit/stroke_log.h"
#include "error.h"
#include "io/atomic_file.h"
#include "io/image_queue.h"
#include "io/sha256.h"
#include "replay/export_face_map.h"
#include "replay/export_target.h"
#include "replay/output_folder.h"
#include "replay/report.h"
#include "scene/load.h"
#include "session/memory.h"
#include "session/session.h"
#include "text.h"

namespace locshade::replay {
namespace {

void checkOptions(const ReplayOptions& o) {
  // 16384 is the smallest maxImageDimension2D any Vulkan 1.3 device may have
  // beyond the required 4096 on desktop parts; above it we refuse clearly.
  if (o.width == 0 || o.height == 0 || o.width > 16384 || o.height > 16384)
    throw Error("--size: width and height must be 1..16384, got " + std::to_string(o.width) + "x" +
                std::to_string(o.height));
  if (o.exportPath) {
    std::string ext = o.exportPath->extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".glb" && ext != ".gltf")
      throw Error(
          "--export: expected a path ending in .glb (one binary file) or .gltf (JSON with "
          "a .bin beside it), got '" +
          o.exportPath->string() + "'");
    checkExportTarget("--export", *o.exportPath,
                      {{"the scene", o.scene}, {"the stroke log", o.strokes}}, o.overwrite);
  }
  if (o.mtoon && !o.exportPath)
    throw Error("--bake mtoon: needs --export PATH.glb (the bake writes the exported scene)");
  if (o.mtoon && o.mtoon->frame < 0)
    throw Error("--bake-frame: expected a frame >= 0, got " + std::to_string(o.mtoon->frame));
  if (o.mtoon) bake::checkBakeSize(o.mtoon->texture.size);
  if (o.faceMap && o.faceMap->frame < 0)
    throw Error("--bake-frame: expected a frame >= 0, got " + std::to_string(o.faceMap->frame));
  if (o.faceMap) bake::checkBakeSize(o.faceMap->texture.size);
  if (o.faceMap && o.faceMap->bits != 8 && o.faceMap->bits != 16)
    throw Error("--face-bits: 8 or 16, got " + std::to_string(o.faceMap->bits));
  if (o.chunk && o.frames.kind != FrameSelection::Kind::Range)
    throw Error("--chunk: expected --frames A-B (or A), the chunk's range, got --frames " +
                describeFrames(o.frames));
  if (o.chunk && (o.exportPath || o.mtoon || o.faceMap))
    throw Error(
        "--chunk: a chunk writes no --export or --bake (every chunk would write it); pass them "
        "to the assemble step: locshade-replay assemble DIR --export PATH");
  if (o.chunk && o.overwrite)
    throw Error("--chunk: not with --overwrite (a chunk leaves other frames to the assemble step)");
  if (o.format == ImageFormat::Png && o.view == View::BeforeAfter && o.width > 8192)
    throw Error("--size: before-after doubles the width; at most 8192 wide");
}

// Everything a frame's image depends on besides the fixed scene and settings:
// the posed nodes and weights, camera, lights and the keyframe blend. Equal
// signatures give equal images, so such a frame is copied, not re-rendered.
std::vector<double> frameSignature(const scene::Pose& pose, const render::FrameState& state,
                                   const edit::BlendKey& blend) {
  std::vector<double> s;
  for (const glm::mat4& m : pose.world)
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) s.push_back(m[c][r]);
  for (const auto& w : pose.weights) s.insert(s.end(), w.begin(), w.end());
  const render::CameraState& cam = state.camera;
  s.insert(s.end(), {cam.eye.x, cam.eye.y, cam.eye.z, cam.target.x, cam.target.y, cam.target.z,
                     cam.up.x, cam.up.y, cam.up.z, cam.yfov, cam.znear, cam.zfar});
  for (const render::LightState& l : state.lights)
    s.insert(s.end(), {double(static_cast<std::uint32_t>(l.type)), l.position.x, l.position.y,
                       l.position.z, l.direction.x, l.direction.y, l.direction.z, l.color.x,
                       l.color.y, l.color.z, l.cosOuter, l.cosInner, l.range});
  s.insert(s.end(), {double(blend.a), double(blend.b), blend.t});
  return s;
}

// Where the shot's camera and lights come from, and the default camera's axis.
void describeSources(const session::Shot& shot, ReplayResult& result) {
  result.cameraSource = shot.cameraSource();
  result.lightSource = shot.lightSource();
  result.upAxis = shot.up == render::UpAxis::Z ? "z" : "y";
}

// The scene's facts, and the notes a first run needs: a guessed camera (and
// how to change it), normals the loader computed.
void describeScene(const session::Shot& shot, const std::string& clipReason, ReplayResult& result) {
  result.scene = replay::describeScene(shot);
  if (!clipReason.empty()) result.scene.clipReason = clipReason;
  if (result.scene.cameraSource == "default")
    result.notes.push_back("camera: " + result.scene.cameraReason);
  for (const std::string& computed : result.scene.computed)
    result.notes.push_back("computed " + computed);
}

void warn(const ReplayOptions& options, ReplayResult& result, const std::string& message) {
  if (options.strict) throw Error(message + " (--strict makes every warning an error)");
  result.warnings.push_back(message);
  if (options.onWarning) options.onWarning(message);
}

// Stroke frames and requested frames past the last frame at which anything
// moves: legal (the pose is held), but usually a mistake.
void warnAboutFrames(const session::Shot& shot, const edit::StrokeLog& log,
                     const std::string& logName, const ReplayOptions& options,
                     ReplayResult& result) {
  const int last = shot.lastMovingFrame();
  const std::string why = shot.animation >= 0
                              ? "the animation has " + std::to_string(shot.frameCount) +
                                    " frames at " + formatNumber(shot.fps) + " fps"
                              : "the scene has no animation";
  const std::string lastText = "the shot's last frame " + std::to_string(last) + " (" + why + ")";
  for (std::size_t i = 0; i < log.strokes.size(); ++i) {
    const int frame = log.strokes[i].frame;
    if (frame > last)
      warn(options, result,
           logName + ": strokes[" + std::to_string(i) + "].frame: " + std::to_string(frame) +
               " is past " + lastText + "; the pose of frame " + std::to_string(last) +
               " is held, and the stroke edits it");
  }
  const int bakeFrame = options.mtoon     ? options.mtoon->frame
                        : options.faceMap ? options.faceMap->frame
                                          : 0;
  if ((options.mtoon || options.faceMap) && bakeFrame > last)
    warn(options, result,
         "--bake-frame: " + std::to_string(bakeFrame) + " is past " + lastText +
             "; the bake blends the keyframes at that frame as the frames would");
  if (options.frames.kind == FrameSelection::Kind::Range && options.frames.last > last)
    warn(options, result,
         "--frames: " + std::to_string(options.frames.last) + " is past " + lastText +
             "; frames after it hold that frame's pose");
}

void checkDefaultFrames(const session::Shot& shot, const ReplayOptions& options) {
  if (options.framesGiven || options.frames.kind != FrameSelection::Kind::All ||
      shot.frameCount <= kMaxDefaultFrames)
    return;
  const std::string why = shot.animation >= 0 ? "animation " + std::to_string(shot.animation) +
                                                    " at " + formatNumber(shot.fps) + " fps"
                                              : "the log's keys";
  throw Error("--frames: not given, and the shot has " + std::to_string(shot.frameCount) +
              " frames (" + why + "), more than the " + std::to_string(kMaxDefaultFrames) +
              " a run renders by default: give --frames all to render every one, or a range "
              "such as --frames 0-" +
              std::to_string(kMaxDefaultFrames - 1) +
              " (a render farm splits a long shot into chunks: docs/farm.md)");
}

void prepareOutputFolder(const ReplayOptions& options, const std::vector<int>& frames,
                         ReplayResult& result) {
  // A chunk's neighbours may be mid-write (no report yet, temporaries of a
  // live process on another host): the assemble step checks the folder.
  if (options.chunk) {
    std::filesystem::create_directories(options.outDir);
    return;
  }
  std::set<std::string> names;
  for (int f : frames) names.insert(frameFileName(f, options.format));
  const FolderCheck check =
      checkOutputFolder(options.outDir, names, frameIdentity(options, result), options.overwrite);
  result.keptFrames = check.kept;
  result.removedFrames = check.removed;
  std::filesystem::create_directories(options.outDir);
  // Temporaries of frames and reports that a killed run left (io/atomic_file.h).
  io::removeStaleTemporaries(options.outDir, [](std::string_view name) {
    return isReportFileName(name) || isFrameFileName(name);
  });
}

// Adds frame `frame`'s camera and lights to the view ranges.
void recordView(int frame, const render::FrameState& state, ReplayResult& result) {
  const auto sameCamera = [](const render::CameraState& a, const render::CameraState& b) {
    return a.eye == b.eye && a.target == b.target && a.up == b.up && a.yfov == b.yfov &&
           a.znear == b.znear && a.zfar == b.zfar;
  };
  const auto sameLights = [](const std::vector<render::LightState>& a,
                             const std::vector<render::LightState>& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const auto& x, const auto& y) {
      return x.type == y.type && x.position == y.position && x.direction == y.direction &&
             x.color == y.color && x.cosOuter == y.cosOuter && x.cosInner == y.cosInner &&
             x.range == y.range;
    });
  };
  if (!result.views.empty() && result.views.back().last + 1 == frame &&
      sameCamera(result.views.back().camera, state.camera) &&
      sameLights(result.views.back().lights, state.lights)) {
    result.views.back().last = frame;
    return;
  }
  result.views.push_back({frame, frame, state.camera, state.lights});
}

void renderFrames(session::Session& session, const ReplayOptions& options,
                  const std::vector<int>& frames, Clock::time_point start, ReplayResult& result) {
  const session::Shot& shot = session.shot();
  const auto framesStart = Clock::now();
  result.frames.resize(frames.size());
  // Two writers overlap encoding with rendering; four frames in flight
  // bound the memory (4 x 3.7 MB at 720p).
  io::ImageQueue queue(2, 4);
  std::vector<double> lastSignature;
  render::FrameImage lastImage;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    FrameRecord& record = result.frames[i];
    record.frame = frames[i];
    const auto frameStart = Clock::now();
    const session::PosedFrame frame = shot.frame(frames[i]);
    recordView(frames[i], frame.state(), result);
    std::vector<double> signature = frameSignature(
        frame.pose(), frame.state(), session.offsets().timeline().blendKey(frames[i]));
    render::FrameImage image;
    if (!lastImage.pixels.empty() && signature == lastSignature) {
      image = lastImage;  // same pose, view, lights and offsets: same pixels
      record.reused = true;
    } else {
      image = session.render(frame, options.view, nullptr, &record.gpu, &record.blendMs);
      lastImage = image;
      lastSignature = std::move(signature);
    }
    record.renderMs = msSince(frameStart);
    if (options.writeFrames) {
      const auto path = options.outDir / frameFileName(frames[i], options.format);
      result.outputs.push_back(path);
      queue.submit({path, image.width, image.height, image.isFloat, std::move(image.pixels),
                    &record.writeMs});
    }
    if (options.progress) options.progress({i + 1, frames.size(), msSince(start) / 1000.0});
  }
  queue.finish();
  // What the assemble step compares each frame on disk with.
  if (options.chunk)
    for (FrameRecord& record : result.frames)
      record.sha256 = io::sha256File(options.outDir / frameFileName(record.frame, options.format));
  result.framesMs = msSince(framesStart);
}

}  // namespace

std::string frameFileName(int frame, ImageFormat format) {
  char name[64];
  std::snprintf(name, sizeof(name), "frame.%04d.%s", frame,
                format == ImageFormat::Exr ? "exr" : "png");
  return name;
}

ReplayResult runReplay(const ReplayOptions& options) {
  const auto start = Clock::now();
  ReplayResult result;
  checkOptions(options);

  // Everything that can be refused is checked before anything is written.
  edit::StrokeLog log = edit::loadStrokeLog(options.strokes);
  // The budget is checked from what the scene declares, before it is decoded.
  session::MemoryEstimate estimate;
  const scene::Scene scene =
      session::loadScene(options.scene, options.maxMemory,
                         {options.width, options.height, options.format == ImageFormat::Exr,
                          options.view == View::BeforeAfter},
                         &estimate);
  // Which clip plays, said in the report: the option's when the log names none.
  const std::string clipReason =
      options.animation && !log.animation ? "--animation " + *options.animation : "";
  if (options.animation)
    log =
        session::withAnimation(std::move(log), *options.animation, scene, options.strokes.string());
  result.strokesSha256 = io::sha256File(options.strokes);
  result.sceneSha256 = io::sha256File(options.scene);

  gpu::ContextOptions contextOptions;
  contextOptions.validation = options.validation;
  contextOptions.deviceName = options.device;
  gpu::Context context(contextOptions);
  result.device = context.info();
  if (options.onDevice) options.onDevice(result.device);

  session::SessionSettings settings;
  settings.render.width = options.width;
  settings.render.height = options.height;
  settings.render.floatColor = options.format == ImageFormat::Exr;
  settings.render.background = options.background;
  settings.editor = options.editor;
  settings.up = options.up;
  settings.strokeMemory = session::strokeMemory(options.maxMemory, estimate);
  session::Session session(context, scene, log, settings);
  const session::Shot& shot = session.shot();
  result.notes = shot.notes;
  result.frameCount = shot.frameCount;
  describeSources(shot, result);
  describeScene(shot, clipReason, result);
  const std::string logName = options.strokes.string();
  checkDefaultFrames(shot, options);
  session.checkLog(log, logName);
  warnAboutFrames(shot, log, logName, options, result);
  result.loadMs = msSince(start);

  // Strokes replay in full, in log order, whatever frames are rendered: a
  // chunk of a shot renders exactly what the whole shot would.
  const auto strokesStart = Clock::now();
  std::function<void(std::size_t)> applied;
  if (options.strokeProgress && log.strokes.size() >= kAnnounceStrokes) {
    options.strokeProgress(0, log.strokes.size());
    applied = [&](std::size_t done) { options.strokeProgress(done, log.strokes.size()); };
  }
  result.strokes = session.applyLog(log, logName, applied);
  result.strokesMs = msSince(strokesStart);
  for (const StrokeRecord& record : result.strokes)
    if (const std::string coarse = session::coarseStrokeWarning(record); !coarse.empty())
      warn(options, result, logName + ": " + coarse);
  result.keyframes = session.keyframes();

  // The bake before any frame: a material it refuses leaves nothing written.
  if (options.mtoon) {
    result.mtoon = bake::bakeMToon(context, session, *options.mtoon);
    for (const std::string& note : result.mtoon->notes) result.notes.push_back(note);
  }
  if (options.faceMap) {
    result.faceMap = bake::bakeFaceMap(context, session, *options.faceMap);
    for (const std::string& note : result.faceMap->notes) result.notes.push_back(note);
  }
  const std::vector<int> frames = selectFrames(options.frames, shot.frameCount, result.keyframes);
  if (options.writeFrames) {
    prepareOutputFolder(options, frames, result);
    renderFrames(session, options, frames, start, result);
  }
  result.validationMessages = context.validationMessages();

  if (options.exportPath) {
    writeEditedScene(*options.exportPath, scene, shot, session.offsets(),
                     result.mtoon ? &*result.mtoon : nullptr,
                     result.faceMap ? &*result.faceMap : nullptr);
    result.outputs.push_back(*options.exportPath);
  }
  if (result.faceMap)
    for (const auto& path : writeFaceMapFiles(options.outDir, *result.faceMap))
      result.outputs.push_back(path);
  result.totalMs = msSince(start);
  if (options.writeReport && (options.writeFrames || options.exportPath)) {
    std::filesystem::create_directories(options.outDir);
    const auto reportPath =
        options.outDir /
        (options.chunk
             ? chunkReportFileName(options.frames.first, options.frames.last, options.frames.step)
             : "report.json");
    result.outputs.push_back(reportPath);  // listed in itself
    io::writeFileAtomically(reportPath, reportJson(result, options));
  }
  return result;
}

}  // namespace locshade::replay
