// `locshade-replay pick SCENE --frame F --screen U,V [U,V ...]`: what lies
// under screen positions, printed as samples ready to paste into a stroke log.
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "common.h"
#include "replay/pick.h"

namespace locshade::cli {
namespace {

const char* kPickExamples = R"(Examples (from a clone of the repository):
  What lies under the image's centre of the bundled cow, default camera and light:
    locshade-replay pick assets/static/spot.glb --frame 0 --screen 0.5,0.5
  The same on a log's camera, lights and strokes (offsets included), as JSON for scripts:
    locshade-replay pick assets/CesiumMan/CesiumMan.gltf --log strokes/cesiumman-animated.json --frame 24 --screen 0.5,0.45 --json
  Three points across the fox's face as one stroke's "samples", ready to paste:
    locshade-replay pick assets/Fox/Fox.glb --screen "0.47,0.3 0.5,0.3 0.53,0.3"

A screen position is (u, v) in [0, 1] from the image's top-left corner, as a stroke's
{"screen": [u, v]} sample; --size must match the replay's (its aspect shapes the ray), and
--up, --animation and --log the replay's, so a point read off its frames lands where it shows.
Several points (repeated --screen, or several in one, separated by spaces or ';') are one
stroke's samples: those on the first point's primitive, in order.
Exit codes: 0 (also when a ray hits nothing: "hit": false), 2 invalid input, 1 other failure.
The guide: README.md, "Bring your own asset" (info -> render -> pick -> a log -> replay -> export).)";

// "U,V" points, separated by spaces or ';'.
std::vector<glm::dvec2> parseScreen(const std::string& text) {
  std::vector<glm::dvec2> points;
  std::string spaced = text;
  for (char& c : spaced)
    if (c == ';') c = ' ';
  std::istringstream words(spaced);
  for (std::string word; words >> word;) {
    double u = 0, v = 0;
    char extra = 0;
    if (std::sscanf(word.c_str(), "%lf,%lf%c", &u, &v, &extra) != 2)
      throw Error(
          "--screen: expected U,V such as 0.5,0.4 (each in [0, 1], from the top-left "
          "corner; several separated by spaces), got '" +
          word + "'");
    points.push_back({u, v});
  }
  if (points.empty()) throw Error("--screen: expected U,V such as 0.5,0.4, got '" + text + "'");
  return points;
}

void printPoint(const replay::PickResult& r, const replay::PointPick& p) {
  if (!p.hit) {
    std::printf("no surface: the ray through (%g, %g) misses every primitive at frame %d\n", p.uv.x,
                p.uv.y, r.frame);
    return;
  }
  std::printf(
      "target: %s (node \"%s\", mesh \"%s\")\n",
      p.target.empty() ? "(none selects this primitive by name)" : ("\"" + p.target + "\"").c_str(),
      p.node.c_str(), p.mesh.c_str());
  std::printf("triangle %u, barycentric (%.6f, %.6f, %.6f), nearest vertex %u\n", p.triangle,
              p.barycentric.x, p.barycentric.y, p.barycentric.z, p.nearestVertex);
  std::printf("world point (%.6g, %.6g, %.6g)\n", p.position.x, p.position.y, p.position.z);
  for (const replay::PickedLight& l : p.lights) {
    const double diffuse = l.lDotN + l.diffuseOffset, specular = l.hDotN + l.specularOffset;
    std::printf(
        "light %d: L.N %.4f + offset %.4f = %.4f (%s, threshold %g); H.N %.4f + offset "
        "%.4f = %.4f (%s, threshold %g)\n",
        l.light, l.lDotN, l.diffuseOffset, diffuse, diffuse >= r.threshold ? "lit" : "shade",
        r.threshold, l.hDotN, l.specularOffset, specular,
        specular >= r.specularThreshold ? "highlight" : "no highlight", r.specularThreshold);
  }
}

void printHuman(const replay::PickResult& r) {
  std::printf("frame %d (the shot has %d), %s camera at (%g, %g, %g)\n", r.frame, r.frameCount,
              r.cameraSource.c_str(), r.camera.eye.x, r.camera.eye.y, r.camera.eye.z);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    std::printf("%sscreen (%g, %g): ",
                r.points.size() > 1 ? ("point " + std::to_string(i + 1) + ", ").c_str() : "",
                r.points[i].uv.x, r.points[i].uv.y);
    printPoint(r, r.points[i]);
  }
  if (r.strokePoints.empty()) return;
  const std::string target =
      r.strokeTarget.empty() ? "" : " (with \"target\": \"" + r.strokeTarget + "\")";
  if (r.points.size() == 1) {
    std::printf("sample to paste into a stroke's \"samples\"%s:\n  %s\n", target.c_str(),
                r.points[r.strokePoints[0]].sampleJson().c_str());
    return;
  }
  std::printf("\"samples\" of one stroke%s, %zu of the %zu points:\n", target.c_str(),
              r.strokePoints.size(), r.points.size());
  std::string samples = r.samplesJson();
  for (std::size_t at = samples.find("\n"); at != std::string::npos;
       at = samples.find("\n", at + 2))
    samples.replace(at, 1, "\n  ");
  std::printf("  \"samples\": %s\n", samples.c_str());
}

}  // namespace

int runPickCommand(int argc, char** argv) {
  CLI::App app{
      "locshade-replay pick: what lies under a screen position at a frame (the target, "
      "triangle,\nbarycentric, nearest vertex, world point, L.N and H.N per light and "
      "the current offset),\nprinted as a sample ready to paste into a stroke log.",
      "locshade-replay pick"};
  app.footer(kPickExamples);
  replay::PickOptions options;
  std::string scene, log, size = "1280x720", up = "auto", animation;
  std::vector<std::string> screens;
  bool json = false;
  app.add_option("SCENE", scene, "glTF scene (.gltf or .glb)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--log", log, "a stroke log: its camera, lights and strokes (default: none)")
      ->check(CLI::ExistingFile);
  app.add_option("--frame", options.frame, "the frame (as a stroke's \"frame\")")->default_str("0");
  app.add_option("--screen", screens,
                 "U,V in [0, 1] from the image's top-left corner; several points (repeated, or "
                 "separated by spaces) are one stroke's samples")
      ->required();
  app.add_option("--up", up, "the default camera's up axis: auto, y or z (as locshade-replay)")
      ->default_str("auto");
  app.add_option("--animation", animation, "the clip, by name or index (as locshade-replay)");
  app.add_option("--size", size, "the replay's image size WIDTHxHEIGHT (its aspect shapes the ray)")
      ->default_str("1280x720");
  app.add_option("--device", options.device, "Vulkan device name substring");
  app.add_flag("--json", json, "print one JSON object (for scripts)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return handleParseError(app, e);
  }
  return guarded([&] {
    options.scene = scene;
    if (!log.empty()) options.strokes = log;
    options.uvs.clear();
    for (const std::string& screen : screens)
      for (const glm::dvec2& uv : parseScreen(screen)) options.uvs.push_back(uv);
    options.up = parseUpAxis(up);
    if (!animation.empty()) options.animation = animation;
    parseSize(size, options.width, options.height);
    const replay::PickResult result = replay::pick(options);
    for (const std::string& w : result.warnings) printWarning(w);
    if (json)
      std::fputs(result.json().c_str(), stdout);
    else
      printHuman(result);
    return kExitOk;
  });
}

}  // namespace locshade::cli
