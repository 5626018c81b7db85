// `locshade-replay info SCENE [--log L] [--json]`: what a scene holds and how
// a replay would see it, before a first stroke is written.
#include <cstdio>
#include <string>

#include "commands.h"
#include "common.h"
#include "replay/info.h"

namespace locshade::cli {
namespace {

const char* kInfoExamples = R"(Examples (from a clone of the repository):
  The bundled fox: its target, its three clips, the camera a replay would use and why:
    locshade-replay info assets/Fox/Fox.glb
  As a log and --animation would play it, as JSON (the "scene" object of report.json):
    locshade-replay info assets/Fox/Fox.glb --animation Walk --json

Lengths are in scene units, with the fraction of the frame-0 diagonal beside them (the unit of
a log's radius and band with "units": "diagonal"). An edit is per vertex, as in the paper: a stroke
changes a point of the surface only when the corners of its triangle lie within its radius.
Exit codes: 0, 2 invalid input, 1 other failure.
The guide: README.md, "Bring your own asset" (info -> render -> pick -> a log -> replay -> export).)";

std::string vec(const glm::dvec3& v) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.4g, %.4g, %.4g)", v.x, v.y, v.z);
  return text;
}

// "0.0123 (0.0071 of the diagonal)": scene units and "units": "diagonal".
std::string length(const replay::SceneInfo& info, double v) {
  char text[96];
  if (info.diagonal > 0.0)
    std::snprintf(text, sizeof text, "%.4g (%.3g of the diagonal)", v, v / info.diagonal);
  else
    std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

std::string quoted(const std::string& s) {
  return "\"" + s + "\"";
}

void printTargets(const replay::SceneInfo& info) {
  std::printf("targets (a stroke's \"target\" names one):\n");
  for (const replay::TargetInfo& t : info.targets) {
    std::string morphs;
    for (const std::string& m : t.morphTargets) morphs += (morphs.empty() ? "" : ", ") + quoted(m);
    std::printf("  %s (node %s, mesh %s%s): %zu vertices, %zu triangles%s%s%s\n",
                t.target.empty() ? "(no name selects it)" : quoted(t.target).c_str(),
                quoted(t.node).c_str(), quoted(t.mesh).c_str(),
                t.primitive ? (", primitive " + std::to_string(t.primitive)).c_str() : "",
                t.vertices, t.triangles, t.skinned ? ", skinned" : "",
                morphs.empty() ? "" : (", morph targets " + morphs).c_str(),
                t.normalsComputed ? ", normals computed" : "");
    std::printf("    edges: median %s; a vertex within %s of any point; longest %s\n",
                length(info, t.medianEdge).c_str(), length(info, t.coverRadius).c_str(),
                length(info, t.longestEdge).c_str());
  }
}

void printClips(const replay::SceneInfo& info) {
  if (info.clips.empty()) {
    std::printf("clips: none (a static scene: the shot lasts %d frame(s) at %g fps)\n",
                info.frameCount, info.fps);
    return;
  }
  std::printf("clips (--animation NAME|INDEX, or the log's \"animation\"), frames at %g fps:\n",
              info.fps);
  for (const replay::ClipInfo& c : info.clips)
    std::printf("  %s %2d %-24s %7.3f s, %5d frames%s\n", c.index == info.clip ? "*" : " ", c.index,
                quoted(c.name).c_str(), c.duration, c.frames,
                c.index == info.clip ? ("   <- plays: " + info.clipReason).c_str() : "");
}

void printView(const replay::SceneInfo& info) {
  std::printf("lights: %zu in the scene; frame 0 is shaded by %s:\n", info.sceneLights,
              info.lightSource == "log" ? "the log's \"lights\""
              : info.lightSource == "scene"
                  ? "the scene's"
                  : "the default key light (from the camera's upper left)");
  for (const render::LightState& l : info.lights)
    std::printf("  %s\n", l.type == render::LightState::Type::Directional
                              ? ("directional, travelling " + vec(l.direction)).c_str()
                              : ("at " + vec(l.position)).c_str());
  std::printf("cameras: %zu in the scene; a replay uses %s\n", info.sceneCameras,
              info.cameraReason.c_str());
  std::printf("  eye %s, target %s, up %s, yfov %.4g degrees\n", vec(info.camera.eye).c_str(),
              vec(info.camera.target).c_str(), vec(info.camera.up).c_str(),
              info.camera.yfov * 180.0 / M_PI);
  std::printf("up axis: %s: %s\n", info.upAxis.c_str(), info.upReason.c_str());
}

void printHuman(const replay::SceneInfo& info) {
  std::printf(
      "%s: %zu target(s), %zu clip(s), %zu morph target(s); the shot: %d frame(s) at %g "
      "fps\n",
      info.scene.string().c_str(), info.targets.size(), info.clips.size(), info.expressions.size(),
      info.frameCount, info.fps);
  printTargets(info);
  std::string morphs;
  for (const std::string& m : info.expressions) morphs += (morphs.empty() ? "" : ", ") + quoted(m);
  std::printf("morph targets (a log's \"expressions\", an expression key): %s\n",
              morphs.empty() ? "none" : morphs.c_str());
  printClips(info);
  printView(info);
  std::printf(
      "bounds at frame 0: min %s, max %s, diagonal %.4g (the unit of \"units\": "
      "\"diagonal\")\n",
      vec(info.bounds.min).c_str(), vec(info.bounds.max).c_str(), info.diagonal);
  if (info.framing &&
      (info.framing->min != info.bounds.min || info.framing->max != info.bounds.max))
    std::printf("  the default camera frames min %s, max %s (far outliers left out)\n",
                vec(info.framing->min).c_str(), vec(info.framing->max).c_str());
  const replay::TargetInfo* coarsest = nullptr;
  for (const replay::TargetInfo& t : info.targets)
    if (!coarsest || t.coverRadius > coarsest->coverRadius) coarsest = &t;
  std::printf(
      "brush sizes: an edit is per vertex, so a stroke changes a point only when the corners of "
      "its triangle lie within the radius: median edge %s; every point has a vertex within %s%s "
      "(a smaller radius can paint no vertex at all)\n",
      length(info, info.medianEdge).c_str(), length(info, info.coverRadius).c_str(),
      coarsest && info.targets.size() > 1
          ? (" on the coarsest target, " +
             quoted(coarsest->target.empty() ? coarsest->node : coarsest->target) +
             "; each target's is above")
                .c_str()
          : "");
  std::string computed;
  for (const std::string& c : info.computed) computed += (computed.empty() ? "" : "; ") + c;
  std::printf("computed on load: %s; tangents: not used (the toon shading needs none)\n",
              computed.empty() ? "nothing" : computed.c_str());
}

}  // namespace

