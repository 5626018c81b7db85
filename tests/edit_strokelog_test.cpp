// The stroke-log parser against docs/stroke-log.md: the spec's example
// parses to the expected typed values, and every broken log is refused with a
// message naming the file, the stroke and the field.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "edit/stroke_log.h"
#include "error.h"
#include "testing/assets.h"
#include "testing/errors.h"

namespace locshade::edit {
namespace {

constexpr const char* kSpecExample = R"({
  "locshade": 1,
  "fps": 24,
  "animation": 0,
  "units": "diagonal",
  "shading": {"threshold": 0.5},
  "strokes": [
    {"frame": 0, "brush": "dark", "radius": 0.02, "band": 0.03,
     "samples": [{"screen": [0.46, 0.38]}, {"screen": [0.50, 0.39]}]},
    {"frame": 24, "brush": "intensity", "magnitude": -0.3, "radius": 0.03,
     "samples": [[0.10, 1.62, 0.08]]},
    {"frame": 24, "brush": "smooth", "radius": 0.05, "iterations": 3,
     "samples": [{"vertex": 1203}, {"vertex": 1250}]}
  ]
})";

StrokeLog parse(const std::string& json) {
  return parseStrokeLog(json, "t.json");
}

// The message of the Error parsing json throws, or "<no error>".
std::string errorOf(const std::string& json) {
  return testing::errorMessage([&] { parse(json); }, Error::Kind::InvalidInput);
}

// A log holding the given strokes (JSON text of the array's elements).
std::string withStrokes(const std::string& strokes) {
  return R"({"locshade": 1, "strokes": [)" + strokes + "]}";
}

// A log with one stroke: brush, radius and one sample, then extra fields.
std::string oneStroke(const std::string& brush, const std::string& extra) {
  return withStrokes(R"({"frame": 0, "brush": ")" + brush + R"(", "radius": 0.1, )" + extra +
                     (extra.empty() ? "" : ", ") + R"("samples": [[0, 0, 0]]})");
}

#define EXPECT_ERROR(json, substring)                                         \
  do {                                                                        \
    const std::string message_ = errorOf(json);                               \
    EXPECT_NE(message_.find(substring), std::string::npos)                    \
        << "message: " << message_ << "\nexpected to contain: " << substring; \
  } while (0)

TEST(StrokeLog, specExampleParsesWithDefaults) {
  const StrokeLog log = parse(kSpecExample);
  EXPECT_EQ(log.version, 1);
  EXPECT_EQ(log.fps, 24.0);
  ASSERT_TRUE(log.animation.has_value());
  EXPECT_EQ(std::get<int>(*log.animation), 0);
  EXPECT_EQ(log.units, Units::Diagonal);
  EXPECT_EQ(log.shading.threshold, 0.5);
  EXPECT_EQ(log.shading.specularThreshold, 0.9);
  EXPECT_EQ(log.shading.shininess, 32.0);
  EXPECT_EQ(log.shading.tone, Tone::Toon);
  EXPECT_FALSE(log.lights.has_value());
  EXPECT_FALSE(log.camera.has_value());
  EXPECT_TRUE(log.refine);
  ASSERT_EQ(log.strokes.size(), 3u);

  const Stroke& dark = log.strokes[0];
  EXPECT_EQ(dark.frame, 0);
  EXPECT_EQ(dark.brush, Brush::Dark);
  EXPECT_EQ(dark.channel, Channel::Diffuse);
  EXPECT_EQ(dark.light, 0);
  EXPECT_FALSE(dark.target.has_value());
  EXPECT_EQ(dark.radius, 0.02);
  EXPECT_EQ(dark.band, 0.03);
  EXPECT_FALSE(dark.magnitude.has_value());
  EXPECT_FALSE(dark.refine.has_value());
  EXPECT_TRUE(refines(log, dark));
  ASSERT_EQ(dark.samples.size(), 2u);
  ASSERT_TRUE(std::holds_alternative<ScreenSample>(dark.samples[1]));
  EXPECT_EQ(std::get<ScreenSample>(dark.samples[1]).uv, glm::dvec2(0.50, 0.39));

  const Stroke& intensity = log.strokes[1];
  EXPECT_EQ(intensity.frame, 24);
  EXPECT_EQ(intensity.brush, Brush::Intensity);
  ASSERT_TRUE(intensity.magnitude.has_value());
  EXPECT_EQ(*intensity.magnitude, -0.3);
  EXPECT_EQ(intensity.radius, 0.03);
  ASSERT_EQ(intensity.samples.size(), 1u);
  ASSERT_TRUE(std::holds_alternative<WorldPoint>(intensity.samples[0]));
  EXPECT_EQ(std::get<WorldPoint>(intensity.samples[0]).position, glm::dvec3(0.10, 1.62, 0.08));

  const Stroke& smooth = log.strokes[2];
  EXPECT_EQ(smooth.brush, Brush::Smooth);
  EXPECT_EQ(smooth.radius, 0.05);
  EXPECT_EQ(smooth.iterations, 3);
  EXPECT_EQ(smooth.strength, 0.5);  // default
  ASSERT_EQ(smooth.samples.size(), 2u);
  EXPECT_EQ(std::get<VertexSample>(smooth.samples[0]).vertex, 1203u);
  EXPECT_EQ(std::get<VertexSample>(smooth.samples[1]).vertex, 1250u);
}

TEST(StrokeLog, minimalLogTakesEveryDefault) {
  const StrokeLog log = parse(R"({"locshade": 1, "strokes": []})");
  EXPECT_EQ(log.fps, 24.0);
  EXPECT_FALSE(log.animation.has_value());
  EXPECT_EQ(log.units, Units::World);
  EXPECT_EQ(log.shading.threshold, 0.5);
  EXPECT_TRUE(log.refine);
  EXPECT_TRUE(log.strokes.empty());
}

TEST(StrokeLog, boundaryBandDefaultsToRadius) {
  const StrokeLog log = parse(oneStroke("light", R"("refine": false)"));
  EXPECT_EQ(log.strokes[0].band, 0.1);
  EXPECT_EQ(log.strokes[0].refine, false);
  EXPECT_FALSE(refines(log, log.strokes[0]));
}

