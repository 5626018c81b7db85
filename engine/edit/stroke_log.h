#pragma once
// The stroke log (docs/stroke-log.md, format version 1): a JSON file
// recording every edit an artist made, in order. This module parses it into
// plain typed data and checks everything the format fixes without looking at
// the scene. Checks that need the scene (light index < light count, vertex and
// triangle indices in range, frames against the animation's length, screen
// rays that hit nothing, target names) belong to the replay, not here.
//
// Every problem is a locshade::Error (Kind::InvalidInput unless the file
// cannot be read) whose message starts with the source name and names the
// field path and the value, e.g.
//   "strokes.json: strokes[3].radius: must be > 0, got -0.1"
//
// Choices this reader makes where the spec leaves room (all refused inputs
// give an Error; nothing is ignored or clamped):
// - JSON: RFC 8259 strictly (no comments, no trailing commas, one value).
//   A duplicated key in any object is an error. Nesting deeper than
//   kMaxNestingDepth containers is an error (the log needs 5).
// - Numbers: a literal too large for a double (1e400) is an error naming the
//   field; a nonzero literal that rounds to 0 (1e-400) is an error too, as an
//   underflow (it would not replay as written). Subnormal results are kept.
// - Integers follow JSON Schema: any number with no fractional part counts
//   (48, 48.0 and 4.8e1 are all 48); 1.5 is "must be an integer".
// - Resource caps: kMaxStrokeLogBytes per file, kMaxStrokes strokes,
//   kMaxSamplesPerStroke samples per stroke, kMaxSamples samples in all,
//   kMaxSmoothIterations passes per smoothing stroke (brush_fields.h, with
//   every rule of the brush-specific fields), kMaxObjectFields
//   fields per JSON object and kMaxJsonValues JSON values in all (which
//   bounds memory whatever the file holds).
// - Barycentric coordinates: each finite and >= -kBarycentricTolerance, and
//   their sum within kBarycentricTolerance of 1; stored as written.
// - "lights", when given, holds at least one light (omit it to use the
//   scene's lights). "target" and an "animation" name are non-empty strings.
//
// Keys (lights and camera). A key track is a list of {frame, value} with
// integer frames >= 0, strictly increasing. At frame f the value is
// interpolated linearly between the two keys around f and held before the
// first and after the last key (light directions are normalised after
// interpolation); see lightValueAt and cameraAt. When a light has keys its
// "direction"/"position" field may be omitted (the value then comes from the
// keys at every frame); when both are given the keys win at every frame. Camera
// keys set any subset of eye, target, up, yfov_deg (at least one): each field
// has its own track made of the keys that set it; a field no key sets is
// constant at the camera's base value. "eye" and "target" are required unless
// some key sets them. An omitted base value is filled with the first key's
// value, so code that ignores keys still gets a sensible pose.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <glm/glm.hpp>

#include "edit/brush_fields.h"

