#include "bust_cases.h"

#include <algorithm>
#include <cmath>

#include "bench_meshes.h"
#include "scene/load.h"

namespace locshade::bench {
namespace {

edit::StrokeLog headerWithLight(glm::dvec3 travels) {
  edit::StrokeLog log;
  log.units = edit::Units::World;
  edit::LightSpec light;
  light.value = travels;
  log.lights = std::vector<edit::LightSpec>{light};
  return log;
}

}  // namespace

std::vector<glm::dvec3> segment(glm::dvec3 a, glm::dvec3 b, double spacing) {
  const int n = std::max(2, static_cast<int>(std::ceil(glm::length(b - a) / spacing)) + 1);
  std::vector<glm::dvec3> out;
  for (int k = 0; k < n; ++k) out.push_back(a + (b - a) * (double(k) / double(n - 1)));
  return out;
}

BustCase leeBust(const std::filesystem::path& sourceDir, std::size_t minVertices,
                 std::string name) {
  // The light of the sample logs on LeePerrySmith (strokes/lee-*.json); the
  // stroke runs down the shaded cheek, where L.N is 0.25-0.45.
  BustCase c;
  c.name = std::move(name);
  c.scene = subdividedScene(sourceDir / "assets/LeePerrySmith/LeePerrySmith.glb", minVertices,
                            SubdividedNormals::Interpolate);
  c.header = headerWithLight({0.55, -0.45, -0.7});
  c.path = segment({0.8, 1.6, 1.8}, {0.8, 0.6, 1.9}, 0.1);
  c.radiusGuess = 0.3;
  return c;
}

std::vector<BustCase> bustCases(const std::filesystem::path& sourceDir,
                                const std::filesystem::path& nefertiti) {
  std::vector<BustCase> cases;
  cases.push_back(leeBust(sourceDir, 30'000, "lee-x4"));
  if (std::filesystem::exists(nefertiti)) {
    // Light from the front left; the stroke runs down the shaded side of the
    // face (the bust is about 240 x 360 x 495 units).
    BustCase c;
    c.name = "nefertiti";
    c.scene = scene::load(nefertiti);
    c.header = headerWithLight(-glm::normalize(glm::dvec3(0.8, 0.2, 0.6)));
    c.path = segment({-60, 60, 120}, {-60, -20, 120}, 10.0);
    c.radiusGuess = 20.0;
    cases.push_back(std::move(c));
  }
  return cases;
}

}  // namespace locshade::bench