TEST(StrokeLog, everyTopLevelFieldParses) {
  const StrokeLog log = parse(R"({
    "locshade": 1, "fps": 30, "animation": "Walk", "units": "world", "refine": false,
    "shading": {"threshold": 0.4, "specular_threshold": 0.95, "shininess": 64, "tone": "continuous"},
    "lights": [{"type": "directional", "direction": [0, -1, 0], "color": [1, 0.5, 0.25],
                "intensity": 2},
               {"type": "point", "position": [1, 2, 3]}],
    "camera": {"eye": [0, 1, 5], "target": [0, 1, 0], "yfov_deg": 40},
    "strokes": [{"frame": 3, "brush": "smooth", "channel": "specular", "light": 1,
                 "target": "Body", "radius": 0.2, "strength": 1,
                 "samples": [{"triangle": 7, "barycentric": [0.2, 0.3, 0.5]}]}]})");
  EXPECT_EQ(log.fps, 30.0);
  EXPECT_EQ(std::get<std::string>(*log.animation), "Walk");
  EXPECT_FALSE(log.refine);
  EXPECT_EQ(log.shading.specularThreshold, 0.95);
  EXPECT_EQ(log.shading.shininess, 64.0);
  EXPECT_EQ(log.shading.tone, Tone::Continuous);
  ASSERT_EQ(log.lights->size(), 2u);
  EXPECT_EQ((*log.lights)[0].type, LightSpec::Type::Directional);
  EXPECT_EQ((*log.lights)[0].value, glm::dvec3(0, -1, 0));
  EXPECT_EQ((*log.lights)[0].color, glm::dvec3(1, 0.5, 0.25));
  EXPECT_EQ((*log.lights)[0].intensity, 2.0);
  EXPECT_EQ((*log.lights)[1].type, LightSpec::Type::Point);
  EXPECT_EQ((*log.lights)[1].value, glm::dvec3(1, 2, 3));
  EXPECT_EQ((*log.lights)[1].color, glm::dvec3(1.0));
  EXPECT_EQ((*log.lights)[1].intensity, 1.0);
  EXPECT_EQ(log.camera->eye, glm::dvec3(0, 1, 5));
  EXPECT_EQ(log.camera->up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(log.camera->yfovDeg, 40.0);
  const Stroke& s = log.strokes[0];
  EXPECT_EQ(s.channel, Channel::Specular);
  EXPECT_EQ(s.light, 1);
  EXPECT_EQ(*s.target, "Body");
  EXPECT_EQ(s.strength, 1.0);
  EXPECT_EQ(s.iterations, 1);
  const auto& t = std::get<TriangleSample>(s.samples[0]);
  EXPECT_EQ(t.triangle, 7u);
  EXPECT_EQ(t.barycentric, glm::dvec3(0.2, 0.3, 0.5));
}

