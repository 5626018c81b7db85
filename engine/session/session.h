#pragma once
// An editing session: the engine's one door for front ends (the batch replay,
// `pick`, the painter). It opens a scene with a stroke log, applies strokes
// given as values, undoes and redoes them exactly, edits the log's key
// tracks (camera, light directions, expression weights), renders any frame
// in any view, answers what a front end asks of the scene (picks, the brush
// outline, screen points as a stroke's samples, targets, keys, the shading at
// a point), and writes the log of what is applied now (a version-1 stroke log
// that locshade-replay replays to the same offsets, bit for bit).
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "edit/stroke_log.h"
#include "gpu/context.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "session/editor.h"
#include "session/keys.h"
#include "session/offset_store.h"
#include "session/record.h"
#include "session/resolver.h"
#include "session/settings.h"
#include "session/shot.h"
#include "session/views.h"

namespace locshade::session {

// A scene without animation still has a timeline, so offsets can be
// keyframed (the paper animates shading between keyframes on any mesh):
// 2 s at the default 24 fps. Later frames hold the rest pose.
inline constexpr int kStaticTimelineFrames = 48;

struct SessionSettings {
  // Image size and format of rendered frames; width / height is also the
  // aspect ratio screen samples are resolved with.
  render::RenderSettings render;
  EditorSettings editor;
  // The default camera's up axis (when neither log nor scene has a camera);
  // nullopt: chosen by the spec's rule (render::chooseUpAxis).
  std::optional<render::UpAxis> up;
  // Frames on a front end's timeline (the painter's --frames); nullopt: the
  // animation's frames, or kStaticTimelineFrames for a scene without one.
  std::optional<int> timeline;
  // Dispatch every compute pipeline once when the session opens (see the
  // constructor). false only to measure what that saves
  // (bench/first_stroke_bench.cpp).
  bool warmPipelines = true;
};

// The shading of one light at a surface point, interpolated from the
// triangle's corners as the raster pass interpolates them.
struct PointShading {
  int light = 0;
  double lDotN = 0.0;           // L·N
  double hDotN = 0.0;           // Blinn's H·N
  double diffuseOffset = 0.0;   // the current offset of L·N at the frame
  double specularOffset = 0.0;  // of H·N
};

class Session {
 public:
  // Opens `scene` (which outlives the session) with the shot settings of
  // `header`: fps, animation, units, shading, lights, camera, refine. Its
  // strokes are not applied (the session starts unedited): applyLog applies
  // a log's. Throws locshade::Error when the header does not fit the scene
  // (an unknown animation, say). Opening dispatches every compute pipeline a
  // stroke can use once (gpu::Context::warmComputePipelines), so the first
  // stroke costs what a later one does.
  Session(gpu::Context& context, const scene::Scene& scene, edit::StrokeLog header,
          const SessionSettings& settings);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // ---- strokes ----
  // The checks `stroke` would get as the next stroke that need no pose
  // (light, target, indices), without applying it.
  void check(const edit::Stroke& stroke) const;
  // The same for every stroke of `log`, as strokes 0, 1, ... of this
  // session; a refusal names `source` (the log's file) first.
  void checkLog(const edit::StrokeLog& log, const std::string& source) const;
  // Every stroke of `log` applied in order (each checked as it is applied;
  // checkLog first refuses a bad stroke before any is posed); a refusal
  // names `source` first and leaves the strokes before it applied.
  std::vector<StrokeRecord> applyLog(const edit::StrokeLog& log, const std::string& source);
  // Applies `stroke` as the next stroke of the log. Refused (throws
  // locshade::Error naming strokes[N] and the field), it changes nothing.
  // Applied, it clears what could be redone.
  StrokeRecord apply(const edit::Stroke& stroke);

  bool canUndo() const { return !core_->applied.empty(); }
  bool canRedo() const { return !core_->undone.empty(); }
  // Undoes the last applied stroke: every offset buffer, key and column is
  // then bit for bit as in a session that applied only the strokes before
  // it. Costs in proportion to the stroke's region. Throws locshade::Error
  // when there is nothing to undo.
  void undo();
  // Applies again the last undone stroke, exactly as it was. Throws
  // locshade::Error when there is nothing to redo.
  void redo();

  std::size_t strokeCount() const { return core_->applied.size(); }
  // The records of the applied strokes, in log order.
  std::vector<StrokeRecord> records() const;
  // The log's settings (strokes empty).
  const edit::StrokeLog& header() const { return core_->header; }
  // The log of what is applied now: the header's settings and the applied
  // strokes in order (skipped strokes included; undone ones not).
  edit::StrokeLog log() const;
  std::string logJson() const { return edit::writeStrokeLog(log()); }
  // Memory kept to undo and redo, in bytes (StrokeChange::bytes).
  std::size_t undoBytes() const;

