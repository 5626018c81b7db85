#pragma once
// What the default camera frames and which way is up when neither the
// stroke log nor the scene has a camera: the stroke-log spec's "Defaults"
// (docs/stroke-log.md), decided once per shot from the frame-0 pose.
#include <string>

#include "scene/pose.h"
#include "scene/reference.h"

namespace locshade::render {

// Which way is up in a scene with no camera of its own.
enum class UpAxis { Y, Z };

// The rule, with the reason in words for `info` and the summary. glTF is
// +Y up (the spec), and a rigged or animated asset is made for glTF players,
// so it is +Y. Only a static scene (no skin, no animation) may be taken as
// +Z up: a converter that leaves Z up (OBJ, CAD, trimesh) is the usual
// source, and such a scene is then tallest along Z, kZUpRatio times its Y
// extent or more (and at least its X extent). 1.25 separates what was
// measured here: a Z-up bust (nefertiti) 1.37, the static Y-up assets at
// most 1.02. The Fox (Y-up, skinned, longer along Z than tall) is why a
// rigged or animated scene never guesses: by its bounds alone it would be
// Z up and seen from below.
inline constexpr double kZUpRatio = 1.25;
struct UpChoice {
  UpAxis axis = UpAxis::Y;
  std::string reason;  // "glTF's +Y: the scene is rigged", ...
};
UpChoice chooseUpAxis(const scene::Scene& scene, const scene::Bounds& bounds);

// Where the default camera stands: it looks along -Z (+Y up) or +Y (+Z up)
// at the centre of `box`, `distance` from it.
// - box: the frame-0 surface without far outliers. Per axis, the range
//   between the area-weighted kFramingQuantile and 1 - kFramingQuantile
//   quantiles of the posed vertices (each weighted by a third of the area of
//   its triangles), widened by kFramingSlack of that range on either side and
//   kept within the full frame-0 bounds. A figure's hair, fingers and feet
//   lie well inside the slack, so its box is its whole bounds; a small part
//   far away (a stray vertex, a prop left at a distance) falls outside.
// - distance: the nearest at which every vertex inside the box projects
//   within the field of view, vertically and horizontally at `aspect`, with
//   kFramingMargin to spare (the silhouette fitted, not a sphere or box
//   around it: a sphere left the Fox on 4 % of the frame, and the box of a
//   knight holding shields out in front left him small).
// A scene without area (points, degenerate triangles) frames its bounds.
inline constexpr double kFramingQuantile = 0.005;
inline constexpr double kFramingSlack = 0.1;
inline constexpr double kFramingMargin = 1.1;
struct Framing {
  scene::Bounds box;
  double distance = 1.0;
};
Framing frameSubject(const scene::Scene& scene, const scene::Pose& pose,
                     const scene::Bounds& bounds, double aspect, UpAxis up);

}  // namespace locshade::render