TEST(StrokeLog, tenThousandStrokesOnOneKeyframeParse) {
  std::string strokes;
  for (int i = 0; i < 10'000; ++i) {
    if (i) strokes += ",";
    strokes += R"({"frame": 12, "brush": "intensity", "magnitude": 0.1, "radius": 0.05,
                   "samples": [[0, 1, 2], {"vertex": )" +
               std::to_string(i) + "}]}";
  }
  const StrokeLog log = parse(withStrokes(strokes));
  ASSERT_EQ(log.strokes.size(), 10'000u);
  EXPECT_EQ(log.strokes[9'999].frame, 12);
  EXPECT_EQ(std::get<VertexSample>(log.strokes[9'999].samples[1]).vertex, 9'999u);
}

TEST(StrokeLog, integralNumbersCountAsIntegers) {
  const StrokeLog log = parse(R"({"locshade": 1.0, "strokes": [{"frame": 4.8e1, "brush": "smooth",
      "radius": 1, "iterations": 2.0, "samples": [{"vertex": 0}]}]})");
  EXPECT_EQ(log.strokes[0].frame, 48);
  EXPECT_EQ(log.strokes[0].iterations, 2);
}

// ---- JSON-level failures ----

TEST(StrokeLog, notJsonIsRefused) {
  EXPECT_ERROR("this is not json", "t.json: invalid JSON");
  EXPECT_ERROR("", "t.json: invalid JSON");
  EXPECT_ERROR(withStrokes("") + " trailing", "t.json: invalid JSON");
  EXPECT_ERROR(R"({"locshade": 1, "strokes": [],})", "invalid JSON");
}

TEST(StrokeLog, truncatedLogIsRefused) {
  const std::string example = kSpecExample;
  const std::string message = errorOf(example.substr(0, example.size() / 2));
  EXPECT_NE(message.find("t.json: invalid JSON"), std::string::npos) << message;
  EXPECT_NE(message.find("unexpected end of input"), std::string::npos) << message;
  EXPECT_NE(message.find("strokes[0]"), std::string::npos) << message;
}

TEST(StrokeLog, millionNestedBracketsFailCleanly) {
  EXPECT_ERROR(std::string(1'000'000, '['), "t.json: JSON nested deeper than 64 levels");
  EXPECT_ERROR(std::string(1'000'000, '[') + std::string(1'000'000, ']'), "nested deeper than 64");
  // Depth within the cap is a schema error, not a JSON one.
  EXPECT_ERROR(oneStroke("light", R"("band": [[[[[[[[1]]]]]]]])"),
               "strokes[0].band: must be a number, got an array of 1");
}

TEST(StrokeLog, overflowingNumberNamesTheField) {
  EXPECT_ERROR(
      withStrokes(R"({"frame": 0, "brush": "dark", "radius": 1e400, "samples": [[0,0,0]]})"),
      "t.json: strokes[0].radius: number 1e400 is out of range of double precision");
  EXPECT_ERROR(
      withStrokes(R"({"frame": 0, "brush": "dark", "radius": 1, "samples": [[0,-1e999,0]]})"),
      "strokes[0].samples[0][1]: number -1e999 is out of range");
}

TEST(StrokeLog, underflowingNumberIsRefused) {
  EXPECT_ERROR(oneStroke("light", R"("band": 1e-400)"),
               "t.json: strokes[0].band: number 1e-400 underflows double precision");
  // Zero written as zero, and subnormals, are fine.
  EXPECT_EQ(parse(oneStroke("light", R"("band": 0e-400)")).strokes[0].band, 0.0);
  EXPECT_GT(parse(oneStroke("light", R"("band": 1e-310)")).strokes[0].band, 0.0);
}

TEST(StrokeLog, duplicateKeyIsRefused) {
  EXPECT_ERROR(withStrokes(R"({"frame": 0, "brush": "dark", "radius": 1, "radius": 2,
                               "samples": [[0,0,0]]})"),
               "t.json: strokes[0].radius: duplicate key");
  EXPECT_ERROR(R"({"locshade": 1, "fps": 24, "fps": 25, "strokes": []})",
               "t.json: fps: duplicate key");
  EXPECT_ERROR(withStrokes(R"({"frame": 0, "brush": "dark", "radius": 1,
                               "samples": [[0,0,0], {"vertex": 1, "vertex": 2}]})"),
               "strokes[0].samples[1].vertex: duplicate key");
}

TEST(StrokeLog, rootMustBeAnObject) {
  EXPECT_ERROR("[]", "t.json: a stroke log must be a JSON object, got an array of 0");
}

// ---- Version and top level ----

TEST(StrokeLog, wrongVersionIsRefused) {
  EXPECT_ERROR(R"({"locshade": 2, "strokes": [], "future_field": 1})",
               "t.json: locshade: unsupported format version 2 (this reader handles version 1)");
  EXPECT_ERROR(R"({"locshade": "1", "strokes": []})", "locshade: unsupported format version \"1\"");
  EXPECT_ERROR(R"({"strokes": []})", "t.json: locshade: required field is missing");
  EXPECT_ERROR(R"({"locshade": 1})", "t.json: strokes: required field is missing");
}

TEST(StrokeLog, topLevelFieldsAreChecked) {
  EXPECT_ERROR(R"({"locshade": 1, "fps": 0, "strokes": []})", "t.json: fps: must be > 0, got 0");
  EXPECT_ERROR(R"({"locshade": 1, "units": "meters", "strokes": []})",
               "units: must be one of \"world\", \"diagonal\", got \"meters\"");
  EXPECT_ERROR(R"({"locshade": 1, "animation": -1, "strokes": []})",
               "animation: must be >= 0, got -1");
  EXPECT_ERROR(R"({"locshade": 1, "animation": [], "strokes": []})",
               "animation: must be an animation name");
  EXPECT_ERROR(R"({"locshade": 1, "refine": 1, "strokes": []})",
               "refine: must be true or false, got 1");
  EXPECT_ERROR(R"({"locshade": 1, "strokes": {}})", "strokes: must be an array of strokes");
  EXPECT_ERROR(R"({"locshade": 1, "strokes": [], "stroke": []})",
               "t.json: stroke: unknown field (did you mean \"strokes\"?)");
  EXPECT_ERROR(R"({"locshade": 1, "strokes": [], "a b": []})", "t.json: [\"a b\"]: unknown field");
}

TEST(StrokeLog, shadingIsChecked) {
  const std::string head = R"({"locshade": 1, "strokes": [], "shading": )";
  EXPECT_ERROR(head + R"({"shininess": 0}})", "shading.shininess: must be > 0, got 0");
  EXPECT_ERROR(head + R"({"tone": "flat"}})",
               "shading.tone: must be one of \"toon\", \"continuous\"");
  EXPECT_ERROR(head + R"({"treshold": 0.5}})", "shading.treshold: unknown field");
  EXPECT_ERROR(head + R"({"threshold": null}})", "shading.threshold: must be a number, got null");
}

// ---- Strokes ----

TEST(StrokeLog, misspeltFieldNamesTheStrokeAndField) {
  EXPECT_ERROR(withStrokes(R"({"frame": 0, "brush": "dark", "raduis": 0.1, "samples": [[0,0,0]]})"),
               "t.json: strokes[0].raduis: unknown field (did you mean \"radius\"?)");
}

TEST(StrokeLog, errorsNameTheStrokeIndex) {
  const std::string good = R"({"frame": 0, "brush": "dark", "radius": 1, "samples": [[0,0,0]]})";
  EXPECT_ERROR(
      withStrokes(good + "," + good + "," +
                  R"({"frame": 0, "brush": "dark", "radius": -0.1, "samples": [[0,0,0]]})"),
      "t.json: strokes[2].radius: must be > 0, got -0.1");
}

TEST(StrokeLog, wrongTypesAreRefused) {
  EXPECT_ERROR(
      withStrokes(R"({"frame": 0, "brush": "dark", "radius": "big", "samples": [[0,0,0]]})"),
      "t.json: strokes[0].radius: must be a number, got \"big\"");
  EXPECT_ERROR(
      withStrokes(R"({"frame": 0, "brush": 3, "radius": 1, "samples": [[0,0,0]]})"),
      "strokes[0].brush: must be one of \"light\", \"dark\", \"intensity\", \"smooth\", got 3");
  EXPECT_ERROR(oneStroke("light", R"("channel": "ambient")"), "strokes[0].channel: must be one of");
  EXPECT_ERROR(oneStroke("light", R"("target": 5)"),
               "strokes[0].target: must be a non-empty string");
  EXPECT_ERROR(oneStroke("light", R"("refine": "yes")"),
               "strokes[0].refine: must be true or false");
  EXPECT_ERROR(withStrokes("7"), "strokes[0]: must be an object (a stroke), got 7");
}

TEST(StrokeLog, requiredStrokeFields) {
  EXPECT_ERROR(withStrokes(R"({"brush": "dark", "radius": 1, "samples": [[0,0,0]]})"),
               "strokes[0].frame: required field is missing");
  EXPECT_ERROR(withStrokes(R"({"frame": 0, "radius": 1, "samples": [[0,0,0]]})"),
               "strokes[0].brush: required field is missing");
  EXPECT_ERROR(withStrokes(R"({"frame": 0, "brush": "dark", "samples": [[0,0,0]]})"),
               "strokes[0].radius: required field is missing");
  EXPECT_ERROR(withStrokes(R"({"frame": 0, "brush": "dark", "radius": 1})"),
               "strokes[0].samples: required field is missing");
}

TEST(StrokeLog, radiusMustBePositive) {
  EXPECT_ERROR(
      withStrokes(R"({"frame": 0, "brush": "dark", "radius": -0.1, "samples": [[0,0,0]]})"),
      "t.json: strokes[0].radius: must be > 0, got -0.1");
  EXPECT_ERROR(withStrokes(R"({"frame": 0, "brush": "dark", "radius": 0, "samples": [[0,0,0]]})"),
               "t.json: strokes[0].radius: must be > 0, got 0");
}

TEST(StrokeLog, bandMustBeNonNegative) {
  EXPECT_ERROR(oneStroke("dark", R"("band": -1)"), "strokes[0].band: must be >= 0, got -1");
  EXPECT_EQ(parse(oneStroke("dark", R"("band": 0)")).strokes[0].band, 0.0);
}

TEST(StrokeLog, fieldsOffTheirBrushAreRefused) {
  EXPECT_ERROR(oneStroke("intensity", R"("magnitude": 1, "band": 0.1)"),
               "t.json: strokes[0].band: does not apply to an intensity stroke (only to light and "
               "dark strokes)");
  EXPECT_ERROR(oneStroke("dark", R"("magnitude": 1)"),
               "strokes[0].magnitude: does not apply to a dark stroke (only to intensity strokes)");
  EXPECT_ERROR(oneStroke("light", R"("strength": 0.5)"),
               "strokes[0].strength: does not apply to a light stroke");
  EXPECT_ERROR(oneStroke("intensity", R"("magnitude": 1, "iterations": 2)"),
               "strokes[0].iterations: does not apply to an intensity stroke");
  EXPECT_ERROR(oneStroke("smooth", R"("refine": true)"),
               "strokes[0].refine: does not apply to a smooth stroke");
}

TEST(StrokeLog, intensityNeedsMagnitude) {
  EXPECT_ERROR(oneStroke("intensity", ""),
               "t.json: strokes[0].magnitude: required field is missing");
  EXPECT_EQ(*parse(oneStroke("intensity", R"("magnitude": 0.25)")).strokes[0].magnitude, 0.25);
}

TEST(StrokeLog, strengthMustLieInHalfOpenUnitInterval) {
  EXPECT_ERROR(oneStroke("smooth", R"("strength": 0)"),
               "t.json: strokes[0].strength: must be in (0, 1], got 0");
  EXPECT_ERROR(oneStroke("smooth", R"("strength": 1.5)"),
               "t.json: strokes[0].strength: must be in (0, 1], got 1.5");
  EXPECT_EQ(parse(oneStroke("smooth", R"("strength": 1)")).strokes[0].strength, 1.0);
}

TEST(StrokeLog, iterationsAreCounted) {
  EXPECT_ERROR(oneStroke("smooth", R"("iterations": 0)"),
               "t.json: strokes[0].iterations: must be >= 1, got 0");
  EXPECT_ERROR(oneStroke("smooth", R"("iterations": 1.5)"),
               "strokes[0].iterations: must be an integer, got 1.5");
  EXPECT_ERROR(oneStroke("smooth", R"("iterations": 10001)"),
               "strokes[0].iterations: must be <= 10000");
}

TEST(StrokeLog, frameMustBeANonNegativeInteger) {
  EXPECT_ERROR(withStrokes(R"({"frame": 1.5, "brush": "dark", "radius": 1, "samples": [[0,0,0]]})"),
               "t.json: strokes[0].frame: must be an integer, got 1.5");
  EXPECT_ERROR(withStrokes(R"({"frame": -1, "brush": "dark", "radius": 1, "samples": [[0,0,0]]})"),
               "strokes[0].frame: must be >= 0, got -1");
  EXPECT_ERROR(
      withStrokes(R"({"frame": 3000000000, "brush": "dark", "radius": 1, "samples": [[0,0,0]]})"),
      "strokes[0].frame: must be <= 10000000, got 3000000000");
  EXPECT_ERROR(oneStroke("dark", R"("light": -2)"), "strokes[0].light: must be >= 0, got -2");
}

// ---- Samples ----

// A dark stroke whose samples array is the given JSON.
std::string withSamples(const std::string& samples) {
  return withStrokes(R"({"frame": 0, "brush": "dark", "radius": 1, "samples": )" + samples + "}");
}

TEST(StrokeLog, emptySamplesAreRefused) {
  EXPECT_ERROR(withSamples("[]"),
               "t.json: strokes[0].samples: must be a non-empty array of samples");
}

TEST(StrokeLog, samplesOverTheCapAreRefused) {
  std::string samples = "[";
  for (std::size_t i = 0; i <= kMaxSamplesPerStroke; ++i) samples += i ? ",[0,0,0]" : "[0,0,0]";
  samples += "]";
  EXPECT_ERROR(withSamples(samples),
               "t.json: strokes[0].samples: more than 100000 samples (the cap per stroke)");
}

TEST(StrokeLog, samplesOverTheTotalCapAreRefused) {
  std::string samples = "[";
  for (std::size_t i = 0; i < kMaxSamplesPerStroke; ++i) samples += i ? ",0" : "0";
  samples += "]";
  // Bare numbers are not samples, but the caps apply while reading the JSON.
  const std::string stroke =
      R"({"frame": 0, "brush": "dark", "radius": 1, "samples": )" + samples + "}";
  std::string strokes;
  for (int i = 0; i < 11; ++i) strokes += (i ? "," : "") + stroke;
  EXPECT_ERROR(withStrokes(strokes),
               "t.json: strokes[10].samples: more than 1000000 samples in the log");
}

TEST(StrokeLog, sampleKindsParse) {
  const StrokeLog log = parse(withSamples(
      R"([[1, 2, 3], {"vertex": 4294967295}, {"triangle": 0, "barycentric": [1, 0, 0]},
          {"screen": [0, 1]}, {"barycentric": [0.5, 0.5, 0.0000000001], "triangle": 2}])"));
  const auto& s = log.strokes[0].samples;
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(std::get<WorldPoint>(s[0]).position, glm::dvec3(1, 2, 3));
  EXPECT_EQ(std::get<VertexSample>(s[1]).vertex, 4294967295u);
  EXPECT_EQ(std::get<TriangleSample>(s[2]).barycentric, glm::dvec3(1, 0, 0));
  EXPECT_EQ(std::get<ScreenSample>(s[3]).uv, glm::dvec2(0, 1));
  EXPECT_EQ(std::get<TriangleSample>(s[4]).triangle, 2u);
}

TEST(StrokeLog, malformedSamplesNameTheSample) {
  EXPECT_ERROR(
      withSamples(R"([[0, 0]])"),
      "strokes[0].samples[0]: must be [x, y, z] (an array of 3 numbers), got an array of 2");
  EXPECT_ERROR(withSamples(R"([[0, 0, 0], "here"])"),
               "strokes[0].samples[1]: must be [x, y, z], {\"vertex\": i}");
  EXPECT_ERROR(withSamples(R"([{"vertx": 1}])"),
               "strokes[0].samples[0].vertx: unknown field (did you mean \"vertex\"?)");
  EXPECT_ERROR(withSamples(R"([{}])"),
               "strokes[0].samples[0]: a sample has exactly one of vertex, triangle (with "
               "barycentric) or screen, got none");
  EXPECT_ERROR(withSamples(R"([{"vertex": 1, "screen": [0, 0]}])"),
               "strokes[0].samples[0]: a sample has exactly one");
  EXPECT_ERROR(withSamples(R"([{"vertex": -1}])"),
               "strokes[0].samples[0].vertex: must be >= 0, got -1");
  EXPECT_ERROR(withSamples(R"([{"vertex": 4294967296}])"),
               "strokes[0].samples[0].vertex: must be <= 4294967295");
  EXPECT_ERROR(withSamples(R"([{"vertex": 1.5}])"),
               "strokes[0].samples[0].vertex: must be an integer, got 1.5");
  EXPECT_ERROR(withSamples(R"([{"triangle": 1}])"),
               "strokes[0].samples[0].barycentric: required field is missing");
  EXPECT_ERROR(withSamples(R"([{"barycentric": [1, 0, 0]}])"),
               "strokes[0].samples[0].triangle: required field is missing");
  EXPECT_ERROR(withSamples(R"([{"triangle": -3, "barycentric": [1, 0, 0]}])"),
               "strokes[0].samples[0].triangle: must be >= 0");
}

TEST(StrokeLog, barycentricCoordinatesAreChecked) {
  EXPECT_ERROR(withSamples(R"([{"triangle": 0, "barycentric": [0.5, 0.6, 0]}])"),
               "strokes[0].samples[0].barycentric: must sum to 1 (within 1e-06), sums to 1.1");
  EXPECT_ERROR(withSamples(R"([{"triangle": 0, "barycentric": [1.5, -0.5, 0]}])"),
               "strokes[0].samples[0].barycentric[1]: must be >= -1e-06, got -0.5");
  EXPECT_ERROR(withSamples(R"([{"triangle": 0, "barycentric": [1, 0]}])"),
               "strokes[0].samples[0].barycentric: must be [x, y, z]");
  // Within the tolerance.
  EXPECT_NO_THROW(
      parse(withSamples(R"([{"triangle": 0, "barycentric": [1.0000005, -0.0000005, 0]}])")));
}

TEST(StrokeLog, screenSamplesLieOnTheImage) {
  EXPECT_ERROR(withSamples(R"([{"screen": [0.5, 1.5]}])"),
               "strokes[0].samples[0].screen[1]: must be in [0, 1], got 1.5");
  EXPECT_ERROR(withSamples(R"([{"screen": [-0.1, 0.5]}])"),
               "strokes[0].samples[0].screen[0]: must be in [0, 1], got -0.1");
  EXPECT_ERROR(withSamples(R"([{"screen": [0.5, 0.5, 0.5]}])"),
               "strokes[0].samples[0].screen: must be [u, v]");
}

// ---- Lights and camera ----

std::string withLights(const std::string& lights) {
  return R"({"locshade": 1, "strokes": [], "lights": )" + lights + "}";
}

TEST(StrokeLog, lightsAreChecked) {
  EXPECT_ERROR(withLights("[]"), "t.json: lights: must be a non-empty array of lights");
  EXPECT_ERROR(withLights(R"([{"direction": [0, -1, 0]}])"),
               "lights[0].type: required field is missing");
  EXPECT_ERROR(withLights(R"([{"type": "spot", "direction": [0, -1, 0]}])"),
               "lights[0].type: must be one of \"directional\", \"point\"");
  EXPECT_ERROR(withLights(R"([{"type": "directional"}])"),
               "lights[0].direction: required field is missing");
  EXPECT_ERROR(withLights(R"([{"type": "point", "direction": [0, 1, 0]}])"),
               "lights[0].direction: does not apply to a point light (it has position)");
  EXPECT_ERROR(withLights(R"([{"type": "directional", "direction": [0, 0, 0]}])"),
               "lights[0].direction: must be non-zero");
  EXPECT_ERROR(withLights(R"([{"type": "point", "position": [0, 0, 0], "colour": [1, 1, 1]}])"),
               "lights[0].colour: unknown field (did you mean \"color\"?)");
  EXPECT_ERROR(withLights(R"([{"type": "point", "position": [0, 0, 0], "color": [1, -1, 1]}])"),
               "lights[0].color[1]: must be >= 0, got -1");
  EXPECT_ERROR(withLights(R"([{"type": "point", "position": [0, 0, 0], "intensity": -2}])"),
               "lights[0].intensity: must be >= 0, got -2");
}

TEST(StrokeLog, lightKeysAreChecked) {
  EXPECT_ERROR(withLights(R"([{"type": "directional", "keys": []}])"),
               "lights[0].keys: must be a non-empty array of keys");
  EXPECT_ERROR(
      withLights(R"([{"type": "directional", "keys": [{"frame": 5, "direction": [0, -1, 0]},
                                                               {"frame": 5, "direction": [1, 0, 0]}]}])"),
      "lights[0].keys[1].frame: must be greater than the previous key's frame 5, got 5");
  EXPECT_ERROR(
      withLights(R"([{"type": "directional", "keys": [{"frame": 0, "position": [0, -1, 0]}]}])"),
      "lights[0].keys[0].position: unknown field");
  EXPECT_ERROR(withLights(R"([{"type": "directional", "keys": [{"frame": 0}]}])"),
               "lights[0].keys[0].direction: required field is missing");
  EXPECT_ERROR(
      withLights(R"([{"type": "directional", "keys": [{"frame": 0, "direction": [0, -1, 0]},
                                                               {"frame": 9, "direction": [0, 2, 0]}]}])"),
      "lights[0].keys[1].direction: is opposite to the previous key's direction");
  EXPECT_ERROR(
      withLights(R"([{"type": "point", "keys": [{"frame": 0.5, "position": [0, 0, 0]}]}])"),
      "lights[0].keys[0].frame: must be an integer, got 0.5");
}

