// `locshade-replay pick SCENE --frame F --screen U,V`: what lies under a
// screen position, printed as a sample ready to paste into a stroke log.
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "replay/pick.h"
#include "text.h"

namespace locshade::cli {
namespace {

const char* kPickExamples = R"(Examples (from a clone of the repository):
  What lies under the image's centre of the bundled cow, default camera and light:
    locshade-replay pick assets/static/spot.glb --frame 0 --screen 0.5,0.5
  The same on a log's camera, lights and strokes (offsets included), as JSON for scripts:
    locshade-replay pick assets/CesiumMan/CesiumMan.gltf --log strokes/cesiumman-animated.json --frame 24 --screen 0.5,0.45 --json

The screen position is (u, v) in [0, 1] from the image's top-left corner, as a stroke's
{"screen": [u, v]} sample; --size must match the replay's (its aspect shapes the ray).
Exit codes: 0 (also when the ray hits nothing: "hit": false), 2 invalid input, 1 other failure.)";

glm::dvec2 parseScreen(const std::string& text) {
  double u = 0, v = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%c", &u, &v, &extra) != 2)
    throw Error(
        "--screen: expected U,V such as 0.5,0.4 (each in [0, 1], from the top-left "
        "corner), got '" +
        text + "'");
  return {u, v};
}

// A JSON string to paste into a log: every character past ASCII escaped, so
// it is also safe to print.
std::string pasteable(const std::string& text) {
  return nlohmann::json(text).dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
}

void printHuman(const replay::PickResult& r) {
  std::printf("frame %d (the shot has %d), screen (%g, %g), %s camera at (%g, %g, %g)\n", r.frame,
              r.frameCount, r.uv.x, r.uv.y, r.cameraSource.c_str(), r.camera.eye.x, r.camera.eye.y,
              r.camera.eye.z);
  if (!r.hit) {
    std::printf("no surface: the ray through (%g, %g) misses every primitive at frame %d\n", r.uv.x,
                r.uv.y, r.frame);
    return;
  }
  // Names from the scene, quoted and escaped (text.h): a terminal obeys what they hold.
  std::printf("target: %s (node %s, mesh %s)\n",
              r.target.empty() ? "(none selects this primitive by name)" : quote(r.target).c_str(),
              quote(r.node).c_str(), quote(r.mesh).c_str());
  std::printf("triangle %u, barycentric (%.6f, %.6f, %.6f), nearest vertex %u\n", r.triangle,
              r.barycentric.x, r.barycentric.y, r.barycentric.z, r.nearestVertex);
  std::printf("world point (%.6g, %.6g, %.6g)\n", r.position.x, r.position.y, r.position.z);
  for (const replay::PickedLight& l : r.lights) {
    const double diffuse = l.lDotN + l.diffuseOffset, specular = l.hDotN + l.specularOffset;
    std::printf(
        "light %d: L.N %.4f + offset %.4f = %.4f (%s, threshold %g); H.N %.4f + offset "
        "%.4f = %.4f (%s, threshold %g)\n",
        l.light, l.lDotN, l.diffuseOffset, diffuse, diffuse >= r.threshold ? "lit" : "shade",
        r.threshold, l.hDotN, l.specularOffset, specular,
        specular >= r.specularThreshold ? "highlight" : "no highlight", r.specularThreshold);
  }
  std::printf("sample to paste into a stroke's \"samples\"%s:\n  %s\n",
              r.target.empty() ? "" : (" (with \"target\": " + pasteable(r.target) + ")").c_str(),
              r.sampleJson().c_str());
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
  std::string scene, log, screen, size = "1280x720";
  bool json = false;
  app.add_option("SCENE", scene, "glTF scene (.gltf or .glb)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--log", log, "a stroke log: its camera, lights and strokes (default: none)")
      ->check(CLI::ExistingFile);
  app.add_option("--frame", options.frame, "the frame (as a stroke's \"frame\")")->default_str("0");
  app.add_option("--screen", screen, "U,V in [0, 1] from the image's top-left corner")->required();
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
    options.uv = parseScreen(screen);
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
