#pragma once
// An editing session: the engine's one way to change offsets. It opens a
// scene with a log's shot settings, applies strokes given as values, undoes
// and redoes them exactly, renders any frame in between, and writes the log
// of what is applied now (a version-1 stroke log that locshade-replay
// replays to the same offsets, bit for bit). The batch replay
// (replay::runReplay) and the painter are its users.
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
#include "session/record.h"
#include "session/settings.h"
#include "session/shot.h"

namespace locshade::session {

struct SessionSettings {
  // Image size and format of rendered frames; width / height is also the
  // aspect ratio screen samples are resolved with.
  render::RenderSettings render;
  EditorSettings editor;
  // The default camera's up axis (when neither log nor scene has a camera);
  // nullopt: detected from the scene's bounds (render::detectUpAxis).
  std::optional<render::UpAxis> up;
};

class Session {
 public:
  // Opens `scene` (which outlives the session) with the shot settings of
  // `header`: fps, animation, units, shading, lights, camera, refine. Its
  // strokes are not applied (the session starts unedited); apply them one by
  // one. Throws locshade::Error when the header does not fit the scene (an
  // unknown animation, say).
  Session(gpu::Context& context, const scene::Scene& scene, edit::StrokeLog header,
          const SessionSettings& settings);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // The checks `stroke` would get as the next stroke that need no pose
  // (light, target, indices), without applying it.
  void check(const edit::Stroke& stroke) const;
  // Applies `stroke` as the next stroke of the log. Refused (throws
  // locshade::Error naming strokes[N] and the field), it changes nothing.
  // Applied, it clears what could be redone.
  StrokeRecord apply(const edit::Stroke& stroke);

  bool canUndo() const { return !applied_.empty(); }
  bool canRedo() const { return !undone_.empty(); }
  // Undoes the last applied stroke: every offset buffer, keyframe and column
  // is then bit for bit as in a session that applied only the strokes
  // before it. Costs in proportion to the stroke's region. Throws
  // locshade::Error when there is nothing to undo.
  void undo();
  // Applies again the last undone stroke, exactly as it was. Throws
  // locshade::Error when there is nothing to redo.
  void redo();

  std::size_t strokeCount() const { return applied_.size(); }
  // The records of the applied strokes, in log order.
  std::vector<StrokeRecord> records() const;
  // The log of what is applied now: the header's settings and the applied
  // strokes in order (skipped strokes included; undone ones not).
  edit::StrokeLog log() const;
  std::string logJson() const { return edit::writeStrokeLog(log()); }
  // Memory kept to undo and redo, in bytes (StrokeChange::bytes).
  std::size_t undoBytes() const;

  // Renders `frame` with the current offsets in `view`, from the shot's
  // camera or `camera` when given (strokes are always resolved and shaded
  // with the shot's own camera).
  render::FrameImage render(int frame, render::ViewMode view = render::ViewMode::Toon,
                            const render::CameraState* camera = nullptr,
                            render::FrameTimings* timings = nullptr, double* blendMs = nullptr);

  const scene::Scene& scene() const { return scene_; }
  const Shot& shot() const { return shot_; }
  Editor& editor() { return *editor_; }
  const Editor& editor() const { return *editor_; }
  render::Renderer& renderer() { return renderer_; }
  gpu::Context& context() { return context_; }

 private:
  struct Entry {
    edit::Stroke stroke;
    StrokeRecord record;
    StrokeChange change;
  };

  gpu::Context& context_;
  const scene::Scene& scene_;
  edit::StrokeLog header_;  // strokes empty
  render::Renderer renderer_;
  Shot shot_;
  std::unique_ptr<Editor> editor_;
  std::vector<Entry> applied_;
  std::vector<Entry> undone_;  // last undone at the back
};

}  // namespace locshade::session