TEST(StrokeLog, lightKeysInterpolateAndHold) {
  const StrokeLog log = parse(withLights(R"([
      {"type": "directional", "keys": [{"frame": 0, "direction": [2, 0, 0]}, {"frame": 10, "direction": [0, 0, 3]}]},
      {"type": "point", "position": [9, 9, 9], "keys": [{"frame": 10, "position": [0, 0, 0]}, {"frame": 20, "position": [10, 0, 0]}]}])"));
  const LightSpec& sun = (*log.lights)[0];
  EXPECT_EQ(sun.value, glm::dvec3(2, 0, 0));  // filled from the first key
  const glm::dvec3 mid = lightValueAt(sun, 5.0);
  EXPECT_NEAR(mid.x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(mid.z, std::sqrt(0.5), 1e-12);
  EXPECT_EQ(lightValueAt(sun, -4.0), glm::dvec3(1, 0, 0));  // held before the first key
  EXPECT_EQ(lightValueAt(sun, 99.0), glm::dvec3(0, 0, 1));  // held after the last
  const LightSpec& lamp = (*log.lights)[1];
  EXPECT_EQ(lamp.value, glm::dvec3(9, 9, 9));
  EXPECT_EQ(lightValueAt(lamp, 0.0), glm::dvec3(0, 0, 0));  // keys win over the base value
  EXPECT_EQ(lightValueAt(lamp, 12.5), glm::dvec3(2.5, 0, 0));
  EXPECT_EQ(lightValueAt(lamp, 20.0), glm::dvec3(10, 0, 0));
}

std::string withCamera(const std::string& camera) {
  return R"({"locshade": 1, "strokes": [], "camera": )" + camera + "}";
}

TEST(StrokeLog, cameraIsChecked) {
  EXPECT_ERROR(withCamera(R"({"target": [0, 0, 0]})"),
               "t.json: camera.eye: required field is missing");
  EXPECT_ERROR(withCamera(R"({"eye": [1, 1, 1], "target": [1, 1, 1]})"),
               "camera.target: must differ from eye");
  EXPECT_ERROR(withCamera(R"({"eye": [0, 5, 0], "target": [0, 0, 0]})"),
               "camera.up: must not be parallel");
  EXPECT_ERROR(withCamera(R"({"eye": [0, 0, 5], "target": [0, 0, 0], "yfov_deg": 180})"),
               "camera.yfov_deg: must be in [0.001, 180) degrees, got 180");
  EXPECT_ERROR(withCamera(R"({"eye": [0, 0, 5], "target": [0, 0, 0], "fov": 30})"),
               "camera.fov: unknown field");
  EXPECT_ERROR(withCamera(R"({"eye": [0, 0, 5], "target": [0, 0, 0], "keys": [{"frame": 3}]})"),
               "camera.keys[0]: a camera key must set at least one of eye, target, up, yfov_deg");
  EXPECT_ERROR(withCamera(R"({"eye": [0, 0, 5], "target": [0, 0, 0],
                              "keys": [{"frame": 3, "yfov_deg": 30}, {"frame": 1, "yfov_deg": 40}]})"),
               "camera.keys[1].frame: must be greater than the previous key's frame 3, got 1");
}

