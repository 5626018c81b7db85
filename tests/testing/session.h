#pragma once
// Settings for session tests: small frames, 16:9 as the sample logs' screen
// samples assume (a stroke's screen points resolve the same at any 16:9 size).
// And an editor outside any session, for the tests that grow, shrink or
// compose the offset store directly (session/editor.h: the editor is the
// session's private part).
#include <cstddef>

#include "edit/stroke_log.h"
#include "session/editor.h"
#include "session/session.h"
#include "session/shot.h"

namespace locshade::testing {

inline session::SessionSettings smallFrames() {
  session::SessionSettings s;
  s.render.width = 128;
  s.render.height = 72;
  return s;
}

// A log's shot on `scene` with an editor, built as a session builds its own.
struct EditorRig {
  edit::StrokeLog log;
  render::Renderer renderer;
  session::Shot shot;
  session::Editor editor;

  EditorRig(gpu::Context& context, const scene::Scene& scene, const edit::StrokeLog& strokes,
            const session::SessionSettings& settings = smallFrames())
      : log(strokes),
        renderer(context, scene, settings.render),
        shot(session::resolveShot(log, scene, renderer.aspect(), settings.up)),
        editor(context, renderer, shot, settings.editor) {}
  // Applies stroke i of the log (as stroke i).
  session::StrokeRecord apply(std::size_t i) { return editor.apply(log.strokes[i], i); }
};

}  // namespace locshade::testing
