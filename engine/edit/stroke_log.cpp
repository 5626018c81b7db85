#include "edit/stroke_log.h"

#include "edit/json_reader.h"
#include "edit/spelling.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <utility>

#include <nlohmann/json.hpp>

#include "error.h"
#include "text.h"

namespace locshade::edit {

namespace {

// ordered_json keeps document order, so the first offending field in the file
// is the one reported. Its objects are vectors: lookups are linear, which the
// kMaxObjectFields cap keeps cheap.
using Json = nlohmann::ordered_json;

// Thrown inside this file only; parseStrokeLog turns it into a locshade::Error
// with the source name in front.
struct FieldError {
  std::string path;  // e.g. "strokes[3].radius"; empty: the whole document
  std::string message;
};

[[noreturn]] void fail(std::string path, std::string message) {
  throw FieldError{std::move(path), std::move(message)};
}

// ---- Message text ----

// A string from the log, terminal-safe and bounded (text.h).
std::string quoteText(std::string_view text) {
  return quote(text);
}

// The value as a message shows it after "got".
std::string describeValue(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case Json::value_t::number_integer:
      return std::to_string(value.get<std::int64_t>());
    case Json::value_t::number_unsigned:
      return std::to_string(value.get<std::uint64_t>());
    case Json::value_t::number_float:
      return formatNumber(value.get<double>());
    case Json::value_t::string:
      return quoteText(value.get_ref<const std::string&>());
    case Json::value_t::array:
      return "an array of " + std::to_string(value.size());
    case Json::value_t::object:
      return "an object";
    default:
      return std::string("a ") + value.type_name();
  }
}

// ".radius", or ["odd key"] for keys that are not plain identifiers.
std::string keyPart(std::string_view key, bool first) {
  return jsonKeyPart(key, first);
}

// "a dark stroke", "an intensity stroke".
std::string withArticle(const std::string& word) {
  const bool vowel =
      !word.empty() && std::string_view("aeiou").find(word[0]) != std::string_view::npos;
  return (vowel ? "an " : "a ") + word;
}

std::string child(const std::string& parent, std::string_view key) {
  return parent + keyPart(key, parent.empty());
}

std::string item(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

// ---- Typed readers: each takes a value and its path ----

using Fields = std::initializer_list<std::string_view>;

std::string joined(Fields names) {
  std::string text;
  for (std::string_view name : names) text += (text.empty() ? "" : ", ") + std::string(name);
  return text;
}

void requireObject(const Json& value, const std::string& path, std::string_view what) {
  if (!value.is_object())
    fail(path, "must be an object (" + std::string(what) + "), got " + describeValue(value));
}

// Every key of object must be one of known; what names the object in hints.
void rejectUnknown(const Json& object, const std::string& path, Fields known,
                   std::string_view what) {
  for (const auto& member : object.get_ref<const Json::object_t&>()) {
    const std::string& key = member.first;
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string hint = std::string(what) + " has " + joined(known);
    if (const std::string close = closestWord(key, known); !close.empty())
      hint = "did you mean \"" + close + "\"?";
    fail(child(path, key), "unknown field (" + hint + ")");
  }
}

const Json* field(const Json& object, std::string_view key) {
  const auto it = object.find(std::string(key));
  return it == object.end() ? nullptr : &*it;
}

const Json& required(const Json& object, const std::string& path, std::string_view key) {
  const Json* value = field(object, key);
  if (!value) fail(child(path, key), "required field is missing");
  return *value;
}

// Finite (the parser refused overflow) and within the 32-bit float range
// every number ends up in on the GPU: 1e39 would become +inf there.
double number(const Json& value, const std::string& path) {
  if (!value.is_number()) fail(path, "must be a number, got " + describeValue(value));
  const double x = value.get<double>();
  if (!(std::abs(x) <= double(kMaxFloat)))
    fail(path, "must be within the 32-bit float range (|x| <= " + formatNumber(kMaxFloat) +
                   "), got " + describeValue(value));
  return x;
}

double positive(const Json& value, const std::string& path) {
  const double x = number(value, path);
  if (!(x > 0.0)) fail(path, "must be > 0, got " + describeValue(value));
  return x;
}

double nonNegative(const Json& value, const std::string& path) {
  const double x = number(value, path);
  if (!(x >= 0.0)) fail(path, "must be >= 0, got " + describeValue(value));
  return x;
}

// An integral number (JSON Schema's "integer") in [lo, hi].
std::int64_t integer(const Json& value, const std::string& path, std::int64_t lo, std::int64_t hi) {
  if (!value.is_number()) fail(path, "must be an integer, got " + describeValue(value));
  bool below = false, above = false;
  std::int64_t result = 0;
  if (value.is_number_unsigned()) {
    const auto u = value.get<std::uint64_t>();
    above = u > static_cast<std::uint64_t>(hi);  // hi >= 0 for every caller
    if (!above) result = static_cast<std::int64_t>(u);
    below = !above && result < lo;
  } else if (value.is_number_integer()) {
    result = value.get<std::int64_t>();
    below = result < lo;
    above = result > hi;
  } else {
    const double d = value.get<double>();
    if (d != std::floor(d)) fail(path, "must be an integer, got " + describeValue(value));
    below = d < static_cast<double>(lo);
    above = d > static_cast<double>(hi);
    if (!below && !above) result = static_cast<std::int64_t>(d);
  }
  if (below) fail(path, "must be >= " + std::to_string(lo) + ", got " + describeValue(value));
  if (above) fail(path, "must be <= " + std::to_string(hi) + ", got " + describeValue(value));
  return result;
}

int intIn(const Json& value, const std::string& path, int lo, int hi) {
  return static_cast<int>(integer(value, path, lo, hi));
}

bool boolean(const Json& value, const std::string& path) {
  if (!value.is_boolean()) fail(path, "must be true or false, got " + describeValue(value));
  return value.get<bool>();
}

std::string nonEmptyString(const Json& value, const std::string& path) {
  if (!value.is_string() || value.get_ref<const std::string&>().empty())
    fail(path, "must be a non-empty string, got " + describeValue(value));
  return value.get<std::string>();
}

template <int N>
glm::vec<N, double> vector(const Json& value, const std::string& path) {
  static constexpr const char* kShape = N == 3 ? "[x, y, z]" : "[u, v]";
  if (!value.is_array() || value.size() != N)
    fail(path, std::string("must be ") + kShape + " (an array of " + std::to_string(N) +
                   " numbers), got " + describeValue(value));
  glm::vec<N, double> result;
  for (int i = 0; i < N; ++i) {
    const auto index = static_cast<std::size_t>(i);
    result[i] = number(value[index], item(path, index));
  }
  return result;
}

// A point or direction in space: each component within +-kMaxCoordinate.
glm::dvec3 point(const Json& value, const std::string& path) {
  const glm::dvec3 p = vector<3>(value, path);
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(p[i]) <= kMaxCoordinate))
      fail(item(path, static_cast<std::size_t>(i)),
           "must be within +-" + formatNumber(kMaxCoordinate) +
               " (squared lengths must stay within the 32-bit float range), got " +
               describeValue(value[static_cast<std::size_t>(i)]));
  }
  return p;
}

