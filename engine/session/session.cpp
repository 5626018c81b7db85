#include "session/session.h"

#include <algorithm>

#include "error.h"
#include "scene/pose.h"
#include "session/screen.h"
#include "session/tracks.h"
#include "shaders/layout.h"

namespace locshade::session {
namespace {

edit::StrokeLog withoutStrokes(edit::StrokeLog log) {
  log.strokes.clear();
  return log;
}

// Runs `step`, naming `source` in the message of any locshade::Error it
// throws (the session's messages name the stroke and field, not the file).
template <class Step>
void inSource(const std::string& source, Step&& step) {
  try {
    step();
  } catch (const Error& e) {
    throw Error(source + ": " + e.what(), e.kind());
  }
}

}  // namespace

Session::Core::Core(gpu::Context& context, const scene::Scene& scene, edit::StrokeLog log,
                    const SessionSettings& settings)
    : header(withoutStrokes(std::move(log))),
      renderer(context, scene, settings.render),
      shot(resolveShot(header, scene, renderer.aspect(), settings.up)),
      editor(context, renderer, shot, settings.editor) {}

Session::Session(gpu::Context& context, const scene::Scene& scene, edit::StrokeLog header,
                 const SessionSettings& settings)
    : context_(context),
      scene_(scene),
      settings_(settings),
      core_(std::make_unique<Core>(context, scene, std::move(header), settings_)) {
  // Every compute pipeline the session can use exists now (renderer, brushes,
  // store, composer); llvmpipe compiles each at its first dispatch, so that
  // happens here rather than in the first stroke.
  if (settings_.warmPipelines) context_.warmComputePipelines();
}

Session::~Session() = default;

// ---- strokes ----

void Session::check(const edit::Stroke& stroke) const {
  core_->editor.check(stroke, core_->applied.size());
}

void Session::checkLog(const edit::StrokeLog& log, const std::string& source) const {
  for (std::size_t i = 0; i < log.strokes.size(); ++i)
    inSource(source, [&] { core_->editor.check(log.strokes[i], core_->applied.size() + i); });
}

std::vector<StrokeRecord> Session::applyLog(const edit::StrokeLog& log, const std::string& source) {
  std::vector<StrokeRecord> records;
  for (const edit::Stroke& stroke : log.strokes)
    inSource(source, [&] { records.push_back(apply(stroke)); });
  return records;
}

StrokeRecord Session::apply(const edit::Stroke& stroke) {
  Core& c = *core_;
  Entry entry{stroke, {}, {}};
  entry.record = c.editor.apply(stroke, c.applied.size(), &entry.change);
  c.applied.push_back(std::move(entry));
  c.undone.clear();
  return c.applied.back().record;
}

void Session::undo() {
  Core& c = *core_;
  if (c.applied.empty()) throw Error("undo: nothing to undo (no stroke is applied)");
  c.editor.undo(c.applied.back().change);
  c.undone.push_back(std::move(c.applied.back()));
  c.applied.pop_back();
}

void Session::redo() {
  Core& c = *core_;
  if (c.undone.empty()) throw Error("redo: nothing to redo (no stroke was undone since the last)");
  c.editor.redo(c.undone.back().change);
  c.applied.push_back(std::move(c.undone.back()));
  c.undone.pop_back();
}

std::vector<StrokeRecord> Session::records() const {
  std::vector<StrokeRecord> out;
  for (const Entry& e : core_->applied) out.push_back(e.record);
  return out;
}

edit::StrokeLog Session::log() const {
  edit::StrokeLog log = core_->header;
  for (const Entry& e : core_->applied) log.strokes.push_back(e.stroke);
  return log;
}

std::size_t Session::undoBytes() const {
  std::size_t n = 0;
  for (const Entry& e : core_->applied) n += e.change.bytes();
  for (const Entry& e : core_->undone) n += e.change.bytes();
  return n;
}

// ---- the log's key tracks ----

// A new core on `header` with the applied strokes applied again; the old one
// stays until every stroke applied (a refusal keeps it, and the header). The
// header is read back by the stroke log's own rules first, so a change that
// a log could not hold (opposite neighbouring light keys, ...) is refused
// with the log's message.
void Session::reopen(edit::StrokeLog header, const std::string& request) {
  header.strokes.clear();
  const edit::StrokeLog applied = log();
  std::unique_ptr<Core> next;
  try {
    header = edit::parseStrokeLog(edit::writeStrokeLog(header), "");
    next = std::make_unique<Core>(context_, scene_, std::move(header), settings_);
    for (const edit::Stroke& stroke : applied.strokes) {
      Entry entry{stroke, {}, {}};
      entry.record = next->editor.apply(stroke, next->applied.size(), &entry.change);
      next->applied.push_back(std::move(entry));
    }
  } catch (const Error& e) {
    // named by the request, then by the log's field the change would make
    throw Error(request + ": the log would not hold it (nothing changed): " + e.what(), e.kind());
  }
  core_ = std::move(next);
}

void Session::setCamera(const render::CameraState& camera, const std::string& request) {
  reopen(withCamera(core_->header, camera), request);
}

void Session::setLightKey(int light, int frame, glm::dvec3 direction, const std::string& request) {
  reopen(withLightKey(core_->header, shot(), timelineFrames(), light, frame, direction, request),
         request);
}

void Session::setExpressionKey(const edit::ExpressionRef& expression, int frame, double weight,
                               const std::string& request) {
  reopen(withExpressionKey(core_->header, expression, frame, weight), request);
}

// ---- frames ----

render::FrameImage Session::render(const PosedFrame& frame, View view,
                                   const render::CameraState* camera, render::FrameTimings* timings,
                                   double* blendMs) {
  render::FrameState state = frame.state();
  state.offsets = core_->editor.offsetsAt(frame, blendMs);  // the shot's lights, not `camera`'s
  if (camera) state.camera = *camera;
  state.view = rasterMode(view);
  render::FrameImage image = core_->renderer.render(state, timings);
  if (view != View::BeforeAfter) return image;
  state.view = render::ViewMode::Unedited;
  return sideBySide(core_->renderer.render(state), image);
}

std::vector<render::OffsetBinding> Session::offsetsAt(const PosedFrame& frame) {
  return core_->editor.offsetsAt(frame);
}

std::vector<render::OffsetBinding> Session::offsetsWithoutLightKeysAt(const PosedFrame& frame) {
  return core_->editor.offsetsWithoutLightKeysAt(frame);
}

Session::PosedNormals Session::posedNormals(int frame, std::size_t instance) {
  SurfaceResolver& resolver = core_->editor.resolver();
  resolver.pose(frame);
  return {&resolver.normalBuffer(instance), resolver.positionModel(instance)};
}

int Session::timelineFrames() const {
  const Shot& s = shot();
  int frames = settings_.timeline.value_or(s.animation >= 0 ? s.frameCount : kStaticTimelineFrames);
  // undone strokes too: a frame a redo returns to stays on the timeline
  for (const auto* entries : {&core_->applied, &core_->undone})
    for (const Entry& e : *entries) frames = std::max(frames, e.stroke.frame + 1);
  return frames;
}

// ---- what front ends ask ----

std::vector<std::string> Session::targets() const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
    std::string name = targetName(i);
    if (!name.empty()) names.push_back(std::move(name));
  }
  return names;
}