TEST(StrokeLog, cameraKeysEachSetTheirOwnTrack) {
  const StrokeLog log = parse(withCamera(R"({"target": [0, 1, 0], "yfov_deg": 30,
      "keys": [{"frame": 0, "eye": [0, 1, 10]}, {"frame": 10, "eye": [0, 1, 20], "yfov_deg": 50},
               {"frame": 20, "yfov_deg": 70}]})"));
  const CameraSpec& camera = *log.camera;
  EXPECT_EQ(camera.eye, glm::dvec3(0, 1, 10));  // filled from the first key that sets it
  const CameraPose at5 = cameraAt(camera, 5.0);
  EXPECT_EQ(at5.eye, glm::dvec3(0, 1, 15));
  EXPECT_EQ(at5.target, glm::dvec3(0, 1, 0));  // no key sets target: the base value
  EXPECT_EQ(at5.up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(at5.yfovDeg, 50.0);  // held before its first key (frame 10)
  const CameraPose at15 = cameraAt(camera, 15.0);
  EXPECT_EQ(at15.eye, glm::dvec3(0, 1, 20));  // held after its last key
  EXPECT_EQ(at15.yfovDeg, 60.0);
}

// ---- Files ----

TEST(StrokeLog, loadReadsAFileAndPrefixesItsPath) {
  const auto dir = locshade::testing::tempDir();
  const auto good = dir / "good.json";
  std::ofstream(good) << kSpecExample;
  EXPECT_EQ(loadStrokeLog(good).strokes.size(), 3u);

  const auto bad = dir / "bad.json";
  std::ofstream(bad) << withStrokes(
      R"({"frame": 0, "brush": "dark", "raduis": 1, "samples": [[0,0,0]]})");
  try {
    loadStrokeLog(bad);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad.string() + ": strokes[0].raduis: unknown field", 0),
              0u)
        << e.what();
  }
}

