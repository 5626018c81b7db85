#pragma once
// `locshade-replay pick`: what lies under a screen position at a frame, so a
// user can write a stroke log without guessing coordinates. It opens the
// scene with a log's camera, lights and strokes (or the defaults), casts the
// ray the replay would cast for a screen sample, and reports the surface
// point as a ready-to-paste {"triangle", "barycentric"} sample with the
// target name that finds it again, and the shading there.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "gpu/context.h"
#include "render/view.h"
#include "session/session.h"

namespace locshade::replay {

struct PickOptions {
  std::filesystem::path scene;
  std::optional<std::filesystem::path> strokes;  // camera, lights, strokes; none: the defaults
  std::optional<std::string> animation;          // --animation (session::withAnimation)
  std::optional<render::UpAxis> up;              // --up, as the replay's
  int frame = 0;
  // [0, 1]², from the image's top-left corner: one point, or the points of
  // one stroke in painting order.
  std::vector<glm::dvec2> uvs{glm::dvec2(0.5)};
  std::uint32_t width = 1280;  // the image whose aspect screen samples use
  std::uint32_t height = 720;
  std::string device;
  gpu::Validation validation = gpu::Validation::Off;
};

// The shading at the picked point of one light (session::PointShading).
using PickedLight = session::PointShading;

// What lies under one screen point.
struct PointPick {
  glm::dvec2 uv{0.0};
  bool hit = false;
  // When hit:
  std::size_t instance = 0;
  std::string target;  // a node or mesh name that selects this primitive; empty: none does
  std::string node, mesh;
  std::uint32_t triangle = 0;
  glm::dvec3 barycentric{0.0};
  std::uint32_t nearestVertex = 0;  // the triangle's corner nearest the point (glTF index)
  glm::dvec3 position{0.0};         // world space at the frame
  std::vector<PickedLight> lights;
  // The sample as stroke-log JSON, {"triangle": t, "barycentric": [u, v, w]},
  // numbers written so that they read back exactly.
  std::string sampleJson() const;
};

struct PickResult {
  int frame = 0;
  int frameCount = 1;              // frames of the shot (a later frame holds the last pose)
  render::CameraState camera;      // the camera the rays were cast from
  std::string cameraSource;        // "log", "scene" or "default"
  double threshold = 0.5;          // d0, for reading L·N + offset
  double specularThreshold = 0.9;  // for H·N + offset
  std::vector<PointPick> points;   // one per screen point, in order
  // The points as one stroke's samples: those on the primitive the first
  // hit lies on (a stroke paints one), in order; the others are warned about.
  std::string strokeTarget;
  std::vector<std::size_t> strokePoints;  // indices into points
  std::vector<std::string> warnings;
  // The stroke's "samples" array as JSON, one sample per line.
  std::string samplesJson() const;
  // The whole result as one JSON object (`pick --json`): the first point's
  // fields at the top level (as with one point), "points" with every point,
  // "stroke" with the target and samples.
  std::string json() const;
};

// Throws locshade::Error on an invalid scene, log or option (Kind::InvalidInput,
// naming the file and field); a ray that hits nothing is a point with hit = false.
PickResult pick(const PickOptions& options);

}  // namespace locshade::replay
