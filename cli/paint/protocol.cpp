#include "paint/protocol.h"

#include <algorithm>
#include <climits>

#include "clock.h"
#include "edit/brush_fields.h"
#include "edit/json_reader.h"
#include "error.h"
#include "io/atomic_file.h"
#include "paint/fields.h"
#include "paint/frame_encoding.h"
#include "replay/export_target.h"
#include "replay/info.h"
#include "replay/report.h"
#include "shaders/layout.h"
#include "text.h"

namespace locshade::paint {

// The frame a request asks for: its own fields for "render", else its "render".
struct Painter::RenderSpec {
  int frame = 0;
  session::View view = session::View::Toon;
  std::optional<render::CameraState> camera;
  FrameEncoding encoding = FrameEncoding::Raw;  // version 1's, unless asked
};

// The parsed message: its type, id and the whole object.
struct Painter::Request {
  std::string type;
  json id;  // null when absent
  json body;
  std::optional<RenderSpec> render;  // the frame the request asks to see after it
};

namespace {

// Deeper JSON than this is refused while parsing (no message needs more than
// 4 levels; the cap keeps recursion in nlohmann's dump and destructor bounded).
constexpr int kMaxDepth = 32;

std::string text(const ordered_json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

ordered_json vec3(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

// Temporaries a killed Save or Export left beside the log and the export
// (io/atomic_file.h: only those of these files' names, of no live process).
void removeStaleSaves(const PainterSettings& settings) {
  for (const auto& path : {settings.logPath, settings.exportPath}) {
    if (!path) continue;
    const std::filesystem::path file = std::filesystem::absolute(*path);
    const std::string name = file.filename().string();
    const std::string bin =
        std::filesystem::path(file).replace_extension(".bin").filename().string();
    const bool gltf = replay::isGltfJsonPath(file);
    io::removeStaleTemporaries(file.parent_path(),
                               [&](std::string_view n) { return n == name || (gltf && n == bin); });
  }
}

ordered_json nameOrNull(const std::string& name) {
  return name.empty() ? ordered_json(nullptr) : ordered_json(name);
}

}  // namespace

// The replies of one request, each text reply carrying the request's id.
class Painter::Replies {
 public:
  explicit Replies(const Request& request) : request_(request) {}
  void text(ordered_json j) {
    if (!request_.id.is_null()) j["id"] = request_.id;
    out.push_back({false, paint::text(j)});
  }
  void binary(std::string data) { out.push_back({true, std::move(data)}); }
  std::vector<Outgoing> out;

 private:
  const Request& request_;
};

std::vector<replay::ExportInput> exportInputs(const PainterSettings& settings) {
  std::vector<replay::ExportInput> inputs{{"the scene", settings.scenePath}};
  if (settings.logPath) inputs.push_back({"the stroke log (--log)", *settings.logPath});
  return inputs;
}

std::string errorReply(std::string_view request, std::string_view message) {
  ordered_json j = {{"type", "error"},
                    {"request", request.empty() ? ordered_json(nullptr) : ordered_json(request)},
                    {"message", message}};
  return text(j);
}

const std::vector<Painter::Handler>& Painter::handlers() {
  static const std::vector<Handler> table = {
      {"hello", {}, &Painter::onHello},
      {"render", {"frame", "view", "camera", "encoding"}, &Painter::onRender},
      {"pick", {"frame", "uv", "camera", "radius"}, &Painter::onPick},
      {"paint", {"frame", "camera", "points", "stroke", "render"}, &Painter::onPaint},
      {"apply", {"stroke", "render"}, &Painter::onApply},
      {"undo", {"render"}, &Painter::onUndo},
      {"redo", {"render"}, &Painter::onRedo},
      {"set-camera", {"camera", "render"}, &Painter::onSetCamera},
      {"set-light", {"light", "frame", "direction", "render"}, &Painter::onSetLight},
      {"set-expression", {"expression", "frame", "weight", "render"}, &Painter::onSetExpression},
      {"save", {}, &Painter::onSave},
      {"export", {}, &Painter::onExport},
  };
  return table;
}

Painter::Painter(gpu::Context& context, const scene::Scene& scene, const edit::StrokeLog& log,
                 PainterSettings settings)
    : context_(context), scene_(scene), settings_(std::move(settings)) {
  removeStaleSaves(settings_);
  session_ = std::make_unique<session::Session>(context_, scene_, log, settings_.session);
  session_->applyLog(log, settings_.logPath ? settings_.logPath->string() : "the log");
  // A log read from disk is what is applied now.
  if (settings_.logPath && std::filesystem::exists(*settings_.logPath))
    savedLog_ = session_->logJson();
  sceneInfo_ = replay::sceneInfoJson(replay::describeScene(session_->shot()));
  // The page's first frame, once, before the server answers anyone: the
  // raster pipelines it needs are compiled here (llvmpipe compiles at the
  // first draw), not while the page waits for it.
  session_->render(0);
  countValidationMessages();
}

Painter::~Painter() = default;

void Painter::countValidationMessages() {
  const std::vector<std::string> messages = context_.validationMessages();
  if (messages.empty()) return;
  validationMessages_ += messages.size();
  if (settings_.onValidationMessage)
    for (const std::string& m : messages) settings_.onValidationMessage(m);
  context_.clearValidationMessages();
}

std::vector<Outgoing> Painter::handle(std::string_view message) {
  Request request;
  std::vector<Outgoing> out;
  try {
    // The stroke log's reader (edit/json_reader.h): a key given twice, in
    // the stroke or anywhere else, is refused as a log refuses it.
    request.body =
        edit::readStrictJson(message, edit::JsonShape::Message, "message: ", "", kMaxDepth);
    if (!request.body.is_object())
      throw Error("message: must be a JSON object with a \"type\", got " + describe(request.body));
    if (const json* id = member(request.body, "id")) {
      if (!id->is_number_unsigned() || id->get<std::uint64_t>() > (std::uint64_t{1} << 53))
        refuse("id", "must be an integer in 0 .. 2^53, got " + describe(*id));
      request.id = *id;
    }
    const json* type = member(request.body, "type");
    if (!type || !type->is_string())
      refuse("type", type ? "must be a string, got " + describe(*type) : "is required");
    request.type = type->get<std::string>();
    out = dispatch(request);
  } catch (const std::exception& e) {
    // A request either completes or changes nothing (every session call
    // is transactional), so the error is the whole reply.
    ordered_json j = {
        {"type", "error"},
        {"request", request.type.empty() ? ordered_json(nullptr) : ordered_json(request.type)},
        {"message", escapeControls(e.what())}};
    if (!request.id.is_null()) j["id"] = request.id;
    out.assign(1, Outgoing{false, text(j)});
  }
  countValidationMessages();
  return out;
}

std::vector<Outgoing> Painter::dispatch(Request& r) {
  // Every field is read before anything changes: a bad "render" refuses the
  // whole request. Its frame is checked against the timeline the request's
  // change makes (a stroke may add the last keyframe): here for requests that
  // cannot lengthen it, in applyStroke for those that carry a stroke.
  r.render = readRender(r);
  if (r.render && r.type != "apply" && r.type != "paint")
    checkRenderFrame(r, session_->timelineFrames());
  const auto& table = handlers();
  const auto entry =
      std::find_if(table.begin(), table.end(), [&](const Handler& h) { return h.type == r.type; });
  if (entry == table.end()) {
    std::string known;
    for (const Handler& h : table) known += (known.empty() ? "" : ", ") + h.type;
    refuse("type",
           "unknown message type " + describe(r.body.at("type")) + " (known: " + known + ")");
  }
  onlyFields(r.body, r.type, {entry->fields.begin(), entry->fields.end()});
  Replies replies(r);
  (this->*entry->handle)(r, replies);
  return std::move(replies.out);
}

int Painter::frameIn(const json& value, const std::string& path) const {
  return intIn(value, path, 0, session_->timelineFrames() - 1);
}

// The frame a request's "render" asks for (or, for "render", the request
// itself), read before the request changes anything.
std::optional<Painter::RenderSpec> Painter::readRender(const Request& r) const {
  const json* spec = &r.body;
  std::string path = r.type;
  if (r.type != "render") {
    spec = member(r.body, "render");
    if (!spec) return std::nullopt;
    path += ".render";
    if (!spec->is_object()) refuse(path, "must be an object, got " + describe(*spec));
    for (const auto& [key, value] : spec->items())
      if (key != "frame" && key != "view" && key != "camera" && key != "encoding")
        refuse(path + "." + key, "unknown field (render takes frame, view, camera, encoding)");
  }
  RenderSpec out;
  out.frame = intIn(required(*spec, path, "frame"), path + ".frame", 0, edit::kMaxFrame);
  out.view = readView(member(*spec, "view"), path + ".view");
  out.camera = readCamera(member(*spec, "camera"), path + ".camera");
  if (const json* e = member(*spec, "encoding")) {
    if (!e->is_string() || (*e != "raw" && *e != "runs"))
      refuse(path + ".encoding", "must be \"raw\" or \"runs\", got " + describe(*e));
    out.encoding = *e == "runs" ? FrameEncoding::Runs : FrameEncoding::Raw;
  }
  return out;
}

void Painter::checkRenderFrame(const Request& r, int timeline) const {
  const std::string path = r.type == "render" ? "render.frame" : r.type + ".render.frame";
  if (r.render->frame >= timeline)
    refuse(path, "must be in 0 .. " + std::to_string(timeline - 1) + ", got " +
                     std::to_string(r.render->frame));
}

// ---- the handlers ----

void Painter::onHello(const Request&, Replies& replies) {
  replies.text(stateJson());
}

void Painter::onRender(const Request& r, Replies& replies) {
  renderInto(*r.render, replies);
}

void Painter::onPick(const Request& r, Replies& replies) {
  const json& b = r.body;
  const std::string& t = r.type;
  const int frame = frameIn(required(b, t, "frame"), t + ".frame");
  const glm::dvec2 uv = vec<2>(required(b, t, "uv"), t + ".uv");
  const auto camera = readCamera(member(b, "camera"), t + ".camera");
  std::optional<double> radius;
  if (const json* v = member(b, "radius")) {
    radius = finiteNumber(*v, t + ".radius");
    if (!(*radius > 0.0 && *radius <= edit::kMaxCoordinate))
      refuse(t + ".radius",
             "must be in (0, " + formatNumber(edit::kMaxCoordinate) + "], got " + describe(*v));
  }
  const render::CameraState* cam = camera ? &*camera : nullptr;
  const auto hit = session_->pick(frame, uv, cam);
  ordered_json j = {{"type", "pick"}, {"hit", bool(hit)}};
  if (hit) {
    j["target"] = nameOrNull(session_->targetName(hit->instance));
    j["triangle"] = hit->triangle;
    j["barycentric"] = vec3(hit->barycentric);
    j["position"] = vec3(hit->position);
    if (radius) {
      ordered_json outline = ordered_json::array();
      for (const glm::dvec2& p : session_->brushOutline(frame, *hit, *radius, cam))
        outline.push_back({p.x, p.y});
      j["outline"] = std::move(outline);
    }
  }
  replies.text(std::move(j));
}

void Painter::onPaint(const Request& r, Replies& replies) {
  const json& b = r.body;
  const std::string& t = r.type;
  const int frame = frameIn(required(b, t, "frame"), t + ".frame");
  const auto camera = readCamera(member(b, "camera"), t + ".camera");
  const json& points = required(b, t, "points");
  if (!points.is_array() || points.empty() || points.size() > edit::kMaxSamplesPerStroke)
    refuse(t + ".points", "must be an array of 1 .. " + std::to_string(edit::kMaxSamplesPerStroke) +
                              " [u, v] points");
  json stroke = required(b, t, "stroke");
  if (!stroke.is_object()) refuse(t + ".stroke", "must be an object, got " + describe(stroke));
  for (const char* key : {"frame", "target", "samples"})
    if (stroke.contains(key))
      refuse(t + ".stroke." + key, "is set by the server (from paint.frame and paint.points)");
  std::vector<glm::dvec2> uvs;
  for (std::size_t i = 0; i < points.size(); ++i)
    uvs.push_back(vec<2>(points[i], t + ".points[" + std::to_string(i) + "]"));
  const session::ScreenStroke screen =
      session_->screenStroke(frame, uvs, camera ? &*camera : nullptr, t + ".points");
  json samples = json::array();
  for (const session::SurfaceHit& hit : screen.hits)
    samples.push_back({{"triangle", hit.triangle},
                       {"barycentric", {hit.barycentric.x, hit.barycentric.y, hit.barycentric.z}}});
  stroke["frame"] = frame;
  if (!screen.target.empty()) stroke["target"] = screen.target;
  stroke["samples"] = std::move(samples);
  applyStroke(stroke.dump(), r, replies);
}

void Painter::onApply(const Request& r, Replies& replies) {
  applyStroke(required(r.body, r.type, "stroke").dump(), r, replies);
}

// The same rules as a log's stroke, then the session's own checks.
void Painter::applyStroke(const std::string& strokeText, const Request& r, Replies& replies) {
  const edit::Stroke stroke = edit::parseStroke(strokeText, session_->strokeCount(), "");
  if (r.render) checkRenderFrame(r, session_->timelineFramesWith(stroke));
  const session::StrokeRecord record = session_->apply(stroke);
  edit::StrokeLog one = session_->header();
  one.strokes.assign(1, stroke);
  const json written = json::parse(edit::writeStrokeLog(one));
  replies.text({{"type", "applied"},
                {"record", ordered_json::parse(replay::strokeJson(record).dump())},
                {"stroke", ordered_json::parse(written.at("strokes").at(0).dump())}});
  changed(r, replies);
}

void Painter::onUndo(const Request& r, Replies& replies) {
  if (!session_->canUndo()) throw Error("undo: there is nothing to undo");
  session_->undo();
  changed(r, replies);
}

void Painter::onRedo(const Request& r, Replies& replies) {
  if (!session_->canRedo()) throw Error("redo: there is nothing to redo");
  session_->redo();
  changed(r, replies);
}

void Painter::onSetCamera(const Request& r, Replies& replies) {
  const auto camera = readCamera(&required(r.body, r.type, "camera"), r.type + ".camera");
  if (!camera) refuse(r.type + ".camera", "must be a camera (null is the shot's own)");
  session_->setCamera(*camera, r.type);
  changed(r, replies);
}

void Painter::onSetLight(const Request& r, Replies& replies) {
  const json& b = r.body;
  const std::string& t = r.type;
  const int light = intIn(required(b, t, "light"), t + ".light", INT_MIN, INT_MAX);
  const int frame = frameIn(required(b, t, "frame"), t + ".frame");
  const glm::dvec3 direction = vec<3>(required(b, t, "direction"), t + ".direction");
  session_->setLightKey(light, frame, direction, t);
  changed(r, replies);
}

void Painter::onSetExpression(const Request& r, Replies& replies) {
  const json& b = r.body;
  const std::string& t = r.type;
  const json& ref = required(b, t, "expression");
  edit::ExpressionRef expression;
  if (ref.is_string() && !ref.get<std::string>().empty())
    expression = ref.get<std::string>();
  else if (ref.is_number_integer())
    expression = intIn(ref, t + ".expression", 0, INT_MAX);
  else
    refuse(t + ".expression", "must be a morph target name or index, got " + describe(ref));
  const int frame = frameIn(required(b, t, "frame"), t + ".frame");
  const double weight = finiteNumber(required(b, t, "weight"), t + ".weight");
  session_->setExpressionKey(expression, frame, weight, t);
  changed(r, replies);
}

void Painter::onSave(const Request&, Replies& replies) {
  if (!settings_.logPath)
    throw Error(
        "save: locshade-paint was started without --log PATH, so there is nowhere to "
        "save");
  const std::string logText = session_->logJson();
  io::writeFileAtomically(*settings_.logPath, logText);
  savedLog_ = logText;
  replies.text({{"type", "saved"},
                {"path", settings_.logPath->string()},
                {"strokes", session_->strokeCount()},
                {"bytes", logText.size()}});
  replies.text(stateJson());
}

void Painter::onExport(const Request&, Replies& replies) {
  if (!settings_.exportPath)
    throw Error(
        "export: locshade-paint was started without --export PATH, so there is "
        "nowhere to export");
  // Checked again: the file may have appeared since the server started.
  replay::checkExportTarget("export", *settings_.exportPath, exportInputs(settings_),
                            settings_.overwrite);
  replay::writeEditedScene(*settings_.exportPath, scene_, session_->shot(), session_->offsets());
  replies.text({{"type", "exported"},
                {"path", settings_.exportPath->string()},
                {"bytes", std::filesystem::file_size(*settings_.exportPath)}});
}

// ---- replies ----

void Painter::changed(const Request& r, Replies& replies) {
  // A key track reopened the shot: its camera or lights may have changed.
  if (r.type.starts_with("set-"))
    sceneInfo_ = replay::sceneInfoJson(replay::describeScene(session_->shot()));
  replies.text(stateJson());
  if (r.render) renderInto(*r.render, replies);
}

// A "frame" reply and the pixels.
void Painter::renderInto(const RenderSpec& spec, Replies& replies) {
  const auto start = Clock::now();
  const session::PosedFrame frame = session_->frame(spec.frame);
  const render::CameraState* camera = spec.camera ? &*spec.camera : nullptr;
  const render::FrameImage image = session_->render(frame, spec.view, camera);
  const double ms = msSince(start);
  const auto encodeStart = Clock::now();
  FrameEncoding used = FrameEncoding::Raw;
  std::string pixels = encodeFrame(image.pixels, spec.encoding, used);
  const double encodeMs = msSince(encodeStart);
  ordered_json j = {{"type", "frame"},
                    {"frame", spec.frame},
                    {"view", session::describeView(spec.view)},
                    {"width", image.width},
                    {"height", image.height},
                    {"camera", cameraJson(camera ? *camera : frame.state().camera)},
                    {"ms", {{"render", ms}, {"encode", encodeMs}}},
                    {"encoding", encodingName(used)}};
  // What the light and expression keys of this frame blend by.
  ordered_json lights = ordered_json::array();
  for (const render::LightState& light : frame.state().lights)
    lights.push_back(light.type == render::LightState::Type::Directional ? vec3(light.direction)
                                                                         : ordered_json(nullptr));
  j["light_directions"] = std::move(lights);
  ordered_json weights = ordered_json::object();
  for (const auto& [expression, weight] : session_->shot().expressionWeights(spec.frame))
    weights[std::holds_alternative<int>(expression) ? std::to_string(std::get<int>(expression))
                                                    : std::get<std::string>(expression)] = weight;
  j["expression_weights"] = std::move(weights);
  replies.text(std::move(j));
  replies.binary(std::move(pixels));
}

nlohmann::ordered_json Painter::stateJson() const {
  const session::Session& s = *session_;
  const session::Shot& shot = s.shot();
  ordered_json strokes = ordered_json::array();
  for (const session::StrokeRecord& record : s.records())
    strokes.push_back(ordered_json::parse(replay::strokeJson(record).dump()));
  ordered_json lightKeys = ordered_json::array();
  for (const session::KeyRef& key : s.lightKeys())
    lightKeys.push_back(
        {{"light", key.light}, {"direction", vec3(key.direction)}, {"frame", key.frame}});
  ordered_json deltas = ordered_json::array();
  for (const session::KeyRef& d : s.deltas()) {
    const scene::Mesh& mesh =
        scene_.meshes[static_cast<std::size_t>(scene_.instances[d.instance].mesh)];
    const auto t = static_cast<std::size_t>(d.target);
    deltas.push_back({{"target", nameOrNull(s.targetName(d.instance))},
                      {"morph_target", d.target},
                      {"name", t < mesh.targetNames.size() ? ordered_json(mesh.targetNames[t])
                                                           : ordered_json(nullptr)}});
  }
  // The morph targets the page offers for expression keys (Shot::morphTargets):
  // names, or indices for meshes without extras.targetNames.
  ordered_json expressions = ordered_json::array();
  for (const edit::ExpressionRef& ref : shot.morphTargets())
    expressions.push_back(std::holds_alternative<int>(ref)
                              ? ordered_json(std::get<int>(ref))
                              : ordered_json(std::get<std::string>(ref)));
  const std::string logText = s.logJson();
  const auto path = [](const std::optional<std::filesystem::path>& p) {
    return p ? ordered_json(p->string()) : ordered_json(nullptr);
  };
  return {{"type", "state"},
          {"scene", settings_.scenePath.filename().string()},
          {"frame_count", s.timelineFrames()},
          {"animation_frames", shot.animation >= 0 ? shot.frameCount : 0},
          {"fps", shot.fps},
          {"width", settings_.session.render.width},
          {"height", settings_.session.render.height},
          {"lights", std::min(shot.lights, int(gpu::layout::kMaxLights))},
          {"targets", s.targets()},
          {"keyframes", s.keyframes()},
          {"light_keys", lightKeys},
          {"deltas", deltas},
          {"expressions", expressions},
          {"strokes", std::move(strokes)},
          {"can_undo", s.canUndo()},
          {"can_redo", s.canRedo()},
          {"refine", s.header().refine},
          {"units", edit::describe(s.header().units)},
          // The brushes and their fields' rules (edit/brush_fields.h).
          {"brushes", ordered_json::parse(edit::brushTableJson())},
          {"diagonal", shot.bounds0.diagonal()},
          // What the scene holds and how the shot sees it, as report.json's "scene".
          {"scene_info", sceneInfo_},
          {"log", path(settings_.logPath)},
          {"export", path(settings_.exportPath)},
          {"saved", !savedLog_.empty() && savedLog_ == logText},
          {"validation_messages", validationMessages_}};
}

}  // namespace locshade::paint