TEST(StrokeLog, loadRefusesMissingFilesAndFolders) {
  const auto dir = locshade::testing::tempDir();
  try {
    loadStrokeLog(dir / "missing.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::Runtime);
    EXPECT_NE(std::string(e.what()).find("missing.json: cannot read the stroke log"),
              std::string::npos);
  }
  try {
    loadStrokeLog(dir);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

// writeStrokeLog: every field the parser reads comes back equal, numbers to
// the last bit (shortest round-trip text), and writing is idempotent.
TEST(StrokeLog, writtenLogParsesBackEqual) {
  const std::vector<std::string> logs = {
      R"({"locshade": 1, "fps": 29.97, "animation": "Walk", "units": "world", "refine": false,
          "shading": {"threshold": 0.4, "specular_threshold": 0.95, "shininess": 64,
                      "tone": "continuous"},
          "lights": [{"type": "directional", "direction": [0.1, -1, 1e-300], "color": [1, 0.5, 0.25],
                      "intensity": 2,
                      "keys": [{"frame": 0, "direction": [0, -1, 0]},
                               {"frame": 48, "direction": [0.3, -1, 0.1]}]},
                     {"type": "point", "position": [1, 2, 3]},
                     {"type": "point", "keys": [{"frame": 4, "position": [0.1, 0.2, 0.3]}]}],
          "camera": {"target": [0, 1, 0], "yfov_deg": 40,
                     "keys": [{"frame": 0, "eye": [0, 1, 5]}, {"frame": 10, "up": [0, 1, 0.1],
                               "yfov_deg": 35.5}, {"frame": 20, "target": [0.5, 1, 0]}]},
          "strokes": [
            {"frame": 3, "brush": "smooth", "channel": "specular", "light": 1, "target": "Body",
             "radius": 0.2, "strength": 1, "iterations": 7,
             "samples": [{"triangle": 7, "barycentric": [0.2, 0.3, 0.5]}]},
            {"frame": 0, "brush": "light", "radius": 0.1, "refine": true,
             "samples": [[0.1, 0.2, 0.30000000000000004], {"vertex": 4294967295}]},
            {"frame": 9, "brush": "dark", "radius": 5e-324, "band": 0,
             "samples": [{"screen": [0, 1]}, {"screen": [0.123456789012345678, 0.5]}]},
            {"frame": 10000000, "brush": "intensity", "magnitude": -0.3, "radius": 0.03,
             "samples": [[-0.0, 1.62, 0.08]]}]})",
      R"({"locshade": 1, "animation": 2, "units": "diagonal", "strokes": []})",
      R"({"locshade": 1, "strokes": []})"};
  for (const std::string& text : logs) {
    const StrokeLog log = parse(text);
    const std::string written = writeStrokeLog(log);
    const StrokeLog again = parseStrokeLog(written, "written.json");
    EXPECT_EQ(again, log) << written;
    EXPECT_EQ(writeStrokeLog(again), written);
  }
  for (const char* sample :
       {"lee-shade-below-eye.json", "lee-remove-dark.json", "lee-remove-highlight.json",
        "lee-light-region.json", "lee-smooth-boundary.json", "cesiumman-animated.json"}) {
    const StrokeLog log = loadStrokeLog(testing::sourceDir() / "strokes" / sample);
    EXPECT_EQ(parseStrokeLog(writeStrokeLog(log), sample), log) << sample;
  }
}

// A written log holds no field that does not apply to its brush (the parser
// refuses those), and its band is explicit.
TEST(StrokeLog, writtenStrokesCarryOnlyTheirBrushsFields) {
  const StrokeLog log = parse(R"({"locshade": 1, "strokes": [
    {"frame": 0, "brush": "intensity", "magnitude": 0.5, "radius": 0.1, "samples": [[0, 0, 0]]},
    {"frame": 0, "brush": "dark", "radius": 0.1, "samples": [[0, 0, 0]]}]})");
  const std::string written = writeStrokeLog(log);
  const std::size_t dark = written.find("\"dark\"");
  ASSERT_NE(dark, std::string::npos);
  EXPECT_EQ(written.substr(0, dark).find("band"), std::string::npos) << written;
  EXPECT_EQ(written.find("strength"), std::string::npos) << written;
  EXPECT_NE(written.find("\"band\": 0.1"), std::string::npos) << written;
  EXPECT_EQ(written.rfind("\"magnitude\""), written.find("\"magnitude\"")) << written;
}

TEST(StrokeLog, describeSpellsEnumsAsTheFormatDoes) {
  EXPECT_EQ(describe(Brush::Intensity), "intensity");
  EXPECT_EQ(describe(Channel::Specular), "specular");
  EXPECT_EQ(describe(Units::Diagonal), "diagonal");
  EXPECT_EQ(describe(Tone::Continuous), "continuous");
  EXPECT_EQ(describe(LightSpec::Type::Point), "point");
  EXPECT_TRUE(isBoundary(Brush::Dark));
  EXPECT_FALSE(isBoundary(Brush::Smooth));
}

