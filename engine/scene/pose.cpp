#include "scene/pose.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>

#include "error.h"

namespace locshade::scene {
namespace {

using Interpolation = Sampler::Interpolation;

std::size_t toIndex(int i) {
  assert(i >= 0);
  return static_cast<std::size_t>(i);
}

// Where `time` falls among the keys: between keys k0 and k1 at fraction s of
// the interval td. k0 == k1 (s = td = 0) when the time is held at an end.
struct KeySpan {
  std::size_t k0 = 0;
  std::size_t k1 = 0;
  double s = 0.0;
  double td = 0.0;
};

KeySpan locate(const std::vector<float>& input, double time) {
  assert(!input.empty());
  const std::size_t n = input.size();
  if (n == 1 || !(time > static_cast<double>(input.front()))) return {};
  if (time >= static_cast<double>(input.back())) return {n - 1, n - 1, 0.0, 0.0};
  // first key strictly after `time`; the one before it is at or before it
  const auto after = std::upper_bound(input.begin(), input.end(), time, [](double t, float key) {
    return t < static_cast<double>(key);
  });
  const auto k1 = static_cast<std::size_t>(after - input.begin());
  const std::size_t k0 = k1 - 1;
  const double t0 = static_cast<double>(input[k0]);
  const double td = static_cast<double>(input[k1]) - t0;
  return {k0, k1, (time - t0) / td, td};
}

// Component c of key k: for CUBICSPLINE, part 0 is the in-tangent, 1 the
// value and 2 the out-tangent; other interpolations have only the value.
double keyValue(const Sampler& sampler, std::size_t k, int part, std::size_t c) {
  const auto components = toIndex(sampler.components);
  const std::size_t element =
      sampler.interpolation == Interpolation::CubicSpline ? 3 * k + toIndex(part) : k;
  return static_cast<double>(sampler.values[element * components + c]);
}

// sampleSampler in double, before any normalisation.
void sampleComponents(const Sampler& sampler, double time, std::span<double> out) {
  assert(sampler.components > 0 && out.size() == toIndex(sampler.components));
  assert(sampler.values.size() ==
         sampler.input.size() * out.size() *
             (sampler.interpolation == Interpolation::CubicSpline ? 3u : 1u));
  assert(!std::isnan(time));
  const KeySpan span = locate(sampler.input, time);
  const int valuePart = sampler.interpolation == Interpolation::CubicSpline ? 1 : 0;
  for (std::size_t c = 0; c < out.size(); ++c) {
    const double v0 = keyValue(sampler, span.k0, valuePart, c);
    if (span.k0 == span.k1 || sampler.interpolation == Interpolation::Step) {
      out[c] = v0;
      continue;
    }
    const double v1 = keyValue(sampler, span.k1, valuePart, c);
    const double s = span.s;
    if (sampler.interpolation == Interpolation::Linear) {
      out[c] = (1.0 - s) * v0 + s * v1;
      continue;
    }
    // glTF Appendix C: Hermite with b_k = out-tangent of k0, a_k+1 = in-tangent of k1
    const double outTangent = span.td * keyValue(sampler, span.k0, 2, c);
    const double inTangent = span.td * keyValue(sampler, span.k1, 0, c);
    const double s2 = s * s;
    const double s3 = s2 * s;
    out[c] = (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * outTangent + (-2 * s3 + 3 * s2) * v1 +
             (s3 - s2) * inTangent;
  }
}

// A unit quaternion, or identity for a zero one.
glm::dquat normalizedOrIdentity(const glm::dquat& q) {
  const double len = std::sqrt(glm::dot(q, q));
  if (!(len > 0.0) || !std::isfinite(len)) return glm::dquat(1.0, 0.0, 0.0, 0.0);
  return q * (1.0 / len);
}

// Spherical interpolation along the shorter arc (glTF Appendix C).
glm::dquat slerpShortest(const glm::dquat& a, glm::dquat b, double s) {
  double d = glm::dot(a, b);
  if (d < 0.0) {
    b = -b;
    d = -d;
  }
  d = std::min(d, 1.0);
  const double theta = std::acos(d);
  const double sinTheta = std::sin(theta);
  if (sinTheta < 1e-9) return normalizedOrIdentity(a * (1.0 - s) + b * s);
  const double wa = std::sin((1.0 - s) * theta) / sinTheta;
  const double wb = std::sin(s * theta) / sinTheta;
  return normalizedOrIdentity(a * wa + b * wb);
}

glm::dquat rotationKey(const Sampler& sampler, std::size_t k) {
  const int part = sampler.interpolation == Interpolation::CubicSpline ? 1 : 0;
  // stored x, y, z, w; glm::dquat takes w first
  return normalizedOrIdentity(
      glm::dquat(keyValue(sampler, k, part, 3), keyValue(sampler, k, part, 0),
                 keyValue(sampler, k, part, 1), keyValue(sampler, k, part, 2)));
}

// A node's local TRS while the pose is built.
struct Trs {
  glm::dvec3 translation{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 scale{1.0};
};

glm::dmat4 trsMatrix(const Trs& trs) {
  glm::dmat4 m = glm::mat4_cast(trs.rotation);
  m[0] *= trs.scale.x;
  m[1] *= trs.scale.y;
  m[2] *= trs.scale.z;
  m[3] = glm::dvec4(trs.translation, 1.0);
  return m;
}

glm::dvec3 sampleVec3(const Sampler& sampler, double time) {
  assert(sampler.components == 3);
  double v[3];
  sampleComponents(sampler, time, v);
  return {v[0], v[1], v[2]};
}

// Overrides the animated paths of `trs` and fills `weights` for weight channels.
void applyAnimation(const Animation& animation, double time, std::vector<Trs>& trs,
                    std::vector<std::optional<std::vector<float>>>& weights) {
  for (const Channel& channel : animation.channels) {
    const Sampler& sampler = animation.samplers[toIndex(channel.sampler)];
    const std::size_t node = toIndex(channel.node);
    switch (channel.path) {
      case Channel::Path::Translation:
        trs[node].translation = sampleVec3(sampler, time);
        break;
      case Channel::Path::Rotation:
        trs[node].rotation = sampleRotation(sampler, time);
        break;
      case Channel::Path::Scale:
        trs[node].scale = sampleVec3(sampler, time);
        break;
      case Channel::Path::Weights: {
        std::vector<float> w(toIndex(sampler.components));
        sampleSampler(sampler, time, w);
        weights[node] = std::move(w);
        break;
      }
    }
  }
}

// World matrices from local ones, following Node::parent without recursion:
// each node's unresolved ancestors are collected, then resolved top down.
std::vector<glm::dmat4> worldMatrices(const Scene& scene, const std::vector<glm::dmat4>& local) {
  const std::size_t n = scene.nodes.size();
  std::vector<glm::dmat4> world(n);
  std::vector<char> done(n, 0);
  std::vector<std::size_t> chain;
  for (std::size_t start = 0; start < n; ++start) {
    chain.clear();
    for (int i = static_cast<int>(start); i >= 0 && !done[toIndex(i)];
         i = scene.nodes[toIndex(i)].parent) {
      assert(chain.size() < n && "node hierarchy has a cycle");
      chain.push_back(toIndex(i));
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const int parent = scene.nodes[*it].parent;
      world[*it] = parent < 0 ? local[*it] : world[toIndex(parent)] * local[*it];
      done[*it] = 1;
    }
  }
  return world;
}

std::size_t morphTargetCount(const Mesh& mesh) {
  std::size_t count = mesh.defaultWeights.size();
  for (const Primitive& p : mesh.primitives) count = std::max(count, p.targets.size());
  return count;
}

// Per node: animated weights, else the node's, else the mesh's defaults,
// padded with 0 (or cut) to the mesh's morph target count.
std::vector<std::vector<float>> morphWeights(
    const Scene& scene, const std::vector<std::optional<std::vector<float>>>& animated) {
  std::vector<std::vector<float>> weights(scene.nodes.size());
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    const Node& node = scene.nodes[i];
    if (node.mesh < 0) continue;
    const Mesh& mesh = scene.meshes[toIndex(node.mesh)];
    if (animated[i]) {
      weights[i] = *animated[i];
    } else if (!node.weights.empty()) {
      weights[i] = node.weights;
    } else {
      weights[i] = mesh.defaultWeights;
    }
    weights[i].resize(morphTargetCount(mesh), 0.0f);
  }
  return weights;
}

}  // namespace

void sampleSampler(const Sampler& sampler, double time, std::span<float> out) {
  assert(out.size() == toIndex(sampler.components));
  std::vector<double> v(out.size());
  sampleComponents(sampler, time, v);
  std::transform(v.begin(), v.end(), out.begin(), [](double x) { return static_cast<float>(x); });
}

glm::dquat sampleRotation(const Sampler& sampler, double time) {
  assert(sampler.components == 4);
  if (sampler.interpolation == Interpolation::Linear) {
    const KeySpan span = locate(sampler.input, time);
    const glm::dquat q0 = rotationKey(sampler, span.k0);
    if (span.k0 == span.k1) return q0;
    return slerpShortest(q0, rotationKey(sampler, span.k1), span.s);
  }
  double v[4];
  sampleComponents(sampler, time, v);
  return normalizedOrIdentity(glm::dquat(v[3], v[0], v[1], v[2]));
}

Pose evaluatePose(const Scene& scene, int animation, double time) {
  if (animation < -1 || animation >= static_cast<int>(scene.animations.size())) {
    throw Error(scene.source.string() + ": animation " + std::to_string(animation) +
                " does not exist (the scene has " + std::to_string(scene.animations.size()) +
                "; -1 is the rest pose)");
  }
  if (animation >= 0 && !std::isfinite(time)) {
    throw Error("animation time " + std::to_string(time) + " is not a finite number of seconds");
  }
  const std::size_t n = scene.nodes.size();

  // rest TRS, then the animated paths
  std::vector<Trs> trs(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Node& node = scene.nodes[i];
    trs[i] = {glm::dvec3(node.translation), normalizedOrIdentity(glm::dquat(node.rotation)),
              glm::dvec3(node.scale)};
  }
  std::vector<std::optional<std::vector<float>>> animatedWeights(n);
  if (animation >= 0) {
    applyAnimation(scene.animations[toIndex(animation)], time, trs, animatedWeights);
  }

  // local matrices; glTF forbids animating a node given by a matrix, so the matrix wins
  std::vector<glm::dmat4> local(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Node& node = scene.nodes[i];
    local[i] = node.matrix ? glm::dmat4(*node.matrix) : trsMatrix(trs[i]);
  }
  const std::vector<glm::dmat4> world = worldMatrices(scene, local);

  Pose pose;
  pose.local.assign(local.begin(), local.end());
  pose.world.assign(world.begin(), world.end());
  pose.weights = morphWeights(scene, animatedWeights);
  return pose;
}

std::vector<glm::mat4> jointMatrices(const Scene& scene, const Pose& pose, int skin) {
  const Skin& s = scene.skins[toIndex(skin)];
  assert(s.inverseBind.size() == s.joints.size());
  std::vector<glm::mat4> result(s.joints.size());
  for (std::size_t j = 0; j < s.joints.size(); ++j) {
    result[j] =
        glm::mat4(glm::dmat4(pose.world[toIndex(s.joints[j])]) * glm::dmat4(s.inverseBind[j]));
  }
  return result;
}

bool isSkinnedInstance(const Scene& scene, const Instance& instance) {
  return scene.nodes[toIndex(instance.node)].skin >= 0 && scene.primitive(instance).isSkinned();
}

glm::mat4 instanceMatrix(const Scene& scene, const Pose& pose, const Instance& instance) {
  if (isSkinnedInstance(scene, instance)) return glm::mat4(1.0f);
  return pose.world[toIndex(instance.node)];
}

}  // namespace locshade::scene