glm::dvec3 nonZero(const Json& value, const std::string& path) {
  const glm::dvec3 v = point(value, path);
  if (v == glm::dvec3(0.0)) fail(path, "must be non-zero, got [0, 0, 0]");
  return v;
}

// names: (spelling, enumerator) pairs, a braced list or an array.
template <typename E, typename Names = std::initializer_list<std::pair<std::string_view, E>>>
E enumeration(const Json& value, const std::string& path, const Names& names) {
  if (value.is_string()) {
    for (const auto& [name, e] : names)
      if (value.get_ref<const std::string&>() == name) return e;
  }
  std::string list;
  for (const auto& [name, e] : names)
    list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  fail(path, "must be one of " + list + ", got " + describeValue(value));
}

// ---- Keys ----

// Key frames: integers 0 .. kMaxFrame, strictly increasing along the track.
int keyFrame(const Json& key, const std::string& path, const int* previous) {
  const int frame = intIn(required(key, path, "frame"), child(path, "frame"), 0, kMaxFrame);
  if (previous && frame <= *previous)
    fail(child(path, "frame"), "must be greater than the previous key's frame " +
                                   std::to_string(*previous) + ", got " + std::to_string(frame));
  return frame;
}

const Json& keyArray(const Json& light, const std::string& path) {
  const Json& keys = *field(light, "keys");
  if (!keys.is_array() || keys.empty())
    fail(child(path, "keys"), "must be a non-empty array of keys, got " + describeValue(keys));
  return keys;
}

// Scaled first so that huge components do not overflow.
glm::dvec3 unit(glm::dvec3 v) {
  const double scale = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  return scale > 0.0 ? glm::normalize(v / scale) : v;
}

constexpr double kOppositeTolerance = 1e-6;

// ---- Lights ----

std::vector<LightKey> readLightKeys(const Json& light, const std::string& path,
                                    LightSpec::Type type) {
  const Json& keys = keyArray(light, path);
  const bool directional = type == LightSpec::Type::Directional;
  const std::string_view valueName = directional ? "direction" : "position";
  std::vector<LightKey> result;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string keyPath = item(child(path, "keys"), i);
    requireObject(keys[i], keyPath, "a light key");
    rejectUnknown(keys[i], keyPath, {"frame", valueName}, "a key of this light");
    LightKey key;
    key.frame = keyFrame(keys[i], keyPath, result.empty() ? nullptr : &result.back().frame);
    const std::string valuePath = child(keyPath, valueName);
    const Json& value = required(keys[i], keyPath, valueName);
    key.value = directional ? nonZero(value, valuePath) : point(value, valuePath);
    if (directional && !result.empty() &&
        glm::length(unit(result.back().value) + unit(key.value)) < kOppositeTolerance)
      fail(valuePath,
           "is opposite to the previous key's direction, so the interpolated direction "
           "would pass through zero");
    result.push_back(key);
  }
  return result;
}

