#include "replay/replay.h"

#include <chrono>
#include <cstdio>
#include <thread>
#include <tuple>

#include "edit/stroke_log.h"
#include "error.h"
#include "io/atomic_file.h"
#include "io/image_queue.h"
#include "io/sha256.h"
#include "replay/editor.h"
#include "replay/report.h"
#include "replay/shot.h"
#include "scene/load.h"

namespace locshade::replay {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void checkOptions(const ReplayOptions& o) {
  // 16384 is the smallest maxImageDimension2D any Vulkan 1.3 device may have
  // beyond the required 4096 on desktop parts; above it we refuse clearly.
  if (o.width == 0 || o.height == 0 || o.width > 16384 || o.height > 16384)
    throw Error("--size: width and height must be 1..16384, got " + std::to_string(o.width) + "x" +
                std::to_string(o.height));
  if (o.format == ImageFormat::Png && o.view == View::BeforeAfter && o.width > 8192)
    throw Error("--size: before-after doubles the width; at most 8192 wide");
}

render::ViewMode renderView(View view) {
  switch (view) {
    case View::Offset:
      return render::ViewMode::Offset;
    case View::Contours:
      return render::ViewMode::Contours;
    case View::Classes:
      return render::ViewMode::Classes;
    default:
      return render::ViewMode::Toon;
  }
}

// Places `left` and `right` side by side (the before-after view).
render::FrameImage sideBySide(const render::FrameImage& left, const render::FrameImage& right) {
  render::FrameImage out;
  out.width = left.width * 2;
  out.height = left.height;
  out.isFloat = left.isFloat;
  const std::size_t bpp = left.isFloat ? 8 : 4;
  const std::size_t row = std::size_t{left.width} * bpp;
  out.pixels.resize(row * 2 * left.height);
  for (std::size_t y = 0; y < left.height; ++y) {
    std::copy_n(left.pixels.data() + y * row, row, out.pixels.data() + y * 2 * row);
    std::copy_n(right.pixels.data() + y * row, row, out.pixels.data() + y * 2 * row + row);
  }
  return out;
}

// Everything a frame's image depends on besides the fixed scene and settings:
// the posed nodes and weights, camera, lights and the keyframe blend. Equal
// signatures give equal images, so such a frame is copied, not re-rendered.
std::vector<double> frameSignature(const scene::Pose& pose, const render::FrameState& state,
                                   const std::tuple<std::size_t, std::size_t, double>& blend) {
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
  s.insert(s.end(), {double(std::get<0>(blend)), double(std::get<1>(blend)), std::get<2>(blend)});
  return s;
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
  const edit::StrokeLog log = edit::loadStrokeLog(options.strokes);
  const scene::Scene scene = scene::load(options.scene);
  const double aspect = double(options.width) / double(options.height);
  const Shot shot = resolveShot(log, scene, aspect);
  result.notes = shot.notes;
  result.strokesSha256 = io::sha256File(options.strokes);
  result.sceneSha256 = io::sha256File(options.scene);
  result.frameCount = shot.frameCount;

  gpu::ContextOptions contextOptions;
  contextOptions.validation = options.validation;
  contextOptions.deviceName = options.device;
  gpu::Context context(contextOptions);
  result.device = context.info();

  render::RenderSettings settings;
  settings.width = options.width;
  settings.height = options.height;
  settings.floatColor = options.format == ImageFormat::Exr;
  render::Renderer renderer(context, scene, settings);
  Editor editor(context, renderer, shot, options);
  editor.validate();
  result.loadMs = msSince(start);

  // Strokes replay in full, in log order, whatever frames are rendered: a
  // chunk of a shot renders exactly what the whole shot would.
  const auto strokesStart = Clock::now();
  for (std::size_t i = 0; i < log.strokes.size(); ++i) result.strokes.push_back(editor.apply(i));
  result.strokesMs = msSince(strokesStart);
  result.keyframes = editor.keyframes();

  const std::vector<int> frames = selectFrames(options.frames, shot.frameCount, result.keyframes);
  if (options.writeFrames) {
    std::filesystem::create_directories(options.outDir);
    // Temporaries of frames and reports that a killed run left (io/atomic_file.h).
    io::removeStaleTemporaries(options.outDir, [](std::string_view name) {
      if (name == "report.json") return true;
      if (name.size() <= 10 || !name.starts_with("frame.") ||
          !(name.ends_with(".png") || name.ends_with(".exr")))
        return false;
      const std::string_view digits = name.substr(6, name.size() - 10);
      return !digits.empty() && digits.find_first_not_of("0123456789") == std::string_view::npos;
    });
  }
  const auto framesStart = Clock::now();
  result.frames.resize(frames.size());
  {
    // Two writers overlap encoding with rendering; four frames in flight
    // bound the memory (4 x 3.7 MB at 720p).
    io::ImageQueue queue(2, 4);
    std::vector<double> lastSignature;
    render::FrameImage lastImage;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      FrameRecord& record = result.frames[i];
      record.frame = frames[i];
      const auto frameStart = Clock::now();
      const scene::Pose pose = shot.poseAt(frames[i]);
      render::FrameState state = shot.frameState(frames[i], pose);
      std::vector<double> signature = frameSignature(pose, state, editor.blendKey(frames[i]));
      render::FrameImage image;
      if (!lastImage.pixels.empty() && signature == lastSignature) {
        image = lastImage;  // same pose, view, lights and offsets: same pixels
        record.reused = true;
      } else {
        state.offsets = editor.offsetsAt(frames[i], &record.blendMs);
        state.view = renderView(options.view);
        image = renderer.render(state, &record.gpu);
        if (options.view == View::BeforeAfter) {
          state.view = render::ViewMode::Unedited;
          const render::FrameImage before = renderer.render(state);
          image = sideBySide(before, image);
        }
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
  }
  result.framesMs = msSince(framesStart);
  result.validationMessages = context.validationMessages();

  if (options.exportPath) {
    writeEditedScene(*options.exportPath, scene, shot, editor);
    result.outputs.push_back(*options.exportPath);
  }
  result.totalMs = msSince(start);
  if (options.writeFrames || options.exportPath) {
    std::filesystem::create_directories(options.outDir);
    const auto reportPath = options.outDir / "report.json";
    io::writeFileAtomically(reportPath, reportJson(result, options));
    result.outputs.push_back(reportPath);
  }
  return result;
}

}  // namespace locshade::replay
