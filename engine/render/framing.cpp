#include "render/framing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "scene/scene.h"

namespace locshade::render {
namespace {

bool isRigged(const scene::Scene& scene) {
  return std::any_of(scene.instances.begin(), scene.instances.end(),
                     [&](const scene::Instance& i) { return scene::isSkinnedInstance(scene, i); });
}

// The value below which `fraction` of the total weight lies; `values` holds
// (coordinate, weight) pairs sorted by coordinate.
double weightedQuantile(const std::vector<std::pair<double, double>>& values, double total,
                        double fraction) {
  double sum = 0.0;
  for (const auto& [value, weight] : values) {
    sum += weight;
    if (sum >= fraction * total) return value;
  }
  return values.back().first;
}

struct WeightedVertex {
  glm::dvec3 position;
  double weight;  // a third of the area of its triangles
};

std::vector<WeightedVertex> weightedVertices(const scene::Scene& scene, const scene::Pose& pose) {
  std::vector<WeightedVertex> out;
  for (const scene::Instance& instance : scene.instances) {
    const std::vector<glm::dvec3> p = scene::deformReference(scene, pose, instance).positions;
    const std::vector<std::uint32_t>& indices = scene.primitive(instance).indices;
    std::vector<double> weight(p.size(), 0.0);
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
      const glm::dvec3 &a = p[indices[t]], &b = p[indices[t + 1]], &c = p[indices[t + 2]];
      const double third = glm::length(glm::cross(b - a, c - a)) / 6.0;
      if (!std::isfinite(third)) continue;
      for (std::size_t k = 0; k < 3; ++k) weight[indices[t + k]] += third;
    }
    for (std::size_t v = 0; v < p.size(); ++v)
      if (weight[v] > 0.0) out.push_back({p[v], weight[v]});
  }
  return out;
}

scene::Bounds trimmedBox(const std::vector<WeightedVertex>& vertices, const scene::Bounds& bounds) {
  double total = 0.0;
  for (const WeightedVertex& v : vertices) total += v.weight;
  scene::Bounds box;
  std::vector<std::pair<double, double>> axis(vertices.size());
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < vertices.size(); ++i)
      axis[i] = {vertices[i].position[a], vertices[i].weight};
    std::sort(axis.begin(), axis.end());
    const double lo = weightedQuantile(axis, total, kFramingQuantile);
    const double hi = weightedQuantile(axis, total, 1.0 - kFramingQuantile);
    const double slack = kFramingSlack * (hi - lo);
    box.min[a] = std::max(bounds.min[a], lo - slack);
    box.max[a] = std::min(bounds.max[a], hi + slack);
  }
  return box;
}

bool inside(const glm::dvec3& p, const scene::Bounds& box) {
  return glm::all(glm::greaterThanEqual(p, box.min)) && glm::all(glm::lessThanEqual(p, box.max));
}

}  // namespace

UpChoice chooseUpAxis(const scene::Scene& scene, const scene::Bounds& bounds) {
  if (isRigged(scene)) return {UpAxis::Y, "glTF's +Y: the scene is rigged"};
  if (!scene.animations.empty()) return {UpAxis::Y, "glTF's +Y: the scene is animated"};
  const glm::dvec3 e = bounds.max - bounds.min;
  char ratio[32];
  std::snprintf(ratio, sizeof ratio, "%.2f", e.y > 0.0 ? e.z / e.y : 0.0);
  if (e.z >= kZUpRatio * e.y && e.z >= e.x && e.z > 0.0)
    return {UpAxis::Z, std::string("+Z: a static scene tallest along Z (Z/Y ") + ratio +
                           " >= 1.25), as converters that keep Z up write it"};
  return {UpAxis::Y, std::string("glTF's +Y: a static scene with Z/Y ") + ratio + " < 1.25"};
}

Framing frameSubject(const scene::Scene& scene, const scene::Pose& pose,
                     const scene::Bounds& bounds, double aspect, UpAxis up) {
  const std::vector<WeightedVertex> vertices = weightedVertices(scene, pose);
  Framing framing;
  framing.box = vertices.empty() ? bounds : trimmedBox(vertices, bounds);
  const glm::dvec3 centre = framing.box.centre();
  const double yfov = 0.6108652382;  // the default camera's 35 degrees (CameraState)
  const double tanV = std::tan(0.5 * yfov), tanH = tanV * aspect;
  // A point at `across`, `tall` from the view axis and `near` towards the
  // camera from the centre is in view from distance d when
  // |tall| <= tanV (d - near) and |across| <= tanH (d - near).
  const auto need = [&](double across, double tall, double near) {
    return kFramingMargin * std::max(std::abs(tall) / tanV, std::abs(across) / tanH) + near;
  };
  double distance = 0.0;
  const auto fit = [&](const glm::dvec3& p) {
    const glm::dvec3 r = p - centre;
    distance = std::max(distance, up == UpAxis::Z ? need(r.x, r.z, -r.y) : need(r.x, r.y, r.z));
  };
  for (const WeightedVertex& v : vertices)
    if (inside(v.position, framing.box)) fit(v.position);
  if (vertices.empty())
    for (int corner = 0; corner < 8; ++corner)
      fit({corner & 1 ? bounds.max.x : bounds.min.x, corner & 2 ? bounds.max.y : bounds.min.y,
           corner & 4 ? bounds.max.z : bounds.min.z});
  framing.distance = distance > 0.0 ? distance : 1.0;  // a point: any distance frames it
  return framing;
}

}  // namespace locshade::render