// The front ends' copy of the brush field rules (the painter sends it as
// state.brushes; tests/paint_protocol_test.cpp checks it against parseStroke).
TEST(StrokeLog, brushTableJsonGivesEachBrushItsFieldsAndTheirRules) {
  const std::string table = brushTableJson();
  EXPECT_EQ(table.substr(0, table.find(R"({"name":"dark")")),
            R"([{"name":"light","boundary":true,"fields":[)"
            R"({"name":"band","type":"number","min":0.0,"min_exclusive":false,"max":null,)"
            R"("max_exclusive":false,"required":false,"default":"radius"},)"
            R"({"name":"refine","type":"boolean","required":false,"default":"log.refine"}]},)");
  EXPECT_NE(table.find(R"({"name":"intensity","boundary":false,"fields":[)"
                       R"({"name":"magnitude","type":"number","min":null,"min_exclusive":false,)"
                       R"("max":null,"max_exclusive":false,"required":true,"default":null}]})"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find(R"({"name":"smooth","boundary":false,"fields":[)"
                       R"({"name":"strength","type":"number","min":0.0,"min_exclusive":true,)"
                       R"("max":1.0,"max_exclusive":false,"required":false,"default":0.5},)"
                       R"({"name":"iterations","type":"integer","min":1,"min_exclusive":false,)"
                       R"("max":10000,"max_exclusive":false,"required":false,"default":1}]}])"),
            std::string::npos)
      << table;
}

// A default-constructed Stroke holds the table's defaults, as a parsed one does.
TEST(StrokeLog, strokeDefaultsAreTheTablesDefaults) {
  const Stroke parsed =
      parseStroke(R"({"frame": 0, "brush": "smooth", "radius": 1, "samples": [[0,0,0]]})", 0, "");
  EXPECT_EQ(parsed.strength, Stroke{}.strength);
  EXPECT_EQ(parsed.iterations, Stroke{}.iterations);
  EXPECT_EQ(parsed.strength, 0.5);
  EXPECT_EQ(parsed.iterations, 1);
}

// ---- Hostile numbers, names and keys (the second round) ----

// Frames become counts and indices (frame + 1, frame counts): a key at
// INT_MAX overflowed them, so every frame is capped at kMaxFrame, by name.
TEST(StrokeLog, framesAreCappedBelowIntegerOverflow) {
  EXPECT_ERROR(
      withStrokes(R"({"frame": 2147483647, "brush": "dark", "radius": 1, "samples": [[0,0,0]]})"),
      "t.json: strokes[0].frame: must be <= 10000000, got 2147483647");
  EXPECT_ERROR(R"({"locshade": 1, "strokes": [], "lights": [{"type": "directional",
                 "keys": [{"frame": 2147483647, "direction": [0, 0, -1]}]}]})",
               "t.json: lights[0].keys[0].frame: must be <= 10000000, got 2147483647");
  EXPECT_ERROR(R"({"locshade": 1, "strokes": [], "camera": {"eye": [0, 0, 5], "target": [0, 0, 0],
                 "keys": [{"frame": 10000001, "yfov_deg": 30}]}})",
               "t.json: camera.keys[0].frame: must be <= 10000000, got 10000001");
  EXPECT_ERROR(R"({"locshade": 1, "strokes": [], "expressions": [{"expression": "A",
                 "keys": [{"frame": 2147483647, "weight": 1}]}]})",
               "t.json: expressions[0].keys[0].frame: must be <= 10000000, got 2147483647");
  EXPECT_EQ(parse(R"({"locshade": 1, "strokes": [], "expressions": [{"expression": "A",
                 "keys": [{"frame": 10000000, "weight": 1}]}]})")
                .expressions[0]
                .keys[0]
                .frame,
            kMaxFrame);
}

// A log at the cap replays in minutes, not hours (a stroke takes 2 to 15 ms):
// 100,000 strokes, not a million.
TEST(StrokeLog, strokesPastTheCapAreRefused) {
  std::string strokes;
  const std::string one = R"({"frame":0,"brush":"dark","radius":1,"samples":[[0,0,0]]})";
  for (std::size_t i = 0; i < kMaxStrokes; ++i) strokes += (i ? "," : "") + one;
  EXPECT_EQ(parse(withStrokes(strokes)).strokes.size(), 100'000u);
  EXPECT_ERROR(withStrokes(strokes + "," + one), "t.json: strokes: more than 100000 strokes");
}

// Past the 32-bit float range a number would be +inf on the GPU and in an
// export (a magnitude of 1e39 exported +inf offsets): refused where it enters.
TEST(StrokeLog, numbersPastTheFloatRangeAreRefusedByName) {
  EXPECT_ERROR(oneStroke("intensity", R"("magnitude": 1e39)"),
               "t.json: strokes[0].magnitude: must be within the 32-bit float range (|x| <= "
               "3.4028234663852886e+38), got 1e+39");
  EXPECT_ERROR(R"({"locshade": 1, "strokes": [], "lights": [{"type": "directional",
                 "direction": [0, 0, -1], "intensity": 1e308}]})",
               "t.json: lights[0].intensity: must be within the 32-bit float range");
  EXPECT_ERROR(R"({"locshade": 1, "strokes": [], "lights": [{"type": "directional",
                 "direction": [0, 0, -1], "color": [1, 1e308, 1]}]})",
               "t.json: lights[0].color[1]: must be within the 32-bit float range");
  // Each within range, the product the shader uses is not.
  EXPECT_ERROR(R"({"locshade": 1, "strokes": [], "lights": [{"type": "directional",
                 "direction": [0, 0, -1], "color": [1e20, 1, 1], "intensity": 1e20}]})",
               "t.json: lights[0]: color[0] x intensity = 1e+40 is past the 32-bit float range");
  EXPECT_ERROR(R"({"locshade": 1, "strokes": [], "shading": {"shininess": 1e308}})",
               "t.json: shading.shininess: must be within the 32-bit float range");
  EXPECT_ERROR(R"({"locshade": 1, "strokes": [], "shading": {"shininess": 2e6}})",
               "t.json: shading.shininess: must be in (0, 1e+06], got 2e+06");
  EXPECT_ERROR(withCamera(R"({"eye": [0, 0, 5], "target": [0, 0, 0], "yfov_deg": 1e-300})"),
               "t.json: camera.yfov_deg: must be in [0.001, 180) degrees, got 1e-300");
  EXPECT_ERROR(withCamera(R"({"eye": [0, 0, 1e19], "target": [0, 0, 0]})"),
               "t.json: camera.eye[2]: must be within +-1e+18");
  EXPECT_ERROR(R"({"locshade": 1, "strokes": [], "lights": [{"type": "point",
                 "position": [1e30, 0, 0]}]})",
               "t.json: lights[0].position[0]: must be within +-1e+18");
  EXPECT_ERROR(
      withStrokes(R"({"frame": 0, "brush": "dark", "radius": 1e300, "samples": [[0,0,0]]})"),
      "t.json: strokes[0].radius: must be within the 32-bit float range");
  // The edges themselves are fine.
  EXPECT_EQ(parse(oneStroke("intensity", R"("magnitude": -3.4e38)")).strokes[0].magnitude, -3.4e38);
  EXPECT_EQ(parse(withCamera(R"({"eye": [0, 0, 5], "target": [0, 0, 0], "yfov_deg": 0.001})"))
                .camera->yfovDeg,
            0.001);
}

