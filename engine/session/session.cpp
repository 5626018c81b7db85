#include "session/session.h"

#include "error.h"
#include "scene/pose.h"

namespace locshade::session {
namespace {

edit::StrokeLog withoutStrokes(edit::StrokeLog log) {
  log.strokes.clear();
  return log;
}

}  // namespace

Session::Session(gpu::Context& context, const scene::Scene& scene, edit::StrokeLog header,
                 const SessionSettings& settings)
    : context_(context),
      scene_(scene),
      header_(withoutStrokes(std::move(header))),
      renderer_(context, scene, settings.render),
      shot_(resolveShot(header_, scene, renderer_.aspect(), settings.up)),
      editor_(std::make_unique<Editor>(context, renderer_, shot_, settings.editor)) {}

Session::~Session() = default;

void Session::check(const edit::Stroke& stroke) const {
  editor_->check(stroke, applied_.size());
}

StrokeRecord Session::apply(const edit::Stroke& stroke) {
  Entry entry{stroke, {}, {}};
  entry.record = editor_->apply(stroke, applied_.size(), &entry.change);
  applied_.push_back(std::move(entry));
  undone_.clear();
  return applied_.back().record;
}

void Session::undo() {
  if (applied_.empty()) throw Error("undo: nothing to undo (no stroke is applied)");
  editor_->undo(applied_.back().change);
  undone_.push_back(std::move(applied_.back()));
  applied_.pop_back();
}

void Session::redo() {
  if (undone_.empty()) throw Error("redo: nothing to redo (no stroke was undone since the last)");
  editor_->redo(undone_.back().change);
  applied_.push_back(std::move(undone_.back()));
  undone_.pop_back();
}

std::vector<StrokeRecord> Session::records() const {
  std::vector<StrokeRecord> out;
  for (const Entry& e : applied_) out.push_back(e.record);
  return out;
}

edit::StrokeLog Session::log() const {
  edit::StrokeLog log = header_;
  for (const Entry& e : applied_) log.strokes.push_back(e.stroke);
  return log;
}

std::size_t Session::undoBytes() const {
  std::size_t n = 0;
  for (const Entry& e : applied_) n += e.change.bytes();
  for (const Entry& e : undone_) n += e.change.bytes();
  return n;
}

render::FrameImage Session::render(int frame, render::ViewMode view,
                                   const render::CameraState* camera, render::FrameTimings* timings,
                                   double* blendMs) {
  const scene::Pose pose = shot_.poseAt(frame);
  render::FrameState state = shot_.frameState(frame, pose);
  state.offsets = editor_->offsetsAt(state, frame, blendMs);  // the shot's lights, not `camera`'s
  if (camera) state.camera = *camera;
  state.view = view;
  return renderer_.render(state, timings);
}

}  // namespace locshade::session
