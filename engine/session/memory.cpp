#include "session/memory.h"

#include <algorithm>
#include <cstdio>

#include "error.h"
#include "session/resolver.h"
#include "shaders/layout.h"

namespace locshade::session {
namespace {

// Bytes per welded-topology primitive (mesh/topology.h): weldOf, copies (4
// per vertex each), representative, copyStart, adjacencyStart (4 per welded
// vertex, at most one per vertex), area (8); edges (8 per edge), adjacency
// (4 per edge end) and triangles (12 per triangle), with at most 3 edges per
// triangle (a triangle soup); while building, the weld table (up to 4
// entries of 4 bytes per vertex) and keys (12), and the edge list sorted (8
// per edge).
constexpr std::uint64_t kTopologyPerVertex = 4 + 4 + 3 * 4 + 8 + 16 + 12;
constexpr std::uint64_t kTopologyPerTriangle = 3 * 8 + 3 * 2 * 4 + 12 + 3 * 8;

// Bytes per BVH (mesh/bvh.h): positions in double (24 per vertex), indices
// and the order (16 per triangle), nodes of 32 bytes (at most 2 per
// triangle); while building, the world positions (12 per vertex) and a
// build record per triangle (40).
constexpr std::uint64_t kBvhPerVertex = 24 + 12;
constexpr std::uint64_t kBvhPerTriangle = 16 + 2 * 32 + 40;

// Bytes per instance on the GPU (render/gpu_scene.h): rest positions and
// normals (12 each), base colours (16), shading terms (2 floats per light),
// and the frame's composed offsets (2 per light, session/composer.h); 12 per
// triangle of indices plus the raster copy reordered (render/triangle_order.h)
// while it is built. Skinned: joints, weights (16 each), deformed positions
// and normals (12 each); morphs: 12 per delta and deformed positions and
// normals.
constexpr std::uint64_t kGpuPerVertex =
    12 + 12 + 16 + 2 * 4 * gpu::layout::kMaxLights + 2 * 4 * gpu::layout::kMaxLights;
constexpr std::uint64_t kGpuPerTriangle = 12 + 12;
constexpr std::uint64_t kGpuSkinnedPerVertex = 16 + 16 + 12 + 12;
constexpr std::uint64_t kGpuMorphedPerVertex = 12 + 12;

// Frames in memory at once: the render target, its depth buffer and the
// readback copy; the frame handed back, the previous one (kept to reuse an
// identical frame) and four queued for the two writers (replay/replay.cpp),
// two of them being encoded.
constexpr std::uint64_t kFramesHeld = 3 + 2 + 4 + 2;

// The process with the Vulkan loader, lavapipe and LLVM and the compiled
// pipelines: a replay of LeePerrySmith (18k vertices) peaked at 121 MB here
// (/usr/bin/time -v, maximum resident set size); room left for the
// validation layer when on.
constexpr std::uint64_t kFixedBytes = std::uint64_t{192} << 20;

// One primitive's share of every stage but the loader's.
MemoryEstimate primitiveCost(const scene::DeclaredPrimitive& p) {
  const std::uint64_t v = p.vertices, t = p.indices / 3,
                      n = std::max<std::uint64_t>(p.instances, 1);
  MemoryEstimate e;
  e.topology = kTopologyPerVertex * v + kTopologyPerTriangle * t;
  e.bvh = kBvhFrames * n * (kBvhPerVertex * v + kBvhPerTriangle * t);
  std::uint64_t perVertex = kGpuPerVertex;
  if (p.skinned) perVertex += kGpuSkinnedPerVertex;
  if (p.morphPositions + p.morphNormals > 0)
    perVertex += kGpuMorphedPerVertex + 12 * (p.morphPositions + p.morphNormals);
  e.gpu = n * (perVertex * v + kGpuPerTriangle * t);
  return e;
}

std::string gib(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", double(bytes) / double(std::uint64_t{1} << 30));
  return text;
}

}  // namespace

std::string describeBytes(std::uint64_t bytes) {
  char text[48];
  const double kib = 1024.0, mib = kib * 1024.0, gibi = mib * 1024.0;
  if (bytes >= (std::uint64_t{1} << 30))
    std::snprintf(text, sizeof text, "%.3g GiB", double(bytes) / gibi);
  else if (bytes >= (std::uint64_t{1} << 20))
    std::snprintf(text, sizeof text, "%.3g MiB", double(bytes) / mib);
  else
    std::snprintf(text, sizeof text, "%llu bytes", static_cast<unsigned long long>(bytes));
  return text;
}

std::string MemoryEstimate::describe() const {
  return describeBytes(total()) + " (GiB: scene " + gib(scene) + ", topology " + gib(topology) +
         ", BVHs " + gib(bvh) + ", GPU buffers " + gib(gpu) + ", frames " + gib(frames) +
         ", driver " + gib(fixed) + ")";
}

MemoryEstimate estimateMemory(const scene::DeclaredScene& declared, const FrameMemory& frames) {
  MemoryEstimate e;
  e.scene = scene::decodedBytes(declared);
  for (const scene::DeclaredPrimitive& p : declared.primitives) {
    const MemoryEstimate c = primitiveCost(p);
    e.topology += c.topology;
    e.bvh += c.bvh;
    e.gpu += c.gpu;
  }
  const std::uint64_t pixel = frames.floatColor ? 8 : 4;
  const std::uint64_t frame = std::uint64_t{frames.width} * frames.height * pixel;
  e.frames = kFramesHeld * frame * (frames.sideBySide ? 2 : 1);
  e.fixed = kFixedBytes;
  return e;
}

void checkMemory(const scene::DeclaredScene& declared, const FrameMemory& frames,
                 std::uint64_t budget, const std::string& file) {
  const MemoryEstimate e = estimateMemory(declared, frames);
  if (e.total() <= budget) return;
  // The primitive that costs most names the accessor to look at.
  const scene::DeclaredPrimitive* costliest = nullptr;
  std::uint64_t most = 0;
  for (const scene::DeclaredPrimitive& p : declared.primitives) {
    const MemoryEstimate c = primitiveCost(p);
    const std::uint64_t cost = c.topology + c.bvh + c.gpu;
    if (!costliest || cost > most) {
      costliest = &p;
      most = cost;
    }
  }
  // Named by what costs most: a primitive (its accessor), the decoded
  // images, or the frames at this size.
  std::string what = "the scene";
  const std::uint64_t images = 2 * declared.imageBytes;
  if (e.frames >= most && e.frames >= images)
    what = "the frames at " + std::to_string(frames.width) + "x" + std::to_string(frames.height) +
           (frames.floatColor ? " (half-float)" : "") + " take " + describeBytes(e.frames) +
           "; the scene";
  else if (images >= most)
    what = "the base colour images take " + describeBytes(images) +
           " decoded (RGBA8, with stb_image's copy); the scene";
  else if (costliest)
    what = costliest->position + ": " + std::to_string(costliest->vertices) + " vertices and " +
           std::to_string(costliest->indices / 3) + " triangles (" +
           std::to_string(std::max<std::uint64_t>(costliest->instances, 1)) +
           " instance(s)); the scene";
  throw Error(file + ": " + what + " would need about " + e.describe() + " at " +
              std::to_string(frames.width) + "x" + std::to_string(frames.height) +
              ", over --max-memory " + describeBytes(budget) +
              " (estimated from the sizes the file declares, before anything is decoded; "
              "--max-memory raises the budget)");
}

scene::Scene loadScene(const std::filesystem::path& file, std::uint64_t budget,
                       const FrameMemory& frames, MemoryEstimate* estimate) {
  scene::LoadOptions options;
  options.beforeDecoding = [&](const scene::DeclaredScene& declared) {
    checkMemory(declared, frames, budget, file.string());
    if (estimate) *estimate = estimateMemory(declared, frames);
  };
  return scene::load(file, options);
}

}  // namespace locshade::session