LightSpec readLight(const Json& value, const std::string& path) {
  requireObject(value, path, "a light");
  rejectUnknown(value, path, {"type", "direction", "position", "color", "intensity", "keys"},
                "a light");
  LightSpec light;
  light.type = enumeration<LightSpec::Type>(
      required(value, path, "type"), child(path, "type"),
      {{"directional", LightSpec::Type::Directional}, {"point", LightSpec::Type::Point}});
  const bool directional = light.type == LightSpec::Type::Directional;
  const std::string_view valueName = directional ? "direction" : "position";
  const std::string_view otherName = directional ? "position" : "direction";
  if (field(value, otherName))
    fail(child(path, otherName), "does not apply to " + withArticle(describe(light.type)) +
                                     " light (it has " + std::string(valueName) + ")");
  if (field(value, "keys")) light.keys = readLightKeys(value, path, light.type);
  if (const Json* v = field(value, valueName)) {
    const std::string valuePath = child(path, valueName);
    light.value = directional ? nonZero(*v, valuePath) : point(*v, valuePath);
  } else if (light.keys.empty()) {
    fail(child(path, valueName), "required field is missing");
  } else {
    light.value = light.keys.front().value;
  }
  if (const Json* v = field(value, "color")) {
    light.color = vector<3>(*v, child(path, "color"));
    for (std::size_t i = 0; i < 3; ++i) nonNegative((*v)[i], item(child(path, "color"), i));
  }
  if (const Json* v = field(value, "intensity"))
    light.intensity = nonNegative(*v, child(path, "intensity"));
  // The shader's light colour is the product, in 32-bit float.
  for (int c = 0; c < 3; ++c)
    if (!(light.color[c] * light.intensity <= double(kMaxFloat)))
      fail(path, "color[" + std::to_string(c) +
                     "] x intensity = " + formatNumber(light.color[c] * light.intensity) +
                     " is past the 32-bit float range (" + formatNumber(kMaxFloat) + ")");
  return light;
}

std::vector<LightSpec> readLights(const Json& value, const std::string& path) {
  if (!value.is_array() || value.empty())
    fail(path, "must be a non-empty array of lights (omit it to use the scene's lights), got " +
                   describeValue(value));
  std::vector<LightSpec> lights;
  for (std::size_t i = 0; i < value.size(); ++i)
    lights.push_back(readLight(value[i], item(path, i)));
  return lights;
}

// ---- Camera ----

double fieldOfView(const Json& value, const std::string& path) {
  const double deg = number(value, path);
  if (!(deg >= kMinFieldOfViewDeg && deg < 180.0))
    fail(path, "must be in [" + formatNumber(kMinFieldOfViewDeg) + ", 180) degrees, got " +
                   describeValue(value));
  return deg;
}

std::vector<CameraKey> readCameraKeys(const Json& camera, const std::string& path) {
  const Json& keys = keyArray(camera, path);
  std::vector<CameraKey> result;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string keyPath = item(child(path, "keys"), i);
    requireObject(keys[i], keyPath, "a camera key");
    rejectUnknown(keys[i], keyPath, {"frame", "eye", "target", "up", "yfov_deg"}, "a camera key");
    CameraKey key;
    key.frame = keyFrame(keys[i], keyPath, result.empty() ? nullptr : &result.back().frame);
    if (const Json* v = field(keys[i], "eye")) key.eye = point(*v, child(keyPath, "eye"));
    if (const Json* v = field(keys[i], "target")) key.target = point(*v, child(keyPath, "target"));
    if (const Json* v = field(keys[i], "up")) key.up = nonZero(*v, child(keyPath, "up"));
    if (const Json* v = field(keys[i], "yfov_deg"))
      key.yfovDeg = fieldOfView(*v, child(keyPath, "yfov_deg"));
    if (!key.eye && !key.target && !key.up && !key.yfovDeg)
      fail(keyPath, "a camera key must set at least one of eye, target, up, yfov_deg");
    result.push_back(key);
  }
  return result;
}

// The base value of a camera point: given, else the first key's, else an error.
glm::dvec3 cameraPoint(const Json& value, const std::string& path,
                       const std::vector<CameraKey>& keys, std::string_view name,
                       std::optional<glm::dvec3> CameraKey::*member) {
  if (const Json* v = field(value, name)) return point(*v, child(path, name));
  for (const CameraKey& key : keys)
    if (key.*member) return *(key.*member);
  fail(child(path, name), "required field is missing (no key sets it either)");
}

