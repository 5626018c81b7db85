#include "paint/protocol.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <numbers>
#include <set>

#include "error.h"
#include "io/atomic_file.h"
#include "render/view.h"
#include "replay/report.h"
#include "scene/pose.h"
#include "shaders/layout.h"

namespace locshade::paint {

using nlohmann::json;
using nlohmann::ordered_json;

// The parsed message: its type, id and the whole object.
struct Painter::Request {
  std::string type;
  json id;  // null when absent
  json body;
};

namespace {

using Clock = std::chrono::steady_clock;

// Deeper JSON than this is refused while parsing (no message needs more than
// 4 levels; the cap keeps recursion in nlohmann's dump and destructor bounded).
constexpr int kMaxDepth = 32;
// Points of the brush circle sent with a pick.
constexpr int kOutlinePoints = 32;

struct TooDeep {};

[[noreturn]] void refuse(const std::string& path, const std::string& message) {
  throw Error(path + ": " + message);
}

std::string describe(const json& v) {
  std::string text = v.dump();
  return text.size() > 60 ? text.substr(0, 57) + "..." : text;
}

// Refuses members not in `known` ("paint.colour: unknown field; known: ...").
void onlyFields(const json& object, const std::string& path, std::set<std::string> known) {
  known.insert("type");
  known.insert("id");
  for (const auto& [key, value] : object.items()) {
    if (known.count(key)) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    refuse(path.empty() ? key : path + "." + key,
           "unknown field (this message takes: " + list + ")");
  }
}

double finiteNumber(const json& v, const std::string& path) {
  if (!v.is_number()) refuse(path, "must be a number, got " + describe(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) refuse(path, "must be finite");
  return d;
}

int intIn(const json& v, const std::string& path, int lo, int hi) {
  if (!v.is_number_integer()) refuse(path, "must be an integer, got " + describe(v));
  const auto i = v.get<std::int64_t>();
  if (i < lo || i > hi)
    refuse(path, "must be in " + std::to_string(lo) + " .. " + std::to_string(hi) + ", got " +
                     std::to_string(i));
  return static_cast<int>(i);
}

template <int N>
glm::vec<N, double> vec(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != N)
    refuse(path, "must be an array of " + std::to_string(N) + " numbers, got " + describe(v));
  glm::vec<N, double> out;
  for (int i = 0; i < N; ++i)
    out[i] = finiteNumber(v[static_cast<std::size_t>(i)], path + "[" + std::to_string(i) + "]");
  return out;
}

std::optional<render::CameraState> readCamera(const json* v, const std::string& path) {
  if (!v || v->is_null()) return std::nullopt;
  if (!v->is_object()) refuse(path, "must be a camera object or null, got " + describe(*v));
  for (const auto& [key, value] : v->items())
    if (key != "eye" && key != "target" && key != "up" && key != "yfov")
      refuse(path + "." + key, "unknown field (a camera has eye, target, up, yfov)");
  for (const char* key : {"eye", "target", "up", "yfov"})
    if (!v->contains(key)) refuse(path + "." + key, "is required");
  render::CameraState c;
  c.eye = vec<3>(v->at("eye"), path + ".eye");
  c.target = vec<3>(v->at("target"), path + ".target");
  c.up = vec<3>(v->at("up"), path + ".up");
  c.yfov = finiteNumber(v->at("yfov"), path + ".yfov");
  const glm::dvec3 forward = c.target - c.eye;
  if (glm::length(forward) <= 0.0) refuse(path + ".target", "must differ from eye");
  if (glm::length(glm::cross(forward, c.up)) <= 1e-12 * glm::length(forward) * glm::length(c.up))
    refuse(path + ".up", "must be non-zero and not along the view direction");
  if (!(c.yfov > 0.0 && c.yfov < std::numbers::pi))
    refuse(path + ".yfov", "must be in (0, pi) radians, got " + describe(v->at("yfov")));
  return c;
}

ordered_json cameraJson(const render::CameraState& c) {
  return {{"eye", {c.eye.x, c.eye.y, c.eye.z}},
          {"target", {c.target.x, c.target.y, c.target.z}},
          {"up", {c.up.x, c.up.y, c.up.z}},
          {"yfov", c.yfov}};
}

using replay::View;

// The CLI's --view modes (replay::View, named by replay::describeView), less
// "classes" (a debugging view).
View readView(const json* v, const std::string& path) {
  if (!v) return View::Toon;
  if (v->is_string())
    for (View view : {View::Toon, View::Offset, View::Contours, View::BeforeAfter})
      if (v->get<std::string>() == replay::describeView(view)) return view;
  refuse(path,
         "must be \"toon\", \"offset\", \"contours\" or \"before-after\", got " + describe(*v));
}

const json* member(const json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

const json& required(const json& object, const std::string& path, const char* key) {
  const json* v = member(object, key);
  if (!v) refuse(path + "." + key, "is required");
  return *v;
}

// Two images of one height side by side (before-after: unedited left).
render::FrameImage sideBySide(const render::FrameImage& left, const render::FrameImage& right) {
  render::FrameImage out;
  out.width = left.width + right.width;
  out.height = left.height;
  out.pixels.resize(std::size_t{out.width} * out.height * 4);
  const std::size_t l = std::size_t{left.width} * 4, r = std::size_t{right.width} * 4;
  for (std::uint32_t y = 0; y < out.height; ++y) {
    std::copy_n(left.pixels.data() + y * l, l, out.pixels.data() + y * (l + r));
    std::copy_n(right.pixels.data() + y * r, r, out.pixels.data() + y * (l + r) + l);
  }
  return out;
}

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Puts `key` into a track of keys ordered by frame, replacing the key at its frame.
template <typename Key>
void setKey(std::vector<Key>& keys, Key key) {
  auto at =
      std::find_if(keys.begin(), keys.end(), [&](const Key& k) { return k.frame >= key.frame; });
  if (at != keys.end() && at->frame == key.frame)
    *at = key;
  else
    keys.insert(at, key);
}

std::string text(const ordered_json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace

std::string errorReply(std::string_view request, std::string_view message) {
  ordered_json j = {{"type", "error"},
                    {"request", request.empty() ? ordered_json(nullptr) : ordered_json(request)},
                    {"message", message}};
  return text(j);
}

Painter::Painter(gpu::Context& context, const scene::Scene& scene, const edit::StrokeLog& log,
                 PainterSettings settings)
    : context_(context), scene_(scene), settings_(std::move(settings)), header_(log) {
  header_.strokes.clear();
  session_ = std::make_unique<session::Session>(context_, scene_, header_, settings_.session);
  const std::string name = settings_.logPath ? settings_.logPath->string() : "the log";
  for (const edit::Stroke& stroke : log.strokes) {
    try {
      session_->apply(stroke);
    } catch (const Error& e) {
      throw Error(name + ": " + e.what(), e.kind());
    }
  }
  extendTimeline();
  // A log read from disk is what is applied now.
  if (settings_.logPath && std::filesystem::exists(*settings_.logPath))
    savedLog_ = session_->logJson();
  countValidationMessages();
}

Painter::~Painter() = default;

void Painter::extendTimeline() {
  const session::Shot& shot = session_->shot();
  frames_ =
      settings_.frames.value_or(shot.animation >= 0 ? shot.frameCount : kStaticTimelineFrames);
  for (const edit::Stroke& stroke : session_->log().strokes)
    frames_ = std::max(frames_, stroke.frame + 1);
}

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
    try {
      request.body = json::parse(message, [](int depth, json::parse_event_t, json&) {
        if (depth > kMaxDepth) throw TooDeep{};
        return true;
      });
    } catch (const TooDeep&) {
      throw Error("message: JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
    } catch (const json::parse_error& e) {
      std::string what = e.what();
      if (const auto end = what.find("] "); end != std::string::npos) what.erase(0, end + 2);
      throw Error("message: invalid JSON: " + what);
    }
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
    // below is transactional), so the error is the whole reply.
    ordered_json j = {
        {"type", "error"},
        {"request", request.type.empty() ? ordered_json(nullptr) : ordered_json(request.type)},
        {"message", e.what()}};
    if (!request.id.is_null()) j["id"] = request.id;
    out.assign(1, Outgoing{false, text(j)});
  }
  countValidationMessages();
  return out;
}

std::vector<Outgoing> Painter::dispatch(const Request& r) {
  const json& b = r.body;
  const std::string& t = r.type;
  std::vector<Outgoing> out;
  const auto reply = [&](ordered_json j) {
    if (!r.id.is_null()) j["id"] = r.id;
    out.push_back({false, text(j)});
  };
  const auto state = [&] { reply(stateJson()); };
  session::Session& s = *session_;
  // Every field is read before anything changes: a bad "render" refuses the
  // whole request.
  const std::optional<RenderSpec> render = readRender(r);

  if (t == "hello") {
    onlyFields(b, t, {});
    state();
  } else if (t == "render") {
    onlyFields(b, t, {"frame", "view", "camera"});
    renderInto(r, render, out);
  } else if (t == "pick") {
    onlyFields(b, t, {"frame", "uv", "camera", "radius"});
    const int frame = intIn(required(b, t, "frame"), t + ".frame", 0, frames_ - 1);
    const glm::dvec2 uv = vec<2>(required(b, t, "uv"), t + ".uv");
    const auto camera = readCamera(member(b, "camera"), t + ".camera");
    std::optional<double> radius;
    if (const json* v = member(b, "radius")) {
      radius = finiteNumber(*v, t + ".radius");
      if (*radius <= 0.0) refuse(t + ".radius", "must be > 0, got " + describe(*v));
    }
    session::SurfaceResolver& resolver = s.editor().resolver();
    const auto hit = resolver.pick(frame, uv, camera ? &*camera : nullptr);
    ordered_json j = {{"type", "pick"}, {"hit", bool(hit)}};
    if (hit) {
      const std::string target = resolver.targetName(hit->instance);
      j["target"] = target.empty() ? ordered_json(nullptr) : ordered_json(target);
      j["triangle"] = hit->triangle;
      j["barycentric"] = {hit->barycentric.x, hit->barycentric.y, hit->barycentric.z};
      j["position"] = {hit->position.x, hit->position.y, hit->position.z};
      if (radius) {
        // The brush circle on the hit triangle's plane, projected as the
        // raster pass projects (render/view.h), so it lies on the surface.
        const auto& indices = scene_.primitive(scene_.instances[hit->instance]).indices;
        const edit::PositionField pos = resolver.positions(hit->instance);
        const glm::dvec3 a = pos.at(indices[3 * hit->triangle]);
        const glm::dvec3 bb = pos.at(indices[3 * hit->triangle + 1]);
        const glm::dvec3 c = pos.at(indices[3 * hit->triangle + 2]);
        glm::dvec3 n = glm::cross(bb - a, c - a);
        n = glm::length(n) > 0.0 ? glm::normalize(n) : glm::dvec3(0.0, 0.0, 1.0);
        const glm::dvec3 helper = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
        const glm::dvec3 t1 = glm::normalize(glm::cross(n, helper));
        const glm::dvec3 t2 = glm::cross(n, t1);
        const render::CameraState cam =
            camera ? *camera : s.shot().frameState(frame, s.shot().poseAt(frame)).camera;
        const glm::dmat4 viewProj =
            render::projectionMatrix(cam, s.shot().aspect, s.shot().bounds0) *
            render::viewMatrix(cam);
        const double r0 = *radius * s.shot().lengthUnit;
        ordered_json outline = ordered_json::array();
        for (int i = 0; i < kOutlinePoints; ++i) {
          const double angle = 2.0 * std::numbers::pi * i / kOutlinePoints;
          const glm::dvec3 p = hit->position + r0 * (std::cos(angle) * t1 + std::sin(angle) * t2);
          const glm::dvec4 clip = viewProj * glm::dvec4(p, 1.0);
          if (clip.w <= 0.0) continue;  // behind the eye
          outline.push_back({0.5 * (clip.x / clip.w + 1.0), 0.5 * (clip.y / clip.w + 1.0)});
        }
        j["outline"] = std::move(outline);
      }
    }
    reply(std::move(j));
  } else if (t == "paint" || t == "apply") {
    std::string strokeText;
    if (t == "paint") {
      onlyFields(b, t, {"frame", "camera", "points", "stroke", "render"});
      const int frame = intIn(required(b, t, "frame"), t + ".frame", 0, frames_ - 1);
      const auto camera = readCamera(member(b, "camera"), t + ".camera");
      const json& points = required(b, t, "points");
      if (!points.is_array() || points.empty() || points.size() > edit::kMaxSamplesPerStroke)
        refuse(t + ".points", "must be an array of 1 .. " +
                                  std::to_string(edit::kMaxSamplesPerStroke) + " [u, v] points");
      json stroke = required(b, t, "stroke");
      if (!stroke.is_object()) refuse(t + ".stroke", "must be an object, got " + describe(stroke));
      for (const char* key : {"frame", "target", "samples"})
        if (stroke.contains(key))
          refuse(t + ".stroke." + key, "is set by the server (from paint.frame and paint.points)");
      // Each point's ray from the page's camera; the samples are the
      // surface points on the primitive the first landing point hits.
      session::SurfaceResolver& resolver = s.editor().resolver();
      std::vector<glm::dvec2> uvs;
      for (std::size_t i = 0; i < points.size(); ++i)
        uvs.push_back(vec<2>(points[i], t + ".points[" + std::to_string(i) + "]"));
      json samples = json::array();
      std::optional<std::size_t> instance;
      for (const glm::dvec2& uv : uvs) {
        const auto hit = resolver.pick(frame, uv, camera ? &*camera : nullptr);
        if (!hit || (instance && hit->instance != *instance)) continue;
        instance = hit->instance;
        samples.push_back(
            {{"triangle", hit->triangle},
             {"barycentric", {hit->barycentric.x, hit->barycentric.y, hit->barycentric.z}}});
      }
      if (!instance)
        refuse(t + ".points", "none of the " + std::to_string(uvs.size()) +
                                  " points lands on a surface at frame " + std::to_string(frame) +
                                  " in this view; nothing changed");
      const std::string target = resolver.targetName(*instance);
      if (target.empty() && scene_.instances.size() > 1)
        refuse(t + ".points",
               "the painted surface has no name that selects it (a node or mesh name used "
               "once), so a log cannot name its target; nothing changed");
      stroke["frame"] = frame;
      if (!target.empty()) stroke["target"] = target;
      stroke["samples"] = std::move(samples);
      strokeText = stroke.dump();
    } else {
      onlyFields(b, t, {"stroke", "render"});
      strokeText = required(b, t, "stroke").dump();
    }
    // The same rules as a log's stroke, then the session's own checks.
    const edit::Stroke stroke = edit::parseStroke(strokeText, s.strokeCount(), "");
    const session::StrokeRecord record = s.apply(stroke);
    extendTimeline();
    edit::StrokeLog one = header_;
    one.strokes.assign(1, stroke);
    const json written = json::parse(edit::writeStrokeLog(one));
    reply({{"type", "applied"},
           {"record", ordered_json::parse(replay::strokeJson(record).dump())},
           {"stroke", ordered_json::parse(written.at("strokes").at(0).dump())}});
    state();
    renderInto(r, render, out);
  } else if (t == "undo" || t == "redo") {
    onlyFields(b, t, {"render"});
    if (t == "undo" ? !s.canUndo() : !s.canRedo()) throw Error(t + ": there is nothing to " + t);
    t == "undo" ? s.undo() : s.redo();
    state();
    renderInto(r, render, out);
  } else if (t == "set-camera") {
    onlyFields(b, t, {"camera", "render"});
    const auto camera = readCamera(&required(b, t, "camera"), t + ".camera");
    if (!camera) refuse(t + ".camera", "must be a camera (null is the shot's own)");
    edit::StrokeLog header = header_;
    edit::CameraSpec spec;
    spec.eye = camera->eye;
    spec.target = camera->target;
    spec.up = camera->up;
    spec.yfovDeg = camera->yfov * 180.0 / std::numbers::pi;
    header.camera = spec;
    reopen(std::move(header), t);
    state();
    renderInto(r, render, out);
  } else if (t == "set-light") {
    onlyFields(b, t, {"light", "frame", "direction", "render"});
    const int shaded = std::min(s.shot().lights, static_cast<int>(gpu::layout::kMaxLights));
    const int light = intIn(required(b, t, "light"), t + ".light", 0, shaded - 1);
    const int frame = intIn(required(b, t, "frame"), t + ".frame", 0, frames_ - 1);
    const glm::dvec3 direction = vec<3>(required(b, t, "direction"), t + ".direction");
    if (direction == glm::dvec3(0.0)) refuse(t + ".direction", "must be non-zero");
    edit::StrokeLog header = header_;
    if (!header.lights) header.lights = logLights(s.shot());
    if (static_cast<std::size_t>(light) >= header.lights->size())
      refuse(t + ".light", std::to_string(light) + " is out of range (the log has " +
                               std::to_string(header.lights->size()) + " light(s))");
    edit::LightSpec& spec = (*header.lights)[static_cast<std::size_t>(light)];
    if (spec.type != edit::LightSpec::Type::Directional)
      refuse(t + ".light",
             std::to_string(light) + " is a point light; only a directional light has a direction");
    // The light's direction at `frame` becomes a key of its track (the first
    // key makes the light that direction at every frame).
    setKey(spec.keys, edit::LightKey{frame, direction});
    if (spec.keys.size() == 1) spec.value = direction;
    reopen(std::move(header), t);
    state();
    renderInto(r, render, out);
  } else if (t == "set-expression") {
    onlyFields(b, t, {"expression", "frame", "weight", "render"});
    const json& ref = required(b, t, "expression");
    edit::ExpressionRef expression;
    if (ref.is_string() && !ref.get<std::string>().empty())
      expression = ref.get<std::string>();
    else if (ref.is_number_integer())
      expression = intIn(ref, t + ".expression", 0, INT_MAX);
    else
      refuse(t + ".expression", "must be a morph target name or index, got " + describe(ref));
    const int frame = intIn(required(b, t, "frame"), t + ".frame", 0, frames_ - 1);
    const double weight = finiteNumber(required(b, t, "weight"), t + ".weight");
    edit::StrokeLog header = header_;
    auto track =
        std::find_if(header.expressions.begin(), header.expressions.end(),
                     [&](const edit::ExpressionTrack& e) { return e.expression == expression; });
    if (track == header.expressions.end()) {
      header.expressions.push_back({expression, {}});
      track = std::prev(header.expressions.end());
    }
    setKey(track->keys, edit::WeightKey{frame, weight});
    reopen(std::move(header), t);
    state();
    renderInto(r, render, out);
  } else if (t == "save") {
    onlyFields(b, t, {});
    if (!settings_.logPath)
      throw Error(
          "save: locshade-paint was started without --log PATH, so there is nowhere to "
          "save");
    const std::string logText = s.logJson();
    io::writeFileAtomically(*settings_.logPath, logText);
    savedLog_ = logText;
    reply({{"type", "saved"},
           {"path", settings_.logPath->string()},
           {"strokes", s.strokeCount()},
           {"bytes", logText.size()}});
    state();
  } else if (t == "export") {
    onlyFields(b, t, {});
    if (!settings_.exportPath)
      throw Error(
          "export: locshade-paint was started without --export PATH, so there is "
          "nowhere to export");
    replay::writeEditedScene(*settings_.exportPath, scene_, s.shot(), s.editor().offsets());
    reply({{"type", "exported"},
           {"path", settings_.exportPath->string()},
           {"bytes", std::filesystem::file_size(*settings_.exportPath)}});
  } else {
    refuse("type",
           "unknown message type " + describe(b.at("type")) +
               " (known: hello, render, pick, paint, apply, undo, redo, set-camera, set-light, "
               "set-expression, save, export)");
  }
  return out;
}

// A new session on `header` with the applied strokes applied again; the old
// one stays until every stroke applied (a refusal keeps it, and the header).
// The header is read back by the stroke log's own rules first, so a change
// that a log could not hold (opposite neighbouring light keys, ...) is refused
// with the log's message.
void Painter::reopen(edit::StrokeLog header, const std::string& request) {
  header.strokes.clear();
  const edit::StrokeLog applied = session_->log();
  std::unique_ptr<session::Session> next;
  try {
    header = edit::parseStrokeLog(edit::writeStrokeLog(header), "");
    next = std::make_unique<session::Session>(context_, scene_, header, settings_.session);
    for (const edit::Stroke& stroke : applied.strokes) next->apply(stroke);
  } catch (const Error& e) {
    // named by the request, then by the log's field the change would make
    throw Error(request + ": the log would not hold it (nothing changed): " + e.what(), e.kind());
  }
  header_ = std::move(header);
  session_ = std::move(next);
  extendTimeline();
}

// The shot's lights as the log's (for a first set-light on a log without
// lights): each light as frame 0 shades it. A spot light has no log form.
std::vector<edit::LightSpec> Painter::logLights(const session::Shot& shot) const {
  const scene::Pose pose = shot.poseAt(0);
  const render::FrameState state = shot.frameState(0, pose);
  const auto cannot = [](const std::string& why) {
    refuse("set-light", why +
                            ", which a stroke log's lights cannot describe; give the log its "
                            "own \"lights\" first");
  };
  if (shot.lights > static_cast<int>(state.lights.size()))
    cannot("the shot has " + std::to_string(shot.lights) + " lights, more than the " +
           std::to_string(state.lights.size()) + " shaded");
  // Copied as frame 0 shades them, so they must not move over the shot.
  for (int frame = 1; frame < frames_; ++frame) {
    const scene::Pose at = shot.poseAt(frame);
    const render::FrameState other = shot.frameState(frame, at);
    for (std::size_t l = 0; l < state.lights.size(); ++l) {
      const render::LightState &a = state.lights[l], &b = other.lights[l];
      if (a.direction != b.direction || a.position != b.position || a.color != b.color)
        cannot("the shot's light " + std::to_string(l) + " moves (it differs at frame " +
               std::to_string(frame) + " from frame 0)");
    }
  }
  std::vector<edit::LightSpec> lights;
  for (std::size_t l = 0; l < state.lights.size(); ++l) {
    const render::LightState& light = state.lights[l];
    edit::LightSpec spec;
    if (light.type == render::LightState::Type::Spot)
      cannot("the shot's light " + std::to_string(l) + " is a spot light (from the scene)");
    if (light.range > 0.0)
      cannot("the shot's light " + std::to_string(l) + " has a range (from the scene)");
    spec.type = light.type == render::LightState::Type::Point ? edit::LightSpec::Type::Point
                                                              : edit::LightSpec::Type::Directional;
    spec.value = spec.type == edit::LightSpec::Type::Point ? light.position : light.direction;
    spec.color = light.color;
    lights.push_back(spec);
  }
  return lights;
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
      if (key != "frame" && key != "view" && key != "camera")
        refuse(path + "." + key, "unknown field (render takes frame, view, camera)");
  }
  RenderSpec out;
  out.frame = intIn(required(*spec, path, "frame"), path + ".frame", 0, frames_ - 1);
  out.view = static_cast<int>(readView(member(*spec, "view"), path + ".view"));
  out.camera = readCamera(member(*spec, "camera"), path + ".camera");
  return out;
}

// A "frame" reply and the pixels.
void Painter::renderInto(const Request& r, const std::optional<RenderSpec>& spec,
                         std::vector<Outgoing>& out) {
  if (!spec) return;
  session::Session& s = *session_;
  const int frame = spec->frame;
  const View view = static_cast<View>(spec->view);
  const std::optional<render::CameraState>& camera = spec->camera;
  const auto start = Clock::now();
  const render::CameraState* cam = camera ? &*camera : nullptr;
  render::FrameImage image;
  switch (view) {
    case View::Toon:
      image = s.render(frame, render::ViewMode::Toon, cam);
      break;
    case View::Offset:
      image = s.render(frame, render::ViewMode::Offset, cam);
      break;
    case View::Contours:
      image = s.render(frame, render::ViewMode::Contours, cam);
      break;
    case View::Classes:  // not offered (readView)
    case View::BeforeAfter:
      image = sideBySide(s.render(frame, render::ViewMode::Unedited, cam),
                         s.render(frame, render::ViewMode::Toon, cam));
      break;
  }
  const double ms = msSince(start);
  const scene::Pose pose = s.shot().poseAt(frame);
  const render::FrameState state = s.shot().frameState(frame, pose);
  ordered_json j = {{"type", "frame"},
                    {"frame", frame},
                    {"view", replay::describeView(view)},
                    {"width", image.width},
                    {"height", image.height},
                    {"camera", cameraJson(camera ? *camera : state.camera)},
                    {"ms", {{"render", ms}}}};
  // What the light and expression keys of this frame blend by.
  ordered_json lights = ordered_json::array();
  for (const render::LightState& light : state.lights)
    lights.push_back(light.type == render::LightState::Type::Directional
                         ? ordered_json{light.direction.x, light.direction.y, light.direction.z}
                         : ordered_json(nullptr));
  j["light_directions"] = std::move(lights);
  ordered_json weights = ordered_json::object();
  for (const edit::ExpressionTrack& track : header_.expressions)
    weights[std::holds_alternative<int>(track.expression)
                ? std::to_string(std::get<int>(track.expression))
                : std::get<std::string>(track.expression)] = edit::weightAt(track, frame);
  j["expression_weights"] = std::move(weights);
  if (!r.id.is_null()) j["id"] = r.id;
  out.push_back({false, text(j)});
  out.push_back({true, std::string(image.pixels.begin(), image.pixels.end())});
}

nlohmann::ordered_json Painter::stateJson() const {
  const session::Session& s = *session_;
  const session::Shot& shot = s.shot();
  ordered_json targets = ordered_json::array();
  const session::SurfaceResolver& resolver = s.editor().resolver();
  for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
    const std::string name = resolver.targetName(i);
    if (!name.empty()) targets.push_back(name);
  }
  ordered_json strokes = ordered_json::array();
  for (const session::StrokeRecord& record : s.records())
    strokes.push_back(ordered_json::parse(replay::strokeJson(record).dump()));
  const std::string logText = s.logJson();
  ordered_json lightKeys = ordered_json::array();
  for (const session::LightKeyId& key : s.editor().offsets().lightKeys())
    lightKeys.push_back({{"light", key.light},
                         {"direction", {key.direction.x, key.direction.y, key.direction.z}},
                         {"frame", key.frame}});
  ordered_json deltas = ordered_json::array();
  for (const session::DeltaId& d : s.editor().offsets().deltas()) {
    const scene::Mesh& mesh =
        scene_.meshes[static_cast<std::size_t>(scene_.instances[d.instance].mesh)];
    const auto t = static_cast<std::size_t>(d.target);
    const std::string target = resolver.targetName(d.instance);
    deltas.push_back({{"target", target.empty() ? ordered_json(nullptr) : ordered_json(target)},
                      {"morph_target", d.target},
                      {"name", t < mesh.targetNames.size() ? ordered_json(mesh.targetNames[t])
                                                           : ordered_json(nullptr)}});
  }
  ordered_json j = {{"type", "state"},
                    {"scene", settings_.scenePath.filename().string()},
                    {"frame_count", frames_},
                    {"animation_frames", shot.animation >= 0 ? shot.frameCount : 0},
                    {"fps", shot.fps},
                    {"width", settings_.session.render.width},
                    {"height", settings_.session.render.height},
                    {"lights", std::min(shot.lights, int(gpu::layout::kMaxLights))},
                    {"targets", std::move(targets)},
                    {"keyframes", s.editor().keyframes()},
                    {"light_keys", lightKeys},
                    {"deltas", deltas},
                    {"expressions", expressionNames()},
                    {"strokes", std::move(strokes)},
                    {"can_undo", s.canUndo()},
                    {"can_redo", s.canRedo()},
                    {"refine", header_.refine},
                    {"units", edit::describe(header_.units)},
                    // The brushes and their fields' rules (edit/brush_fields.h).
                    {"brushes", ordered_json::parse(edit::brushTableJson())},
                    {"diagonal", shot.bounds0.diagonal()},
                    {"log", settings_.logPath ? ordered_json(settings_.logPath->string())
                                              : ordered_json(nullptr)},
                    {"export", settings_.exportPath ? ordered_json(settings_.exportPath->string())
                                                    : ordered_json(nullptr)},
                    {"saved", !savedLog_.empty() && savedLog_ == logText},
                    {"validation_messages", validationMessages_}};
  return j;
}

// The morph targets the page offers for expression keys (Shot::morphTargets):
// names, or indices for meshes without extras.targetNames.
nlohmann::ordered_json Painter::expressionNames() const {
  ordered_json names = ordered_json::array();
  for (const edit::ExpressionRef& ref : session_->shot().morphTargets())
    names.push_back(std::holds_alternative<int>(ref) ? ordered_json(std::get<int>(ref))
                                                     : ordered_json(std::get<std::string>(ref)));
  return names;
}

}  // namespace locshade::paint