std::string Session::targetName(std::size_t instance) const {
  return core_->editor.resolver().targetName(instance);
}

bool Session::selectable(std::size_t instance) const {
  return core_->editor.resolver().selectable(instance);
}

std::optional<SurfaceHit> Session::pick(int frame, glm::dvec2 uv,
                                        const render::CameraState* camera) {
  return core_->editor.resolver().pick(frame, uv, camera);
}

std::vector<glm::dvec2> Session::brushOutline(int frame, const SurfaceHit& hit, double radius,
                                              const render::CameraState* camera) {
  SurfaceResolver& resolver = core_->editor.resolver();
  resolver.pose(frame);
  const auto& indices = scene_.primitive(scene_.instances[hit.instance]).indices;
  const edit::PositionField pos = resolver.positions(hit.instance);
  const glm::dvec3 triangle[3] = {pos.at(indices[3 * hit.triangle]),
                                  pos.at(indices[3 * hit.triangle + 1]),
                                  pos.at(indices[3 * hit.triangle + 2])};
  const Shot& s = shot();
  return session::brushOutline(camera ? *camera : resolver.posed().state().camera, s.aspect,
                               s.bounds0, hit.position, triangle, radius * s.lengthUnit);
}

ScreenStroke Session::screenStroke(int frame, const std::vector<glm::dvec2>& uvs,
                                   const render::CameraState* camera, const std::string& field) {
  return core_->editor.resolver().screenStroke(frame, uvs, camera, field);
}

std::vector<PointShading> Session::shadingAt(int frame, const SurfaceHit& hit) {
  const auto& indices = scene_.primitive(scene_.instances[hit.instance]).indices;
  const std::uint32_t corner[3] = {indices[3 * hit.triangle], indices[3 * hit.triangle + 1],
                                   indices[3 * hit.triangle + 2]};
  const auto interpolate = [&](const edit::FloatField& f) {
    double v = 0.0;
    for (int c = 0; c < 3; ++c) v += hit.barycentric[c] * f.at(corner[c]);
    return v;
  };
  const std::vector<render::OffsetBinding> offsets = offsetsAt(this->frame(frame));
  const render::OffsetBinding* binding =
      hit.instance < offsets.size() && offsets[hit.instance].buffer ? &offsets[hit.instance]
                                                                    : nullptr;
  const auto interpolateSlot = [&](std::uint32_t slot) {
    double v = 0.0;
    for (int c = 0; c < 3; ++c) v += hit.barycentric[c] * binding->slotValue(corner[c], slot);
    return v;
  };
  SurfaceResolver& resolver = core_->editor.resolver();
  resolver.pose(frame);
  std::vector<PointShading> lights;
  for (int l = 0; l < shot().lights && l < int(gpu::layout::kMaxLights); ++l) {
    PointShading light;
    light.light = l;
    light.lDotN = interpolate(resolver.term(hit.instance, {l, edit::Channel::Diffuse}));
    light.hDotN = interpolate(resolver.term(hit.instance, {l, edit::Channel::Specular}));
    if (binding) {
      light.diffuseOffset = interpolateSlot(static_cast<std::uint32_t>(2 * l));
      light.specularOffset = interpolateSlot(static_cast<std::uint32_t>(2 * l + 1));
    }
    lights.push_back(light);
  }
  return lights;
}

}  // namespace locshade::session