bool keyed(const std::vector<CameraKey>& keys, std::optional<glm::dvec3> CameraKey::*member) {
  return std::any_of(keys.begin(), keys.end(),
                     [&](const CameraKey& k) { return (k.*member).has_value(); });
}

CameraSpec readCamera(const Json& value, const std::string& path) {
  requireObject(value, path, "the camera");
  rejectUnknown(value, path, {"eye", "target", "up", "yfov_deg", "keys"}, "the camera");
  CameraSpec camera;
  if (field(value, "keys")) camera.keys = readCameraKeys(value, path);
  camera.eye = cameraPoint(value, path, camera.keys, "eye", &CameraKey::eye);
  camera.target = cameraPoint(value, path, camera.keys, "target", &CameraKey::target);
  if (const Json* v = field(value, "up")) camera.up = nonZero(*v, child(path, "up"));
  if (const Json* v = field(value, "yfov_deg"))
    camera.yfovDeg = fieldOfView(*v, child(path, "yfov_deg"));
  // A static camera can be checked here; keyed ones are checked per frame at replay.
  if (!keyed(camera.keys, &CameraKey::eye) && !keyed(camera.keys, &CameraKey::target)) {
    const glm::dvec3 view = camera.target - camera.eye;
    if (view == glm::dvec3(0.0)) fail(child(path, "target"), "must differ from eye");
    if (!keyed(camera.keys, &CameraKey::up) &&
        glm::length(glm::cross(unit(view), unit(camera.up))) < kOppositeTolerance)
      fail(child(path, "up"), "must not be parallel to the view direction (target - eye)");
  }
  return camera;
}

// ---- Strokes ----

Sample readSample(const Json& value, const std::string& path) {
  if (value.is_array()) return WorldPoint{point(value, path)};
  if (!value.is_object())
    fail(path,
         "must be [x, y, z], {\"vertex\": i}, {\"triangle\": t, \"barycentric\": [u, v, w]} "
         "or {\"screen\": [u, v]}, got " +
             describeValue(value));
  rejectUnknown(value, path, {"vertex", "triangle", "barycentric", "screen"}, "a sample");
  const bool vertex = field(value, "vertex"), triangle = field(value, "triangle"),
             barycentric = field(value, "barycentric"), screen = field(value, "screen");
  const int kinds = int{vertex} + int{triangle || barycentric} + int{screen};
  if (kinds != 1)
    fail(path, "a sample has exactly one of vertex, triangle (with barycentric) or screen, got " +
                   std::string(kinds == 0 ? "none" : "several"));
  if (vertex)
    return VertexSample{static_cast<std::uint32_t>(
        integer(*field(value, "vertex"), child(path, "vertex"), 0, UINT32_MAX))};
  if (screen) {
    const Json& screenValue = *field(value, "screen");
    const glm::dvec2 uv = vector<2>(screenValue, child(path, "screen"));
    for (std::size_t i = 0; i < 2; ++i) {
      if (!(uv[static_cast<int>(i)] >= 0.0 && uv[static_cast<int>(i)] <= 1.0))
        fail(item(child(path, "screen"), i),
             "must be in [0, 1], got " + describeValue(screenValue[i]));
    }
    return ScreenSample{uv};
  }
  TriangleSample sample;
  sample.triangle = static_cast<std::uint32_t>(
      integer(required(value, path, "triangle"), child(path, "triangle"), 0, UINT32_MAX));
  const std::string baryPath = child(path, "barycentric");
  sample.barycentric = vector<3>(required(value, path, "barycentric"), baryPath);
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(sample.barycentric[static_cast<int>(i)] >= -kBarycentricTolerance))
      fail(item(baryPath, i), "must be >= -" + formatNumber(kBarycentricTolerance) + ", got " +
                                  describeValue((*field(value, "barycentric"))[i]));
  }
  const double sum = sample.barycentric.x + sample.barycentric.y + sample.barycentric.z;
  if (!(std::abs(sum - 1.0) <= kBarycentricTolerance))
    fail(baryPath, "must sum to 1 (within " + formatNumber(kBarycentricTolerance) + "), sums to " +
                       formatNumber(sum));
  return sample;
}

std::vector<Sample> readSamples(const Json& value, const std::string& path) {
  if (!value.is_array() || value.empty())
    fail(path, "must be a non-empty array of samples, got " + describeValue(value));
  std::vector<Sample> samples;
  samples.reserve(value.size());
  for (std::size_t i = 0; i < value.size(); ++i)
    samples.push_back(readSample(value[i], item(path, i)));
  return samples;
}

// ---- Brush fields (the rules of kBrushFields) ----

// "light and dark strokes": the brushes a field applies to.
std::string brushesOf(const BrushField& rule) {
  std::vector<std::string_view> names;
  for (const BrushName& brush : kBrushes)
    if (applies(rule, brush.brush)) names.push_back(brush.name);
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? " and " : ", ";
    text += names[i];
  }
  return text + " strokes";
}

