#include "paint/fields.h"

#include <cmath>
#include <numbers>

#include "edit/stroke_log.h"
#include "error.h"
#include "text.h"

namespace locshade::paint {

void refuse(const std::string& path, const std::string& message) {
  throw Error(path + ": " + message);
}

std::string describe(const json& v) {
  // A string as every message shows one (text.h); other values as their
  // JSON, escaped and cut the same way.
  if (v.is_string()) return quote(v.get_ref<const std::string&>());
  const std::string text = v.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() <= kMaxQuotedChars) return escapeControls(text, false);
  return escapeControls(text.substr(0, kMaxQuotedChars - 3), false) + "... (" +
         std::to_string(text.size()) + " characters)";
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
  // An unsigned JSON integer past INT64_MAX is compared as itself, not wrapped.
  const bool above = v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(INT64_MAX);
  const std::int64_t i = above ? INT64_MAX : v.get<std::int64_t>();
  if (above || i < lo || i > hi)
    refuse(path, "must be in " + std::to_string(lo) + " .. " + std::to_string(hi) + ", got " +
                     describe(v));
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
template glm::vec<2, double> vec<2>(const json&, const std::string&);
template glm::vec<3, double> vec<3>(const json&, const std::string&);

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
  // The stroke log's ranges (edit/stroke_log.h), so that a view the page
  // sends renders finite and "Use this view" makes a camera the log holds.
  const double minYfov = edit::kMinFieldOfViewDeg * std::numbers::pi / 180.0;
  if (!(c.yfov >= minYfov && c.yfov < std::numbers::pi))
    refuse(path + ".yfov", "must be in [" + formatNumber(minYfov) + ", pi) radians, got " +
                               describe(v->at("yfov")));
  for (const auto& [name, point] : {std::pair{"eye", c.eye}, {"target", c.target}, {"up", c.up}})
    for (int i = 0; i < 3; ++i)
      if (!(std::abs(point[i]) <= edit::kMaxCoordinate))
        refuse(path + "." + name + "[" + std::to_string(i) + "]",
               "must be within +-" + formatNumber(edit::kMaxCoordinate) + ", got " +
                   formatNumber(point[i]));
  return c;
}

ordered_json cameraJson(const render::CameraState& c) {
  return {{"eye", {c.eye.x, c.eye.y, c.eye.z}},
          {"target", {c.target.x, c.target.y, c.target.z}},
          {"up", {c.up.x, c.up.y, c.up.z}},
          {"yfov", c.yfov}};
}

session::View readView(const json* v, const std::string& path) {
  if (!v) return session::View::Toon;
  if (v->is_string())
    if (const auto view = session::findView(v->get<std::string>());
        view && *view != session::View::Classes)
      return *view;
  refuse(path,
         "must be \"toon\", \"offset\", \"contours\" or \"before-after\", got " + describe(*v));
}

}  // namespace locshade::paint
