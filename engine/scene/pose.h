#pragma once
// Posing a scene at a time: animation sampling (LINEAR, STEP, CUBICSPLINE on
// translation, rotation, scale and morph weights) and the node hierarchy.
#include <span>
#include <vector>

#include "scene/scene.h"

namespace locshade::scene {

// The scene's nodes at one instant.
struct Pose {
  std::vector<glm::mat4> local;  // per node, after animation
  std::vector<glm::mat4> world;  // per node: parent's world * local
  // Per node: the morph weights in effect (animated, else the node's, else
  // the mesh's defaults); empty for nodes without a mesh.
  std::vector<std::vector<float>> weights;
};

// Poses `scene` at `time` seconds of animation `animation` (-1: the rest
// pose). Each sampler is held at its first and last key outside its range.
// Rotations are normalised after interpolation.
Pose evaluatePose(const Scene& scene, int animation, double time);

// Frame f of an animation played at `fps` is time f / fps (the stroke log's
// convention).
inline double frameTime(int frame, double fps) {
  return static_cast<double>(frame) / fps;
}

// Samples one sampler at `time` into `out` (sampler.components floats),
// component by component: LINEAR lerps, STEP holds the key at or before
// `time`, CUBICSPLINE evaluates the Hermite curve with tangents scaled by the
// key interval. Outside [input.front(), input.back()] the end values hold.
// Rotations need sampleRotation (LINEAR rotations slerp).
void sampleSampler(const Sampler& sampler, double time, std::span<float> out);

// Samples a rotation sampler (4 components, x, y, z, w) at `time`: LINEAR
// slerps along the shorter arc, STEP and CUBICSPLINE as sampleSampler; the
// result is normalised.
glm::dquat sampleRotation(const Sampler& sampler, double time);

// glTF skinning: jointMatrix[j] = world(joint j) * inverseBind[j]. The skinned
// mesh node's own transform is ignored, as glTF requires.
std::vector<glm::mat4> jointMatrices(const Scene& scene, const Pose& pose, int skin);

// Whether an instance is drawn skinned: its node has a skin and its
// primitive has JOINTS_0 / WEIGHTS_0.
bool isSkinnedInstance(const Scene& scene, const Instance& instance);

// The model matrix of an instance: its node's world matrix, or identity for a
// skinned instance (the joint matrices carry it to world space).
glm::mat4 instanceMatrix(const Scene& scene, const Pose& pose, const Instance& instance);

}  // namespace locshade::scene