// A number field's range as the messages say it: ">= 0", "in (0, 1]".
std::string rangeText(const BrushField& rule) {
  const std::optional<Bound>& min = rule.min;
  const std::optional<Bound>& max = rule.max;
  if (min && max)
    return std::string("in ") + (min->exclusive ? "(" : "[") + formatNumber(min->value) + ", " +
           formatNumber(max->value) + (max->exclusive ? ")" : "]");
  if (min) return (min->exclusive ? "> " : ">= ") + formatNumber(min->value);
  if (max) return (max->exclusive ? "< " : "<= ") + formatNumber(max->value);
  return "a number";
}

bool inRange(const BrushField& rule, double x) {
  if (rule.min && !(rule.min->exclusive ? x > rule.min->value : x >= rule.min->value)) return false;
  return !rule.max || (rule.max->exclusive ? x < rule.max->value : x <= rule.max->value);
}

// An integer field's bounds, for integer().
std::int64_t lowest(const BrushField& rule) {
  if (!rule.min) return INT_MIN;
  const double lo =
      rule.min->exclusive ? std::floor(rule.min->value) + 1 : std::ceil(rule.min->value);
  return static_cast<std::int64_t>(lo);
}
std::int64_t highest(const BrushField& rule) {
  if (!rule.max) return INT_MAX;
  const double hi =
      rule.max->exclusive ? std::ceil(rule.max->value) - 1 : std::floor(rule.max->value);
  return static_cast<std::int64_t>(hi);
}

// A given field's value checked against its rule (booleans as 0 or 1).
double brushFieldValue(const BrushField& rule, const Json& value, const std::string& path) {
  switch (rule.type) {
    case FieldType::Boolean:
      return boolean(value, path) ? 1.0 : 0.0;
    case FieldType::Integer:
      return static_cast<double>(integer(value, path, lowest(rule), highest(rule)));
    case FieldType::Number:
      break;
  }
  const double x = number(value, path);
  if (!inRange(rule, x)) fail(path, "must be " + rangeText(rule) + ", got " + describeValue(value));
  return x;
}

void rejectInapplicable(const Json& value, const std::string& path, Brush brush) {
  for (const BrushField& rule : kBrushFields) {
    if (!applies(rule, brush) && field(value, rule.name))
      fail(child(path, rule.name), "does not apply to " + withArticle(describe(brush)) +
                                       " stroke (only to " + brushesOf(rule) + ")");
  }
}

// Where a Stroke keeps each field; `value` is the given or default value,
// none for a refine left to the log.
void storeBrushField(Stroke& stroke, BrushFieldId id, std::optional<double> value) {
  switch (id) {
    case BrushFieldId::Band:
      stroke.band = *value;
      return;
    case BrushFieldId::Refine:
      if (value) stroke.refine = *value != 0.0;
      return;
    case BrushFieldId::Magnitude:
      stroke.magnitude = *value;
      return;
    case BrushFieldId::Strength:
      stroke.strength = *value;
      return;
    case BrushFieldId::Iterations:
      stroke.iterations = static_cast<int>(*value);
      return;
  }
}

// The fields of kBrushFields that apply to the stroke's brush (after radius,
// which band defaults to).
void readBrushFields(const Json& value, const std::string& path, Stroke& stroke) {
  for (const BrushField& rule : kBrushFields) {
    if (!applies(rule, stroke.brush)) continue;
    std::optional<double> x;
    if (const Json* v = field(value, rule.name)) {
      x = brushFieldValue(rule, *v, child(path, rule.name));
    } else {
      switch (rule.fallback) {
        case FieldDefault::Required:
          fail(child(path, rule.name), "required field is missing");
        case FieldDefault::Constant:
          x = rule.constant;
          break;
        case FieldDefault::Radius:
          x = stroke.radius;
          break;
        case FieldDefault::LogRefine:
          break;  // refines() reads the log's
      }
    }
    storeBrushField(stroke, rule.id, x);
  }
}

// The brush names of kBrushes, for enumeration().
constexpr auto kBrushSpellings = [] {
  std::array<std::pair<std::string_view, Brush>, kBrushCount> names{};
  for (std::size_t i = 0; i < kBrushCount; ++i) names[i] = {kBrushes[i].name, kBrushes[i].brush};
  return names;
}();

ExpressionRef readExpressionRef(const Json& value, const std::string& path) {
  if (value.is_string()) return nonEmptyString(value, path);
  if (value.is_number()) return intIn(value, path, 0, INT_MAX);
  fail(path,
       "must be a morph target name (string) or index (integer), got " + describeValue(value));
}

