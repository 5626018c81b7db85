#pragma once
// Small triangle meshes that tests build in memory: a plane grid and a UV
// sphere, with the seams and repeated vertices real glTF exports have.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>

namespace locshade::testing {

// Positions (one per glTF vertex) and a triangle list indexing them.
struct TestMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices;
  std::size_t triangleCount() const { return indices.size() / 3; }
};

// (nx + 1) × (ny + 1) vertices at ((i − ox)·h, (j − oy)·h, z), vertex
// j·(nx + 1) + i; each quad split along its (i, j)–(i + 1, j + 1) diagonal.
inline TestMesh grid(int nx, int ny, double h, int ox, int oy, float z = 0.0f) {
  TestMesh m;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      m.positions.emplace_back(static_cast<float>((i - ox) * h), static_cast<float>((j - oy) * h),
                               z);
    }
  }
  const auto row = static_cast<std::uint32_t>(nx + 1);
  for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(ny); ++j) {
    for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(nx); ++i) {
      const std::uint32_t a = j * row + i, b = a + 1, c = a + row + 1, d = a + row;
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  }
  return m;
}

// Appends `other`'s vertices after `m`'s and its triangles, re-indexed.
inline void append(TestMesh& m, const TestMesh& other) {
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  m.positions.insert(m.positions.end(), other.positions.begin(), other.positions.end());
  for (const std::uint32_t i : other.indices) m.indices.push_back(base + i);
}

// UV sphere of radius 1: (rings + 1) rows of (segments + 1) vertices, row i
// at polar angle π·i / rings from +y. The last column repeats the first (a
// UV seam) and each pole row repeats the pole, so the cap quads give one
// zero-area triangle each.
inline TestMesh uvSphere(int rings, int segments) {
  TestMesh m;
  for (int i = 0; i <= rings; ++i) {
    const double theta = std::numbers::pi * i / rings;
    for (int j = 0; j <= segments; ++j) {
      const double phi = 2.0 * std::numbers::pi * (j % segments) / segments;
      if (i == 0 || i == rings) {
        m.positions.emplace_back(0.0f, i == 0 ? 1.0f : -1.0f, 0.0f);
      } else {
        m.positions.emplace_back(std::sin(theta) * std::cos(phi), std::cos(theta),
                                 std::sin(theta) * std::sin(phi));
      }
    }
  }
  const auto row = static_cast<std::uint32_t>(segments + 1);
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(rings); ++i) {
    for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(segments); ++j) {
      const std::uint32_t a = i * row + j, b = a + row, c = b + 1, d = a + 1;
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  }
  return m;
}

}  // namespace locshade::testing
