#pragma once
// Large strokes on dense busts, the kind of surface artists paint (scans
// whose normals are rougher than the benchmark's sphere): a broad light
// stroke of |D| about kBustStrokeD on
// - "lee-x4": assets/LeePerrySmith midpoint-subdivided once (normals
//   interpolated, so it shades as the scan does), about 36k glTF vertices,
//   built in memory from the repository's own asset;
// - "nefertiti": the team's 50k-vertex bust read by path when present (not
//   bundled: its source states no licence).
// Each comes static and with the frame benchmark's two-joint bend
// (bench_meshes.h, bentScene), so a stroke on a new frame deforms, shades
// and indexes the whole mesh again. The stroke's samples are surface points
// (triangle + barycentric) found on the rest pose, so it lands on the same
// surface at every frame.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "edit/stroke_log.h"
#include "scene/scene.h"

namespace locshade::bench {

inline constexpr std::size_t kBustStrokeD = 22'318;  // as the full-fidelity stroke
inline constexpr int kBustFrames = 48;               // the bent busts' animation, at 24 fps

struct BustCase {
  std::string name;
  scene::Scene scene;      // static
  edit::StrokeLog header;  // camera, light, units (world); no strokes
  // The centreline to place the stroke along: world points on the rest pose,
  // which the editor snaps to the surface.
  std::vector<glm::dvec3> path;
  double radiusGuess = 0.0;  // a first radius for the |D| search (scene units)
};

// The busts that can be built here: lee-x4 always, nefertiti when `nefertiti`
// exists.
std::vector<BustCase> bustCases(const std::filesystem::path& sourceDir,
                                const std::filesystem::path& nefertiti);

// LeePerrySmith midpoint-subdivided until it has at least `minVertices` glTF
// vertices (normals interpolated), with lee-x4's light, path and radius guess.
BustCase leeBust(const std::filesystem::path& sourceDir, std::size_t minVertices, std::string name);

// Points from a to b, one per `spacing` of length (at least 2).
std::vector<glm::dvec3> segment(glm::dvec3 a, glm::dvec3 b, double spacing);

}  // namespace locshade::bench