// "key" and "expression" (docs/stroke-log.md, "Keys beyond time").
void readKey(const Json& value, const std::string& path, Stroke& stroke) {
  if (const Json* v = field(value, "key"))
    stroke.key = enumeration<KeyKind>(
        *v, child(path, "key"),
        {{"time", KeyKind::Time}, {"light", KeyKind::Light}, {"expression", KeyKind::Expression}});
  const Json* expression = field(value, "expression");
  if (stroke.key == KeyKind::Expression) {
    if (!expression)
      fail(child(path, "expression"),
           "required field is missing (an expression key names the morph target, by name or "
           "index)");
    stroke.expression = readExpressionRef(*expression, child(path, "expression"));
  } else if (expression) {
    fail(child(path, "expression"),
         "applies only to a stroke with \"key\": \"expression\" (this stroke's key is \"" +
             describe(stroke.key) + "\")");
  }
}

Stroke readStroke(const Json& value, const std::string& path) {
  requireObject(value, path, "a stroke");
  rejectUnknown(value, path,
                {"frame", "brush", "channel", "light", "target", "radius", "band", "magnitude",
                 "strength", "iterations", "refine", "key", "expression", "samples"},
                "a stroke");
  Stroke stroke;
  stroke.brush =
      enumeration<Brush>(required(value, path, "brush"), child(path, "brush"), kBrushSpellings);
  rejectInapplicable(value, path, stroke.brush);
  stroke.frame = intIn(required(value, path, "frame"), child(path, "frame"), 0, kMaxFrame);
  if (const Json* v = field(value, "channel"))
    stroke.channel =
        enumeration<Channel>(*v, child(path, "channel"),
                             {{"diffuse", Channel::Diffuse}, {"specular", Channel::Specular}});
  if (const Json* v = field(value, "light"))
    stroke.light = intIn(*v, child(path, "light"), 0, INT_MAX);
  if (const Json* v = field(value, "target"))
    stroke.target = nonEmptyString(*v, child(path, "target"));
  stroke.radius = positive(required(value, path, "radius"), child(path, "radius"));
  readBrushFields(value, path, stroke);
  readKey(value, path, stroke);
  stroke.samples = readSamples(required(value, path, "samples"), child(path, "samples"));
  return stroke;
}

// ---- Expression weight tracks ----

ExpressionTrack readExpressionTrack(const Json& value, const std::string& path) {
  requireObject(value, path, "an expression track");
  rejectUnknown(value, path, {"expression", "keys"}, "an expression track");
  ExpressionTrack track;
  track.expression =
      readExpressionRef(required(value, path, "expression"), child(path, "expression"));
  if (!field(value, "keys")) fail(child(path, "keys"), "required field is missing");
  const Json& keys = keyArray(value, path);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string keyPath = item(child(path, "keys"), i);
    requireObject(keys[i], keyPath, "a weight key");
    rejectUnknown(keys[i], keyPath, {"frame", "weight"}, "a weight key");
    WeightKey key;
    key.frame = keyFrame(keys[i], keyPath, track.keys.empty() ? nullptr : &track.keys.back().frame);
    key.weight = number(required(keys[i], keyPath, "weight"), child(keyPath, "weight"));
    track.keys.push_back(key);
  }
  return track;
}

std::vector<ExpressionTrack> readExpressionTracks(const Json& value, const std::string& path) {
  if (!value.is_array())
    fail(path, "must be an array of expression tracks, got " + describeValue(value));
  std::vector<ExpressionTrack> tracks;
  for (std::size_t i = 0; i < value.size(); ++i) {
    ExpressionTrack track = readExpressionTrack(value[i], item(path, i));
    for (std::size_t j = 0; j < tracks.size(); ++j)
      if (tracks[j].expression == track.expression)
        fail(child(item(path, i), "expression"), "morph target " + describe(track.expression) +
                                                     " already has a track (" + item(path, j) +
                                                     ")");
    tracks.push_back(std::move(track));
  }
  return tracks;
}

// ---- Top level ----

void readVersion(const Json& root) {
  const Json* version = field(root, "locshade");
  if (!version) fail("locshade", "required field is missing (the format version, 1)");
  if (!version->is_number() || version->get<double>() != 1.0)
    fail("locshade", "unsupported format version " + describeValue(*version) +
                         " (this reader handles version 1)");
}

Shading readShading(const Json& value, const std::string& path) {
  requireObject(value, path, "the shading");
  rejectUnknown(value, path, {"threshold", "specular_threshold", "shininess", "tone"},
                "the shading");
  Shading shading;
  if (const Json* v = field(value, "threshold"))
    shading.threshold = number(*v, child(path, "threshold"));
  if (const Json* v = field(value, "specular_threshold"))
    shading.specularThreshold = number(*v, child(path, "specular_threshold"));
  if (const Json* v = field(value, "shininess"))
    shading.shininess = positive(*v, child(path, "shininess"));
  if (!(shading.shininess <= kMaxShininess))
    fail(child(path, "shininess"), "must be in (0, " + formatNumber(kMaxShininess) + "], got " +
                                       formatNumber(shading.shininess));
  if (const Json* v = field(value, "tone"))
    shading.tone = enumeration<Tone>(*v, child(path, "tone"),
                                     {{"toon", Tone::Toon}, {"continuous", Tone::Continuous}});
  return shading;
}