namespace locshade::edit {

inline constexpr std::uintmax_t kMaxStrokeLogBytes = std::uintmax_t{256} << 20;  // 256 MiB
inline constexpr int kMaxNestingDepth = 64;
// A log at the cap replays in minutes, not hours: a stroke takes about 2 to
// 15 ms here, so 100,000 of them take 3 to 25 min (the replay announces a
// long log and shows its progress: replay::kAnnounceStrokes). A painting
// session makes hundreds.
inline constexpr std::size_t kMaxStrokes = 100'000;
inline constexpr std::size_t kMaxSamplesPerStroke = 100'000;
inline constexpr std::size_t kMaxSamples = 1'000'000;  // over all strokes
inline constexpr std::size_t kMaxObjectFields = 256;
inline constexpr std::size_t kMaxJsonValues = std::size_t{1} << 25;
inline constexpr double kBarycentricTolerance = 1e-6;
// The largest frame a log may name (strokes, light, camera and expression
// keys) and a shot may have: 10 million frames, about 4.8 days at 24 fps,
// beyond any shot, and far enough below INT_MAX that frame + 1, frame counts
// and frame * step never overflow. locshade-replay --frames has the same cap.
inline constexpr int kMaxFrame = 10'000'000;
// Every number of a log is within the 32-bit float range (the GPU's: 1e39
// would be +inf there, and a magnitude of 1e39 exported +inf offsets), a
// light's colour times its intensity too.
inline constexpr float kMaxFloat = 3.40282347e+38f;
// Every component of a point or direction (camera eye, target and up, light
// directions and positions and their keys, world samples) is within
// +-kMaxCoordinate: differences and squared lengths of such points stay
// within the float range (1e18 scene units is 100 light years in metres).
inline constexpr double kMaxCoordinate = 1e18;
// The narrowest vertical field of view (yfov_deg): 3.6 arc seconds, narrower
// than any lens; 1 / tan(yfov / 2) stays far inside the float range.
inline constexpr double kMinFieldOfViewDeg = 1e-3;
// The largest Blinn exponent: pow(H·N, s) stays finite even when H·N rounds
// a float ulp above 1 ((1 + 1.2e-7)^1e6 = 1.13), far past any highlight
// (32 is the default; 1e4 is a pinpoint).
inline constexpr double kMaxShininess = 1e6;

enum class Units { World, Diagonal };  // lengths in scene units, or fractions of the diagonal
enum class Tone { Toon, Continuous };
enum class Channel { Diffuse, Specular };  // L·N or Blinn's H·N
// What a stroke's edit is keyed to (docs/stroke-log.md "Keys beyond time"): the clock (the paper's
// keyframes), the direction of the stroke's light at its frame, or a morph target of the painted
// mesh (a delta added with that target's weight).
enum class KeyKind { Time, Light, Expression };

// The JSON spelling of each enumerator ("specular", ...), for messages;
// describe(Brush) is in brush_fields.h.
std::string describe(Units units);
std::string describe(Tone tone);
std::string describe(Channel channel);
std::string describe(KeyKind key);

struct Shading {
  double threshold = 0.5;          // d0 of eq. 1 (finite)
  double specularThreshold = 0.9;  // applies to H·N + o (finite)
  double shininess = 32.0;         // Blinn exponent, in (0, kMaxShininess]
  Tone tone = Tone::Toon;
  bool operator==(const Shading&) const = default;
};

// A glTF animation chosen by name or by index (>= 0).
using AnimationRef = std::variant<std::string, int>;
// A morph target chosen by name (the mesh's extras.targetNames) or index (>= 0).
using ExpressionRef = std::variant<std::string, int>;
std::string describe(const ExpressionRef& expression);  // "\"Angry\"" or "2"

// A log-level morph weight track: the weight of every morph target that
// `expression` names (on every mesh that has one), overriding the animation's
// and the mesh's weights, interpolated linearly between keys and held outside.
struct WeightKey {
  int frame = 0;        // 0 .. kMaxFrame, strictly increasing
  double weight = 0.0;  // finite
  bool operator==(const WeightKey&) const = default;
};
struct ExpressionTrack {
  ExpressionRef expression;
  std::vector<WeightKey> keys;  // at least one
  bool operator==(const ExpressionTrack&) const = default;
};
// The track's weight at `frame`.
double weightAt(const ExpressionTrack& track, double frame);

struct LightKey {
  int frame = 0;     // 0 .. kMaxFrame, strictly increasing within a light
  glm::dvec3 value;  // the light's direction or position (as LightSpec::value)
  bool operator==(const LightKey&) const = default;
};

struct LightSpec {
  enum class Type { Directional, Point };
  Type type = Type::Directional;
  // Directional: the direction the light travels (non-zero, not normalised
  // here). Point: its position. World units whatever the log's units.
  glm::dvec3 value{0.0, 0.0, -1.0};
  glm::dvec3 color{1.0};       // linear RGB, each finite >= 0
  double intensity = 1.0;      // finite >= 0
  std::vector<LightKey> keys;  // empty: value at every frame
  bool operator==(const LightSpec&) const = default;
};
std::string describe(LightSpec::Type type);

struct CameraKey {
  int frame = 0;  // 0 .. kMaxFrame, strictly increasing within a camera
  std::optional<glm::dvec3> eye, target, up;
  std::optional<double> yfovDeg;
  bool operator==(const CameraKey&) const = default;
};

struct CameraSpec {
  glm::dvec3 eye{0.0};
  glm::dvec3 target{0.0, 0.0, -1.0};
  glm::dvec3 up{0.0, 1.0, 0.0};  // non-zero
  double yfovDeg = 35.0;         // vertical field of view in degrees, [kMinFieldOfViewDeg, 180)
  std::vector<CameraKey> keys;
  bool operator==(const CameraSpec&) const = default;
};

// One camera, resolved at a frame.
struct CameraPose {
  glm::dvec3 eye, target, up;
  double yfovDeg;
};

// The light's direction (normalised) or position at a frame (fractional
// frames allowed), following the key semantics above.
glm::dvec3 lightValueAt(const LightSpec& light, double frame);
// The camera at a frame, each field from its own key track or its base value.
CameraPose cameraAt(const CameraSpec& camera, double frame);

// Centreline samples (spec "A sample is one of").
struct WorldPoint {
  glm::dvec3 position;  // world space at the stroke's frame
  bool operator==(const WorldPoint&) const = default;
};
struct VertexSample {
  std::uint32_t vertex;  // glTF vertex index of the target primitive
  bool operator==(const VertexSample&) const = default;
};
struct TriangleSample {
  std::uint32_t triangle;  // triangle index of the target primitive
  glm::dvec3 barycentric;  // sums to 1 within kBarycentricTolerance
  bool operator==(const TriangleSample&) const = default;
};
struct ScreenSample {
  glm::dvec2 uv;  // each in [0, 1], from the image's top-left corner
  bool operator==(const ScreenSample&) const = default;
};
using Sample = std::variant<WorldPoint, VertexSample, TriangleSample, ScreenSample>;

struct Stroke {
  int frame = 0;  // 0 .. kMaxFrame
  Brush brush = Brush::Light;
  Channel channel = Channel::Diffuse;
  int light = 0;                      // >= 0 (range checked against the scene later)
  std::optional<std::string> target;  // node or mesh name; none: the surface under the samples
  double radius = 0.0;                // > 0, in the log's units
  // The brush-specific fields, with the ranges and defaults of kBrushFields.
  // Boundary brushes: width of D − C, >= 0, default radius. 0 for the others.
  double band = 0.0;
  std::optional<double> magnitude;  // set exactly for intensity strokes (required there)
  // Smoothing only: in (0, 1].
  double strength = brushField(BrushFieldId::Strength).constant;
  // Smoothing only: 1 .. kMaxSmoothIterations.
  int iterations = static_cast<int>(brushField(BrushFieldId::Iterations).constant);
  std::optional<bool> refine;  // boundary only: overrides StrokeLog::refine
  KeyKind key = KeyKind::Time;
  std::optional<ExpressionRef> expression;  // set exactly when key is Expression
  std::vector<Sample> samples;              // 1 .. kMaxSamplesPerStroke, in painting order
  bool operator==(const Stroke&) const = default;
};

struct StrokeLog {
  int version = 1;                        // the "locshade" field; always 1 once parsed
  double fps = 24.0;                      // > 0, finite
  std::optional<AnimationRef> animation;  // none: the first animation, or none
  Units units = Units::World;
  Shading shading;
  std::optional<std::vector<LightSpec>> lights;  // none: the scene's lights, else a default
  std::optional<CameraSpec> camera;              // none: glTF camera 0, else framed
  bool refine = true;
  // Morph weight overrides (distinct expressions); empty: the animation's.
  std::vector<ExpressionTrack> expressions;
  std::vector<Stroke> strokes;  // in log order, may be empty
  bool operator==(const StrokeLog&) const = default;
};

// Whether a boundary stroke is refined: its own "refine", else the log's.
inline bool refines(const StrokeLog& log, const Stroke& stroke) {
  return stroke.refine.value_or(log.refine);
}

// Parses and checks a stroke log held in memory. sourceName (usually the
// file name) prefixes every error message; empty: no prefix.
StrokeLog parseStrokeLog(std::string_view json, std::string_view sourceName);
// Parses one stroke (a JSON object) by the rules and caps a log's stroke
// `index` is read with, e.g. a stroke sent to the painter; errors name
// "strokes[index].field", after sourceName (empty: no prefix). Checks that
// need the log (the light's range, the target) come later, as for a log.
Stroke parseStroke(std::string_view json, std::size_t index, std::string_view sourceName);
// Reads a stroke log file (a regular file of at most kMaxStrokeLogBytes) and
// parses it; messages start with the path as given.
StrokeLog loadStrokeLog(const std::filesystem::path& path);

// The log as version-1 JSON text (2-space indented, fields in the spec's
// order) that parseStrokeLog reads back to an equal StrokeLog: numbers are
// written with the shortest text that reads back to the same double, every
// default the parser fills in (band, a light's or camera's base value) is
// written out, and fields that do not apply to a brush are left out. The log
// must be one the parser could have produced (each field in its range).
std::string writeStrokeLog(const StrokeLog& log);

}  // namespace locshade::edit
