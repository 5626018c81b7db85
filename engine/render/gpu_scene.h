#pragma once
// GPU-resident copies of a scene's instances: rest geometry uploaded once at
// load, per-frame outputs (deformed geometry, shading terms). Buffers that a
// primitive does not need are never created: no deform buffers for a rigid
// primitive, no joint buffers without a skin, no morph buffers without morphs.
#include <cstdint>
#include <vector>

#include "gpu/buffer.h"
#include "scene/scene.h"

namespace locshade::render {

struct InstanceBuffers {
  std::uint32_t vertexCount = 0;
  std::uint32_t indexCount = 0;
  std::uint32_t morphTargets = 0;
  bool skinned = false;
  bool morphNormals = false;
  bool uniformJoints = false;  // skinned with at most kUniformJoints joints (deform.comp)
  bool doubleSided = false;    // its material's: false culls back faces
  bool deforms() const { return skinned || morphTargets > 0; }

  gpu::Buffer restPos;        // 3 floats per vertex, mesh space
  gpu::Buffer restNrm;        // 3 floats per vertex
  gpu::Buffer indices;        // uint32 triangle list
  gpu::Buffer colors;         // vec4 linear base colour per vertex
  gpu::Buffer joints;         // uvec4 per vertex (skinned only)
  gpu::Buffer weights;        // vec4 per vertex (skinned only)
  gpu::Buffer jointMatrices;  // mat4 per skin joint, written each frame (skinned only;
                              // kUniformJoints of them when uniformJoints)
  gpu::Buffer morphPos;       // [target][vertex][3] (morphs only)
  gpu::Buffer morphNrm;       // [target][vertex][3] (morphs with normal deltas only)
  gpu::Buffer morphWeights;   // float per target, written each frame (morphs only)
  gpu::Buffer pos;            // deformed positions, world space (deforming only)
  gpu::Buffer nrm;            // deformed normals, world space (deforming only)
  gpu::Buffer terms;          // [vertex][light][2]: L.N, H.N (sized for kMaxLights)
  // One base colour for every vertex (no texture, no COLOR_0): the toon tone
  // reads its pixels' colours from `palette` (render/palette.h, a uniform
  // block of kPaletteEntries vec4), rewritten when the frame data changes.
  bool flatColor = false;
  glm::vec4 baseColor{1.0f};
  gpu::Buffer palette;
  std::uint64_t paletteFrame = 0;  // the Renderer frame-data version it holds (0: none)

  // What the buffers above hold now, so unchanged inputs are neither uploaded
  // again nor recomputed (a held pose, a static mesh under a fixed light).
  // Versions, not "changed this frame" flags: a frame that the vertex stage
  // skins uploads joints without deforming, and the next computePasses must
  // still see that pos/nrm are older than the joints.
  std::vector<glm::mat4> lastJoints;
  std::vector<float> lastWeights;
  std::uint64_t inputsVersion = 0;  // bumped when joints or weights are written
  bool deformValid = false;         // pos/nrm hold the deformation of deformedInputs
  std::uint64_t deformedInputs = 0;
  glm::mat4 deformedModel{0.0f};
  std::uint64_t geometryVersion = 0;  // bumped when pos/nrm or a rigid matrix change
  glm::mat4 rigidModel{0.0f};         // rigid instances: the matrix of geometryVersion
  bool termsValid = false;            // terms hold the shading of termsGeometry, termsFrame
  std::uint64_t termsGeometry = 0;
  std::uint64_t termsFrame = 0;  // Renderer's frame-data version

  // The positions/normals the shading passes read: deformed (world space)
  // or rest (mesh space, with the instance matrix).
  const gpu::Buffer& shadedPos() const { return deforms() ? pos : restPos; }
  const gpu::Buffer& shadedNrm() const { return deforms() ? nrm : restNrm; }
};

class GpuScene {
 public:
  GpuScene(gpu::Context& context, const scene::Scene& scene);
  std::vector<InstanceBuffers>& instances() { return instances_; }
  const std::vector<InstanceBuffers>& instances() const { return instances_; }
  // A small buffer of zeros bound where a pass's binding is unused (never
  // read), and the raster pass's zero stream (stride 0) for the attributes a
  // variant does not use.
  const gpu::Buffer& dummy() const { return dummy_; }
  // Bound as deform.comp's joint block when an instance does not use it.
  const gpu::Buffer& uniformDummy() const { return uniformDummy_; }
  std::uint64_t uploadedBytes() const { return uploadedBytes_; }

 private:
  std::vector<InstanceBuffers> instances_;
  gpu::Buffer dummy_;
  gpu::Buffer uniformDummy_;
  std::uint64_t uploadedBytes_ = 0;
};

}  // namespace locshade::render