AnimationRef readAnimation(const Json& value) {
  if (value.is_string()) return nonEmptyString(value, "animation");
  if (value.is_number()) return intIn(value, "animation", 0, INT_MAX);
  fail("animation",
       "must be an animation name (string) or index (integer), got " + describeValue(value));
}

// What a file that is not a stroke log looks like, said before the JSON
// parser reports a confusing token (a scene passed as the log, say).
void rejectOtherFormats(std::string_view text) {
  const std::size_t start = text.find_first_not_of(" \t\r\n");
  if (start == std::string_view::npos)
    fail("", "invalid JSON: the file is empty (expected a stroke log, a JSON object)");
  if (text.substr(0, 4) == "glTF")
    fail("",
         "expected a stroke log (JSON text), found a binary glTF scene (it starts with the "
         "GLB magic 'glTF')");
  const char first = text[start];
  if (first == '{' || first == '[' || first == '"' || first == '-' ||
      (first >= '0' && first <= '9') || first == 't' || first == 'f' || first == 'n')
    return;  // JSON-shaped: the parser says what is wrong
  const auto byte = static_cast<unsigned char>(first);
  const bool printable = byte >= 0x20 && byte < 0x7f;
  char shown[64];
  if (printable)
    std::snprintf(shown, sizeof shown, "text starting with '%c'", first);
  else
    std::snprintf(shown, sizeof shown, "binary data (first byte 0x%02x)", byte);
  fail("", std::string("expected a stroke log (a JSON object starting with '{'), found ") + shown);
}

StrokeLog readLog(const Json& root) {
  if (!root.is_object()) fail("", "a stroke log must be a JSON object, got " + describeValue(root));
  if (!field(root, "locshade") && field(root, "asset"))
    fail("",
         "expected a stroke log, found a glTF scene (it has \"asset\" and no \"locshade\" "
         "field)");
  readVersion(root);
  rejectUnknown(root, "",
                {"locshade", "fps", "animation", "units", "shading", "lights", "camera", "refine",
                 "expressions", "strokes"},
                "a stroke log");
  StrokeLog log;
  if (const Json* v = field(root, "fps")) log.fps = positive(*v, "fps");
  if (const Json* v = field(root, "animation")) log.animation = readAnimation(*v);
  if (const Json* v = field(root, "units"))
    log.units =
        enumeration<Units>(*v, "units", {{"world", Units::World}, {"diagonal", Units::Diagonal}});
  if (const Json* v = field(root, "shading")) log.shading = readShading(*v, "shading");
  if (const Json* v = field(root, "lights")) log.lights = readLights(*v, "lights");
  if (const Json* v = field(root, "camera")) log.camera = readCamera(*v, "camera");
  if (const Json* v = field(root, "refine")) log.refine = boolean(*v, "refine");
  if (const Json* v = field(root, "expressions"))
    log.expressions = readExpressionTracks(*v, "expressions");
  const Json& strokes = required(root, "", "strokes");
  if (!strokes.is_array())
    fail("strokes", "must be an array of strokes, got " + describeValue(strokes));
  log.strokes.reserve(strokes.size());
  for (std::size_t i = 0; i < strokes.size(); ++i)
    log.strokes.push_back(readStroke(strokes[i], item("strokes", i)));
  return log;
}

// ---- Interpolation along key tracks ----

// Index i and weight t such that frame lies between frames[i] and frames[i+1]
// (t in [0, 1]), holding before the first and after the last.
template <typename Key>
std::pair<std::size_t, double> bracket(const std::vector<const Key*>& keys, double frame) {
  if (frame <= keys.front()->frame) return {0, 0.0};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    const double a = keys[i]->frame, b = keys[i + 1]->frame;
    if (frame < b) return {i, (frame - a) / (b - a)};
  }
  return {keys.size() - 1, 0.0};
}

template <typename T>
T trackValue(const std::vector<CameraKey>& keys, std::optional<T> CameraKey::*member, T base,
             double frame) {
  std::vector<const CameraKey*> track;
  for (const CameraKey& key : keys)
    if (key.*member) track.push_back(&key);
  if (track.empty()) return base;
  const auto [i, t] = bracket(track, frame);
  const T a = *(track[i]->*member);
  if (t == 0.0) return a;
  return a + (*(track[i + 1]->*member) - a) * t;
}

}  // namespace

