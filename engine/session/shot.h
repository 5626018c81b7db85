#pragma once
// A stroke log resolved against its scene: which animation plays, how many
// frames it has at the log's fps, the frame-0 bounds (the unit of
// `units: diagonal`), and per frame the camera, lights and shading.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "edit/stroke_log.h"
#include "render/renderer.h"
#include "render/view.h"
#include "scene/scene.h"

namespace locshade::session {

class PosedFrame;

struct Shot {
  const scene::Scene* scene = nullptr;
  const edit::StrokeLog* log = nullptr;
  int animation = -1;  // -1: the rest pose (no animation)
  double fps = 24.0;
  // Frames 0 .. frameCount-1 cover the animation: floor(duration * fps) + 1;
  // a static scene's shot lasts to the log's last light, camera or
  // expression key (one frame without keys).
  int frameCount = 1;
  scene::Bounds bounds0;    // all instances at frame 0
  render::Framing framing;  // where the default camera stands (render::frameSubject)
  double lengthUnit = 1.0;  // scene units per log length unit (1, or the frame-0 diagonal)
  double aspect = 16.0 / 9.0;
  // The up axis of the default camera (used only when neither the log nor
  // the scene has a camera): render::chooseUpAxis unless set, and why.
  render::UpAxis up = render::UpAxis::Y;
  std::string upReason;
  render::ShadingParams shading;
  int lights = 1;                  // lights the log or the scene defines (lightCount())
  std::vector<std::string> notes;  // e.g. lights dropped beyond the shader's limit

  // The scene posed at `frame`, with the log's expression tracks overriding
  // the morph weights they name. With `solo` (an expression key's stroke),
  // every morph target `solo` names has weight 1 and every other target 0:
  // the expression alone on the frame's skeleton.
  scene::Pose poseAt(int frame, const std::optional<edit::ExpressionRef>& solo = {}) const;
  // Camera, lights and shading of `frame` (pose not set: the caller owns it).
  render::FrameState frameState(int frame, const scene::Pose& pose) const;
  // `frame` posed (poseAt) with its state (frameState): what every user of a
  // frame starts from.
  PosedFrame frame(int frame, const std::optional<edit::ExpressionRef>& solo = {}) const;
  int lightCount() const;
  // The last frame at which anything moves: the animation's last frame, or a
  // later light, camera or expression key of the log. Frames after it hold
  // its pose (legal, but a stroke or a requested frame there is usually a
  // mistake: the replay warns).
  int lastMovingFrame() const;
  // Where the camera and the lights come from: "log", "scene" or "default".
  std::string cameraSource() const;
  std::string lightSource() const;
  // The weight of each of the log's expression tracks at `frame`, in the
  // log's order (what expression deltas blend by, besides the animation's).
  std::vector<std::pair<edit::ExpressionRef, double>> expressionWeights(int frame) const;
  // Whether morph target `target` of `mesh` is the one `ref` names.
  static bool names(const scene::Mesh& mesh, std::size_t target, const edit::ExpressionRef& ref);
  // The morph target of instance `instance`'s mesh that `ref` names, or -1.
  int expressionTarget(std::size_t instance, const edit::ExpressionRef& ref) const;
  // The scene's morph targets, each once in scene order: by name where the
  // mesh names it (extras.targetNames), else by index.
  std::vector<edit::ExpressionRef> morphTargets() const;
  // The same for messages: "\"Angry\", \"Sad\", target 2", or "none".
  std::string expressionNames() const;
  // Throws locshade::Error unless stroke `index`'s light is one the shot
  // shades ("strokes[2].light: 3 is out of range (the shot has 1 light(s))").
  void checkLight(const edit::Stroke& stroke, std::size_t index) const;
};

// A frame of the shot, posed: the scene's pose at the frame (with an
// expression posed alone, for an expression key's stroke) and the frame's
// camera, lights and shading, whose `pose` points at it. It owns its pose, so
// it can be moved and kept; whoever needs a frame's camera, lights or morph
// weights reads them here instead of posing the frame again.
class PosedFrame {
 public:
  PosedFrame(const Shot& shot, int frame, const std::optional<edit::ExpressionRef>& solo = {});
  int frame() const { return frame_; }
  const std::optional<edit::ExpressionRef>& solo() const { return solo_; }
  const scene::Pose& pose() const { return *pose_; }
  // state().pose is &pose().
  const render::FrameState& state() const { return state_; }

 private:
  int frame_ = 0;
  std::optional<edit::ExpressionRef> solo_;
  std::unique_ptr<scene::Pose> pose_;  // on the heap, so state_.pose survives a move
  render::FrameState state_;
};

// A front end's clip choice (--animation NAME|INDEX) applied to a log: the
// clip named `option` (a clip's name first; else, when all digits, its
// index). A log without "animation" gets it, so the log a painter saves
// plays the same clip without the option; a log that names the same clip
// keeps its own. A log naming another clip is refused (its strokes were
// painted on its clip, and either could be the mistake): the message names
// both and `source` (the log's file). An unknown clip is refused with the
// clips there are and the closest name. Throws locshade::Error.
edit::StrokeLog withAnimation(edit::StrokeLog log, const std::string& option,
                              const scene::Scene& scene, const std::string& source);

// The clip a log plays in `scene` (-1: the rest pose) and why: "the log's
// \"animation\"", "the first of the scene's clips", "no clip" (the rule of
// resolveShot, without its checks).
std::pair<int, std::string> playedClip(const edit::StrokeLog& log, const scene::Scene& scene);

// The last key frame of the log's light, camera and expression tracks (0
// without keys): a static scene's shot lasts to it.
int lastKeyFrame(const edit::StrokeLog& log);

// Resolves `log` against `scene`: the animation exists (a message naming the
// field and the animations there are otherwise), frame count, bounds, units,
// shading; and every stroke's light names a light the shot shades
// (Shot::checkLight). Targets and sample indices are checked by
// SurfaceResolver::check. Throws locshade::Error.
// up: the default camera's up axis, or nullopt to choose it by the spec's
// rule (render::chooseUpAxis).
Shot resolveShot(const edit::StrokeLog& log, const scene::Scene& scene, double aspect,
                 std::optional<render::UpAxis> up = std::nullopt);

}  // namespace locshade::session