int runInfoCommand(int argc, char** argv) {
  CLI::App app{
      "locshade-replay info: what a scene holds and how a replay sees it: targets with their "
      "vertex\nand triangle counts and edge lengths, morph targets, clips, lights and cameras, "
      "the frame-0\nbounds, the up axis and camera a replay uses and why, what the loader "
      "computed.",
      "locshade-replay info"};
  app.footer(kInfoExamples);
  replay::InfoOptions options;
  std::string scene, log, animation, up = "auto", size = "1280x720";
  bool json = false;
  app.add_option("SCENE", scene, "glTF scene (.gltf or .glb)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--log", log, "a stroke log: its clip, camera, lights and units (default: none)")
      ->check(CLI::ExistingFile);
  app.add_option("--animation", animation,
                 "the clip to play, by name or index (as locshade-replay --animation)");
  app.add_option("--up", up, "the default camera's up axis: auto, y or z (as locshade-replay)")
      ->default_str("auto");
  app.add_option("--size", size, "the replay's image size (its aspect frames the default camera)")
      ->default_str("1280x720");
  app.add_flag("--json", json, "print one JSON object (report.json's \"scene\")");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return handleParseError(app, e);
  }
  return guarded([&] {
    options.scene = scene;
    if (!log.empty()) options.strokes = log;
    if (!animation.empty()) options.animation = animation;
    options.up = parseUpAxis(up);
    parseSize(size, options.width, options.height);
    if (options.width == 0 || options.height == 0)
      throw Error("--size: width and height must be at least 1, got '" + size + "'");
    const replay::SceneInfo info = replay::inspect(options);
    if (json)
      std::fputs((replay::sceneInfoJson(info).dump(2) + "\n").c_str(), stdout);
    else
      printHuman(info);
    return kExitOk;
  });
}

}  // namespace locshade::cli
