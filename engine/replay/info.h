#pragma once
// What a scene holds and how a replay sees it (`locshade-replay info`, the
// "scene" object of report.json, the painter's state): its targets with
// their counts and how fine their meshes are, morph targets, clips, lights
// and cameras, the frame-0 bounds, the up axis and camera a replay uses and
// why, and what the loader computed. CPU only: nothing here needs a device.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edit/stroke_log.h"
#include "render/view.h"
#include "scene/scene.h"
#include "session/shot.h"

namespace locshade::replay {

// One drawable (a primitive of a mesh node).
struct TargetInfo {
  std::size_t instance = 0;
  std::string target;  // the name a stroke's "target" selects it by; "" : none does
  std::string node, mesh;
  int primitive = 0;
  std::size_t vertices = 0, triangles = 0;
  bool skinned = false;
  std::vector<std::string> morphTargets;  // names, or "target N" where the mesh names none
  bool normalsComputed = false;           // no NORMAL in the file: area-weighted normals
  // Frame 0, scene units: the median edge of the welded mesh; the smallest
  // radius that reaches a vertex from any point of it (mesh::coverRadius);
  // its longest triangle edge (a radius this long reaches all three corners
  // of the triangle under any point).
  double medianEdge = 0.0, coverRadius = 0.0, longestEdge = 0.0;
};

struct ClipInfo {
  int index = 0;
  std::string name;
  double duration = 0.0;  // seconds
  int frames = 0;         // at the log's fps: floor(duration * fps) + 1
};

struct SceneInfo {
  std::filesystem::path scene;
  std::vector<TargetInfo> targets;
  std::vector<ClipInfo> clips;
  int clip = -1;           // the clip played, -1: none
  std::string clipReason;  // "the log's \"animation\"", ...
  double fps = 24.0;
  int frameCount = 1;                             // frames of the shot
  std::vector<std::string> expressions;           // the scene's morph targets (Shot::morphTargets)
  std::size_t sceneLights = 0, sceneCameras = 0;  // KHR_lights_punctual lights, cameras
  std::string lightSource, cameraSource;          // "log", "scene" or "default"
  std::string cameraReason;                       // why this camera, in words
  render::CameraState camera;                     // at frame 0
  std::vector<render::LightState> lights;         // at frame 0
  std::string upAxis;                             // of the default camera: "y" or "z"
  std::string upReason;
  scene::Bounds bounds;                  // all of frame 0
  std::optional<scene::Bounds> framing;  // what the default camera frames (when it is used)
  double diagonal = 0.0;
  std::string units;        // the log's: "diagonal" or "scene"
  double lengthUnit = 1.0;  // scene units per log length unit
  // Over every target: the median edge, the largest cover radius, scene units.
  double medianEdge = 0.0, coverRadius = 0.0;
  std::vector<std::string> computed;  // what the loader made up: "normals of \"fox\"", ...
};

// The facts of `shot` (its scene and log). Poses frame 0 on the CPU.
SceneInfo describeScene(const session::Shot& shot);

// What `info` opens: a scene, a log (default: an empty one), the options of
// a replay that change what it sees.
struct InfoOptions {
  std::filesystem::path scene;
  std::optional<std::filesystem::path> strokes;
  std::optional<std::string> animation;  // --animation (session::withAnimation)
  std::optional<render::UpAxis> up;
  std::uint32_t width = 1280, height = 720;  // the aspect the default camera frames
};
// Throws locshade::Error on an invalid scene, log or option.
SceneInfo inspect(const InfoOptions& options);

// As JSON (docs/report-json.md, "scene"; `info --json`; the painter's
// "scene_info"): lengths in scene units and as fractions of the frame-0
// diagonal (a log's units with "units": "diagonal").
nlohmann::ordered_json sceneInfoJson(const SceneInfo& info);

}  // namespace locshade::replay