// A string from the log echoed in a message is quoted, its control
// characters escaped and cut with its length said: an escape sequence that
// retitles the window and clears the screen reaches no terminal.
TEST(StrokeLog, messagesAreSafeForATerminal) {
  const std::string hostile = "\\u001b]0;owned\\u0007\\u001b[2J" + std::string(100'000, 'x');
  const std::string message =
      errorOf(R"({"locshade": 1, "strokes": [], "units": ")" + hostile + R"("})");
  EXPECT_NE(
      message.find(
          R"(t.json: units: must be one of "world", "diagonal", got "\x1b]0;owned\x07\x1b[2Jxx)"),
      std::string::npos)
      << message;
  EXPECT_NE(message.find("...\" (100014 characters)"), std::string::npos) << message;
  EXPECT_EQ(message.find('\x1b'), std::string::npos) << message;
  EXPECT_EQ(message.find('\x07'), std::string::npos) << message;
  EXPECT_LT(message.size(), 300u) << message;
  // A key that is not an identifier, with C1 controls and a bidi override.
  const std::string key = errorOf(
      "{\"locshade\": 1, \"strokes\": [], \"\xc2\x9b"
      "2J\xe2\x80\xae"
      "ab\": 1}");
  EXPECT_NE(key.find(R"(t.json: ["\u009b2J\u202eab"]: unknown field)"), std::string::npos) << key;
  // Bytes that are not UTF-8, and invalid JSON around a raw escape character.
  const std::string notUtf8 =
      errorOf("{\"locshade\": 1, \"strokes\": [], \"units\": \"\xff\xfe\"}");
  EXPECT_EQ(notUtf8.find('\xff'), std::string::npos) << notUtf8;
  EXPECT_NE(notUtf8.find("invalid JSON"), std::string::npos) << notUtf8;
  const std::string invalid = errorOf("{\"locshade\": 1, \x1b[2J}");
  EXPECT_EQ(invalid.find('\x1b'), std::string::npos) << invalid;
  EXPECT_NE(invalid.find("invalid JSON"), std::string::npos) << invalid;
}

// The shared reader (edit/json_reader.h) refuses a repeated key anywhere,
// also in one stroke as the painter sends it (parseStroke).
TEST(StrokeLog, aStrokeAloneIsReadByTheLogsRules) {
  try {
    parseStroke(R"({"frame": 0, "brush": "dark", "radius": 0.16, "radius": 0.5,
                   "samples": [[0, 0, 0]]})",
                7, "");
    ADD_FAILURE() << "a repeated key was accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "strokes[7].radius: duplicate key");
  }
  try {
    parseStroke(R"({"frame": 0, "brush": "dark", "radius": 0.1, "samples": [[0, 0, 1e400]]})", 2,
                "");
    ADD_FAILURE() << "an overflowing number was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("strokes[2].samples[0][2]: number 1e400 is out of range"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace locshade::edit

namespace locshade::edit {
namespace {

// Keys beyond time (docs/stroke-log.md): "key", "expression" and the
// top-level "expressions" tracks parse, write back equal, and are strict.
TEST(StrokeLog, lightAndExpressionKeysParseAndWriteBack) {
  const StrokeLog log = parse(
      R"({"locshade": 1, "expressions": [{"expression": "Angry", "keys": [{"frame": 0, "weight": 0},
          {"frame": 12, "weight": 1}]}, {"expression": 2, "keys": [{"frame": 3, "weight": 0.5}]}],
        "strokes": [{"frame": 0, "brush": "light", "radius": 0.1, "key": "light", "samples": [[0, 0, 0]]},
          {"frame": 4, "brush": "dark", "radius": 0.1, "key": "expression", "expression": "Angry",
           "samples": [[0, 0, 0]]},
          {"frame": 4, "brush": "dark", "radius": 0.1, "key": "time", "samples": [[0, 0, 0]]}]})");
  ASSERT_EQ(log.strokes.size(), 3u);
  EXPECT_EQ(log.strokes[0].key, KeyKind::Light);
  EXPECT_FALSE(log.strokes[0].expression);
  EXPECT_EQ(log.strokes[1].key, KeyKind::Expression);
  EXPECT_EQ(*log.strokes[1].expression, ExpressionRef(std::string("Angry")));
  EXPECT_EQ(log.strokes[2].key, KeyKind::Time);
  ASSERT_EQ(log.expressions.size(), 2u);
  EXPECT_EQ(log.expressions[1].expression, ExpressionRef(2));
  EXPECT_DOUBLE_EQ(weightAt(log.expressions[0], 6.0), 0.5);
  EXPECT_DOUBLE_EQ(weightAt(log.expressions[0], 40.0), 1.0);
  EXPECT_DOUBLE_EQ(weightAt(log.expressions[1], 0.0), 0.5);
  const std::string written = writeStrokeLog(log);
  EXPECT_EQ(parse(written), log);
  // a log without them writes none of the new fields
  const std::string plain = writeStrokeLog(parse(oneStroke("light", "")));
  EXPECT_EQ(plain.find("\"key\""), std::string::npos);
  EXPECT_EQ(plain.find("expressions"), std::string::npos);
}

TEST(StrokeLog, keysBeyondTimeAreStrict) {
  EXPECT_ERROR(oneStroke("light", R"("key": "lights")"),
               R"(strokes[0].key: must be one of "time", "light", "expression", got "lights")");
  EXPECT_ERROR(oneStroke("light", R"("key": "expression")"),
               "strokes[0].expression: required field is missing");
  EXPECT_ERROR(oneStroke("light", R"("key": "light", "expression": "Angry")"),
               R"(strokes[0].expression: applies only to a stroke with "key": "expression")");
  EXPECT_ERROR(oneStroke("light", R"("expression": 1)"), "strokes[0].expression: applies only");
  EXPECT_ERROR(oneStroke("light", R"("key": "expression", "expression": -1)"),
               "strokes[0].expression: must be >= 0, got -1");
  EXPECT_ERROR(oneStroke("light", R"("key": "expression", "expression": "")"),
               "strokes[0].expression: must be a non-empty string");
  EXPECT_ERROR(
      R"({"locshade": 1, "expressions": [{"expression": "A", "keys": []}], "strokes": []})",
      "expressions[0].keys: must be a non-empty array of keys");
  EXPECT_ERROR(R"({"locshade": 1, "expressions": [{"expression": "A"}], "strokes": []})",
               "expressions[0].keys: required field is missing");
  EXPECT_ERROR(R"({"locshade": 1, "expressions": [{"expression": "A", "keys": [{"frame": 0,
                 "wieght": 1}]}], "strokes": []})",
               "expressions[0].keys[0]");
  EXPECT_ERROR(R"({"locshade": 1, "expressions": [{"expression": "A", "keys": [{"frame": 2,
                 "weight": 1}, {"frame": 1, "weight": 0}]}], "strokes": []})",
               "expressions[0].keys[1].frame: must be greater than the previous key's frame 2");
  EXPECT_ERROR(
      R"({"locshade": 1, "expressions": [{"expression": "A", "keys": [{"frame": 0,
                 "weight": 1}]}, {"expression": "A", "keys": [{"frame": 0, "weight": 0}]}],
                 "strokes": []})",
      R"(expressions[1].expression: morph target "A" already has a track (expressions[0]))");
}

}  // namespace
}  // namespace locshade::edit