  // ---- the log's key tracks ----
  // Each makes a key of a track of the log's header and reopens the session
  // on it with the applied strokes applied again (what could be redone is
  // dropped). A change the log could not hold, or that a stroke no longer
  // fits, is refused with a message that starts with `request` (the front
  // end's name for the change, "set-light" say), and nothing changes.
  // The log's camera becomes `camera` (at every frame).
  void setCamera(const render::CameraState& camera, const std::string& request);
  // Light `light`'s direction at `frame` becomes a key of its track (the
  // first key makes the light that direction at every frame). A log without
  // lights first gets the shot's lights as frame 0 shades them.
  void setLightKey(int light, int frame, glm::dvec3 direction, const std::string& request);
  // `expression`'s weight at `frame` becomes a key of its weight track.
  void setExpressionKey(const edit::ExpressionRef& expression, int frame, double weight,
                        const std::string& request);

  // ---- frames ----
  PosedFrame frame(int f) const { return shot().frame(f); }
  // Renders `frame` with the current offsets in `view`, from the shot's
  // camera or `camera` when given (strokes are always resolved and shaded
  // with the shot's own camera and lights). timings and blendMs: of the
  // edited frame.
  render::FrameImage render(const PosedFrame& frame, View view = View::Toon,
                            const render::CameraState* camera = nullptr,
                            render::FrameTimings* timings = nullptr, double* blendMs = nullptr);
  render::FrameImage render(int frame, View view = View::Toon,
                            const render::CameraState* camera = nullptr) {
    return render(this->frame(frame), view, camera);
  }
  // The raster pass's offsets at `frame` (Editor::offsetsAt).
  std::vector<render::OffsetBinding> offsetsAt(const PosedFrame& frame);
  // The same without the light keys' layer: the keyframe blend and the
  // expression deltas (Editor::offsetsWithoutLightKeysAt). The bindings
  // (offsetsAt's too) stay valid until the next call of either.
  std::vector<render::OffsetBinding> offsetsWithoutLightKeysAt(const PosedFrame& frame);
  // The normals the shading passes read for `instance` at `frame`, posing it
  // first (deform and shading-term passes), and the matrix whose linear part
  // takes them to world space as terms.comp does (identity for deformed
  // instances, whose normals are world space already). The buffer holds 3
  // floats per glTF vertex and stays valid until another frame is posed or
  // rendered.
  struct PosedNormals {
    const gpu::Buffer* buffer = nullptr;
    glm::dmat4 model{1.0};
  };
  PosedNormals posedNormals(int frame, std::size_t instance);
  // Frames on a front end's timeline: SessionSettings::timeline, extended to
  // cover the applied strokes and those a redo would apply again.
  int timelineFrames() const;

  // ---- what front ends ask ----
  const scene::Scene& scene() const { return scene_; }
  const Shot& shot() const { return core_->shot; }
  const std::vector<int>& keyframes() const { return offsets().keyframes(); }
  const std::vector<KeyRef>& lightKeys() const { return offsets().lightKeys(); }
  const std::vector<KeyRef>& deltas() const { return offsets().deltas(); }
  // The store, read only (the export and the bakes read its keys).
  const OffsetStore& offsets() const { return core_->editor.offsets(); }
  // Target names that select an instance (SurfaceResolver::targetName), in
  // instance order, each instance that has one.
  std::vector<std::string> targets() const;
  std::string targetName(std::size_t instance) const;
  // Whether a log's triangle or vertex sample can select `instance`.
  bool selectable(std::size_t instance) const;
  // The surface under screen point uv at `frame` seen by `camera` (nullptr:
  // the shot's camera), or nullopt.
  std::optional<SurfaceHit> pick(int frame, glm::dvec2 uv,
                                 const render::CameraState* camera = nullptr);
  // The brush circle of `radius` (log units) around a pick's hit at `frame`,
  // on the surface, in screen points of `camera` (session/screen.h).
  std::vector<glm::dvec2> brushOutline(int frame, const SurfaceHit& hit, double radius,
                                       const render::CameraState* camera = nullptr);
  // Screen points of a front end's stroke as one stroke's surface points
  // (SurfaceResolver::screenStroke); refusals name `field`.
  ScreenStroke screenStroke(int frame, const std::vector<glm::dvec2>& uvs,
                            const render::CameraState* camera, const std::string& field);
  // The shading of every light the renderer shades at a pick's hit at `frame`.
  std::vector<PointShading> shadingAt(int frame, const SurfaceHit& hit);

  // For tests: the renderer (its pose generation) and the resolver's counters.
  const render::Renderer& renderer() const { return core_->renderer; }
  const SurfaceResolver& resolver() const { return core_->editor.resolver(); }

 private:
  struct Entry {
    edit::Stroke stroke;
    StrokeRecord record;
    StrokeChange change;
  };
  // Everything made from one header: a new header (a key track changed)
  // makes a new core, which replaces the old once every stroke applied. On
  // the heap, since the shot points at the header and the editor at both.
  struct Core {
    Core(gpu::Context& context, const scene::Scene& scene, edit::StrokeLog header,
         const SessionSettings& settings);
    edit::StrokeLog header;  // strokes empty
    render::Renderer renderer;
    Shot shot;
    Editor editor;
    std::vector<Entry> applied;
    std::vector<Entry> undone;  // last undone at the back
  };

  void reopen(edit::StrokeLog header, const std::string& request);

  gpu::Context& context_;
  const scene::Scene& scene_;
  SessionSettings settings_;
  std::unique_ptr<Core> core_;
};

}  // namespace locshade::session
