#include "render/gpu_scene.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <string>
#include "render/triangle_order.h"

#include "gpu/context.h"
#include "scene/pose.h"
#include "shaders/layout.h"

namespace locshade::render {
namespace {

constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
// deform.comp's uniform block of joint matrices.
constexpr VkDeviceSize kJointBlockBytes = sizeof(glm::mat4) * gpu::layout::kUniformJoints;
// Written or read by the compute passes and fetched by toon.vert.
constexpr VkBufferUsageFlags kStorageVertex = kStorage | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT;

template <class T>
gpu::Buffer upload(gpu::Context& context, const std::vector<T>& data, VkBufferUsageFlags usage,
                   const std::string& name, std::uint64_t& counter) {
  // At least 16 bytes: Vulkan buffers cannot be empty (an empty attribute is
  // never read).
  gpu::Buffer buffer(context, std::max<VkDeviceSize>(sizeof(T) * data.size(), 16), usage, name);
  buffer.write(std::span<const T>(data));
  counter += sizeof(T) * data.size();
  return buffer;
}

// Each vertex's (joint, weight) pairs by descending weight, zero weights last
// (stable: equal weights keep their order). The sum is the same skin; the
// vertex stage stops at the first zero weight (toon_vertex.glsl).
void sortInfluences(std::vector<glm::uvec4>& joints, std::vector<glm::vec4>& weights) {
  for (std::size_t v = 0; v < joints.size(); ++v) {
    std::array<std::pair<float, std::uint32_t>, 4> taps;
    for (int k = 0; k < 4; ++k) taps[std::size_t(k)] = {weights[v][k], joints[v][k]};
    std::stable_sort(taps.begin(), taps.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (int k = 0; k < 4; ++k) {
      weights[v][k] = taps[std::size_t(k)].first;
      joints[v][k] = taps[std::size_t(k)].second;
    }
  }
}

// Concatenates one attribute of every morph target: [target][vertex][3].
std::vector<glm::vec3> morphArray(const scene::Primitive& prim, bool normals) {
  std::vector<glm::vec3> out;
  out.reserve(prim.targets.size() * prim.vertexCount());
  for (const scene::MorphTarget& t : prim.targets) {
    const auto& src = normals ? t.normalDeltas : t.positionDeltas;
    if (src.empty())
      out.insert(out.end(), prim.vertexCount(), glm::vec3(0.0f));
    else
      out.insert(out.end(), src.begin(), src.end());
  }
  return out;
}

}  // namespace

GpuScene::GpuScene(gpu::Context& context, const scene::Scene& scene)
    : dummy_(context, 256, kStorage | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, "dummy"),
      uniformDummy_(context, kJointBlockBytes, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, "uniformDummy") {
  std::memset(dummy_.mapped(), 0, dummy_.size());
  instances_.reserve(scene.instances.size());
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const scene::Instance& inst = scene.instances[i];
    const scene::Primitive& prim = scene.primitive(inst);
    const std::string tag = "instance" + std::to_string(i) + ".";
    InstanceBuffers b;
    b.vertexCount = static_cast<std::uint32_t>(prim.vertexCount());
    b.indexCount = static_cast<std::uint32_t>(prim.indices.size());
    b.skinned = scene::isSkinnedInstance(scene, inst);
    b.doubleSided = prim.material >= 0 &&
                    scene.materials.at(static_cast<std::size_t>(prim.material)).doubleSided;
    b.morphTargets = static_cast<std::uint32_t>(prim.targets.size());
    for (const auto& t : prim.targets) b.morphNormals = b.morphNormals || !t.normalDeltas.empty();

    b.restPos = upload(context, prim.positions, kStorageVertex, tag + "restPos", uploadedBytes_);
    b.restNrm = upload(context, prim.normals, kStorageVertex, tag + "restNrm", uploadedBytes_);
    // The raster pass's copy of the triangles in vertex-cache order
    // (render/triangle_order.h); prim.indices stay as loaded for everything else.
    const std::vector<std::uint32_t> order =
        tipsify(prim.indices, prim.vertexCount(), kRasterCacheSize);
    b.indices =
        upload(context, order, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, tag + "indices", uploadedBytes_);
    b.colors = upload(context, prim.baseColors, kStorageVertex, tag + "colors", uploadedBytes_);
    if (b.skinned) {
      const auto& skin = scene.skins[static_cast<std::size_t>(
          scene.nodes[static_cast<std::size_t>(inst.node)].skin)];
      std::vector<glm::uvec4> joints = prim.joints;
      std::vector<glm::vec4> weights = prim.weights;
      sortInfluences(joints, weights);
      b.joints = upload(context, joints, kStorageVertex, tag + "joints", uploadedBytes_);
      b.weights = upload(context, weights, kStorageVertex, tag + "weights", uploadedBytes_);
      // A skin that fits deform.comp's uniform block gets a buffer of the
      // block's size, bound both as the block and as the storage buffer.
      b.uniformJoints = skin.joints.size() <= gpu::layout::kUniformJoints;
      b.jointMatrices =
          b.uniformJoints
              ? gpu::Buffer(context, kJointBlockBytes,
                            kStorage | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, tag + "jointMatrices")
              : gpu::Buffer(context, sizeof(glm::mat4) * skin.joints.size(), kStorage,
                            tag + "jointMatrices");
    }
    if (b.morphTargets > 0) {
      b.morphPos =
          upload(context, morphArray(prim, false), kStorage, tag + "morphPos", uploadedBytes_);
      if (b.morphNormals)
        b.morphNrm =
            upload(context, morphArray(prim, true), kStorage, tag + "morphNrm", uploadedBytes_);
      b.morphWeights =
          gpu::Buffer(context, sizeof(float) * b.morphTargets, kStorage, tag + "morphWeights");
    }
    const VkDeviceSize vec3Bytes = sizeof(float) * 3 * VkDeviceSize{b.vertexCount};
    if (b.deforms()) {
      b.pos = gpu::Buffer(context, vec3Bytes, kStorageVertex, tag + "pos");
      b.nrm = gpu::Buffer(context, vec3Bytes, kStorageVertex, tag + "nrm");
    }
    b.flatColor = !prim.baseColors.empty() &&
                  std::all_of(prim.baseColors.begin(), prim.baseColors.end(),
                              [&](const glm::vec4& c) { return c == prim.baseColors.front(); });
    if (b.flatColor) {
      b.baseColor = prim.baseColors.front();
      b.palette = gpu::Buffer(context, sizeof(glm::vec4) * gpu::layout::kPaletteEntries,
                              VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, tag + "palette");
    }
    b.terms = gpu::Buffer(context,
                          sizeof(float) * 2 * gpu::layout::kMaxLights * VkDeviceSize{b.vertexCount},
                          kStorageVertex, tag + "terms");
    instances_.push_back(std::move(b));
  }
}

}  // namespace locshade::render