std::string describe(Units units) {
  return units == Units::World ? "world" : "diagonal";
}
std::string describe(Tone tone) {
  return tone == Tone::Toon ? "toon" : "continuous";
}
std::string describe(KeyKind key) {
  switch (key) {
    case KeyKind::Time:
      return "time";
    case KeyKind::Light:
      return "light";
    case KeyKind::Expression:
      return "expression";
  }
  return "?";
}

std::string describe(const ExpressionRef& expression) {
  if (const int* index = std::get_if<int>(&expression)) return std::to_string(*index);
  return quote(std::get<std::string>(expression));
}

double weightAt(const ExpressionTrack& track, double frame) {
  std::vector<const WeightKey*> keys;
  for (const WeightKey& key : track.keys) keys.push_back(&key);
  const auto [i, t] = bracket(keys, frame);
  const double a = keys[i]->weight;
  if (t == 0.0) return a;
  return a + (keys[i + 1]->weight - a) * t;
}

std::string describe(Channel channel) {
  return channel == Channel::Diffuse ? "diffuse" : "specular";
}
std::string describe(LightSpec::Type type) {
  return type == LightSpec::Type::Directional ? "directional" : "point";
}

glm::dvec3 lightValueAt(const LightSpec& light, double frame) {
  const bool directional = light.type == LightSpec::Type::Directional;
  if (light.keys.empty()) return directional ? unit(light.value) : light.value;
  std::vector<const LightKey*> track;
  for (const LightKey& key : light.keys) track.push_back(&key);
  const auto [i, t] = bracket(track, frame);
  const glm::dvec3 a = track[i]->value;
  const glm::dvec3 b = t == 0.0 ? a : track[i + 1]->value;
  // Directions: unit keys, interpolated, normalised (key lengths carry no meaning).
  if (directional) return unit(unit(a) + (unit(b) - unit(a)) * t);
  return a + (b - a) * t;
}

CameraPose cameraAt(const CameraSpec& camera, double frame) {
  CameraPose pose;
  pose.eye = trackValue(camera.keys, &CameraKey::eye, camera.eye, frame);
  pose.target = trackValue(camera.keys, &CameraKey::target, camera.target, frame);
  pose.up = trackValue(camera.keys, &CameraKey::up, camera.up, frame);
  pose.yfovDeg = trackValue(camera.keys, &CameraKey::yfovDeg, camera.yfovDeg, frame);
  return pose;
}

StrokeLog parseStrokeLog(std::string_view json, std::string_view sourceName) {
  const std::string prefix = sourceName.empty() ? "" : std::string(sourceName) + ": ";
  if (json.size() > kMaxStrokeLogBytes)
    throw Error(prefix + "a stroke log may be at most " + std::to_string(kMaxStrokeLogBytes) +
                " bytes, got " + std::to_string(json.size()));
  try {
    rejectOtherFormats(json);
    return readLog(readStrictJson(json, JsonShape::Log, prefix, "", kMaxNestingDepth));
  } catch (const FieldError& e) {
    throw Error(escapeControls(prefix + (e.path.empty() ? "" : e.path + ": ") + e.message));
  } catch (const Json::exception& e) {
    // Not expected (every access is checked first), but keep the one error type.
    throw Error(prefix + "invalid stroke log: " + e.what());
  }
}

Stroke parseStroke(std::string_view json, std::size_t index, std::string_view sourceName) {
  const std::string prefix = sourceName.empty() ? "" : std::string(sourceName) + ": ";
  const std::string path = item("strokes", index);
  if (json.size() > kMaxStrokeLogBytes)
    throw Error(prefix + path + ": a stroke may be at most " + std::to_string(kMaxStrokeLogBytes) +
                " bytes, got " + std::to_string(json.size()));
  try {
    // The reader's paths start at the stroke: under strokes[index].
    return readStroke(readStrictJson(json, JsonShape::Stroke, prefix, path, kMaxNestingDepth),
                      path);
  } catch (const FieldError& e) {
    throw Error(escapeControls(prefix + (e.path.empty() ? "" : e.path + ": ") + e.message));
  } catch (const Json::exception& e) {
    throw Error(prefix + "invalid stroke: " + e.what());
  }
}

StrokeLog loadStrokeLog(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found)
    throw Error(name + ": cannot read the stroke log: no such file", Error::Kind::Runtime);
  if (ec) throw Error(name + ": cannot read the stroke log: " + ec.message(), Error::Kind::Runtime);
  if (!std::filesystem::is_regular_file(status))
    throw Error(name + ": the stroke log is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(name + ": cannot open the stroke log", Error::Kind::Runtime);
  // Read in chunks and stop past the cap, whatever the size said.
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxStrokeLogBytes)
      throw Error(name + ": the stroke log is larger than " + std::to_string(kMaxStrokeLogBytes) +
                  " bytes (256 MiB), the cap");
  }
  if (in.bad()) throw Error(name + ": reading the stroke log failed", Error::Kind::Runtime);
  return parseStrokeLog(text, name);
}

}  // namespace locshade::edit
