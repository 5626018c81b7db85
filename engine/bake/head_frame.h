#pragma once
// The head's frame of a face map (docs/face-map.md, "The head's frame"):
// where the face looks, which way is up, and the light's elevation the sweep
// keeps. Face shaders measure the key light's angle in this frame: the angle
// between forward and the light's direction projected on the plane through
// forward and right, and mirror the lookup for the other side. Plain fp64
// geometry; the bake (bake/face_map.h) decides where the vectors come from.
#include <optional>
#include <span>
#include <string>

#include <glm/glm.hpp>

namespace locshade::bake {

struct HeadFrame {
  glm::dvec3 forward{0.0, 0.0, 1.0};  // unit: where the face looks
  glm::dvec3 up{0.0, 1.0, 0.0};       // unit, orthogonal to forward
  glm::dvec3 right{-1.0, 0.0, 0.0};   // the head's own right: forward x up
  // Radians: the height of the swept light above the plane of forward and
  // right (0: horizontal).
  double elevation = 0.0;
  std::string forwardFrom, upFrom;  // where each came from, for the report and metadata
};

// `forward` and `up` made an orthonormal frame: up as given (normalised),
// forward projected off it (normalised), right = forward x up. nullopt when
// either is not finite or forward lies within about 3 degrees of up.
std::optional<HeadFrame> orthonormalFrame(glm::dvec3 forward, glm::dvec3 up);

// The unit vector towards the light at `angle` radians from forward, round
// to the head's right (side +1) or left (-1), `elevation` radians above the
// plane of forward and right.
glm::dvec3 towardsLight(const HeadFrame& head, double angle, int side, double elevation);

// The light's elevation above the head's horizontal plane (radians) of the
// unit vector `towards` (towards the light).
double elevationOf(const HeadFrame& head, glm::dvec3 towards);

// The unit normal of the least-squares plane through the tips of `points`
// (unit vectors), signed so that dot(normal, hint) >= 0 (when they are
// perpendicular, so that the points lie on its positive side); nullopt for
// fewer than 3 points or points on (nearly) one line or one point.
std::optional<glm::dvec3> planeNormal(std::span<const glm::dvec3> points, glm::dvec3 hint);

}  // namespace locshade::bake
