#pragma once
// Where a stroke lands on the scene: targets by name, samples resolved to
// surface points on the posed mesh (vertex, triangle + barycentric, screen
// rays, world points snapped to the surface), and screen picks. It owns the
// stroke's pose: the deform and shading-term passes run for the stroke's
// frame unless the renderer still holds the pose this resolver made there
// (render::Renderer::poseGeneration), so rendering other frames between
// strokes never changes what a stroke computes; and it keeps the welded
// topology per primitive and, per instance, the BVHs of the last few posed
// frames: built once, on the first frame that needs one, and refitted for
// each frame after (mesh::Bvh::refit), or reused as they are where the
// positions did not change (a rigid instance whose matrix stayed).
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "edit/fields.h"
#include "edit/keyframes.h"
#include "edit/stroke_log.h"
#include "mesh/bvh.h"
#include "mesh/topology.h"
#include "render/renderer.h"
#include "session/shot.h"

namespace locshade::session {

// A point on a primitive, found by a pick or a sample.
struct SurfaceHit {
  std::size_t instance = 0;
  std::uint32_t triangle = 0;
  glm::dvec3 barycentric{0.0};  // weights of the triangle's corners (glTF order), sum 1
  glm::dvec3 position{0.0};     // world space at the frame
};

// A stroke's samples on its instance, world space at the stroke's frame.
struct ResolvedStroke {
  std::size_t instance = 0;
  std::vector<glm::dvec3> centreline;  // one point per sample, in painting order
  std::vector<std::uint32_t> seeds;    // welded vertices the footprint grows from
  // The samples that lie inside a triangle (triangle, screen and world
  // samples; a vertex sample is its vertex), in painting order.
  std::vector<SurfaceHit> hits;
};

// Screen points resolved as one stroke's samples: the surface points on the
// primitive the first landing point hits, in order (points off it dropped).
struct ScreenStroke {
  std::size_t instance = 0;
  std::string target;  // the name that selects the instance ("" : the scene's only one)
  std::vector<SurfaceHit> hits;
};

// The instance `name` names in `scene` (a node name first, else a mesh
// name), or -1; and a name that maps back to `instance` (its node's, else its
// mesh's), or "" when none does (unnamed, or the name is shared). The rule of
// a stroke's "target", for every reader of a scene (the resolver, `info`).
int findTarget(const scene::Scene& scene, const std::string& name);
std::string targetName(const scene::Scene& scene, std::size_t instance);

// BVHs of this many posed frames are kept per instance (a painter paints on
// a few; a frame not among them refits the oldest).
inline constexpr std::size_t kBvhFrames = 4;

class SurfaceResolver {
 public:
  SurfaceResolver(const Shot& shot, render::Renderer& renderer);

  const mesh::Topology& topology(std::size_t instance) const;
  // The instance `name` names (a node name first, else a mesh name), or -1.
  int findTarget(const std::string& name) const;
  // The names a target may take, for messages: "Head", "Body", ... (nodes
  // with a mesh, then meshes), each once.
  std::string targetNames() const;
  // A name findTarget maps back to `instance` (its node's, else its mesh's),
  // or "" when none does (unnamed, or the name is shared).
  std::string targetName(std::size_t instance) const;
  // Whether a log's stroke can select `instance` by a triangle or vertex
  // sample: it has a target name, or it is the scene's only primitive.
  bool selectable(std::size_t instance) const;

  // Every check of `stroke` (the log's stroke `index`) that needs the scene
  // but no pose: the light exists, the target exists, vertex and triangle
  // indices are in range of their primitive. Throws locshade::Error naming
  // strokes[index] and the field.
  void check(const edit::Stroke& stroke, std::size_t index) const;

  // Poses `frame` on the GPU (deform and shading-term passes, the shot's
  // camera and lights) unless it is still posed there; with `solo`, the
  // expression alone (Shot::poseAt). Returns true when it ran the passes.
  bool pose(int frame, const std::optional<edit::ExpressionRef>& solo = {});
  // The frame posed last (pose() must have run).
  const PosedFrame& posed() const { return *posed_; }
  // The posed frame's fields, read in place from the host-mapped buffers.
  edit::PositionField positions(std::size_t instance) const;
  edit::FloatField term(std::size_t instance, edit::ColumnKey column) const;
  // The GPU buffer of positions() and the matrix from it to world space.
  const gpu::Buffer& positionBuffer(std::size_t instance) const;
  glm::dmat4 positionModel(std::size_t instance) const;
  // The normals the shading passes read (3 floats per vertex), taken to
  // world space by positionModel's linear part as terms.comp does.
  const gpu::Buffer& normalBuffer(std::size_t instance) const;

  // Resolves the samples of `stroke` (the log's stroke `index`) at its
  // frame, posing it first. Throws locshade::Error naming the sample (a ray
  // that hits nothing, samples on two primitives, ...).
  ResolvedStroke resolve(const edit::Stroke& stroke, std::size_t index);
  // Whether the last resolve() built or refitted a BVH (false: reused as it
  // was), and the milliseconds it spent on BVHs.
  bool builtBvh() const { return builtBvh_; }
  double bvhMs() const { return bvhMs_; }

  // The surface under screen point uv ([0, 1]², top-left origin) at `frame`
  // seen by `camera` (nullptr: the shot's camera at that frame), posing the
  // frame first; nullopt when the ray hits nothing.
  std::optional<SurfaceHit> pick(int frame, glm::dvec2 uv,
                                 const render::CameraState* camera = nullptr);
  // Screen points (a front end's stroke) at `frame` seen by `camera` as one
  // stroke's surface points. Throws locshade::Error naming `field` when no
  // point lands on a surface, or when the primitive hit cannot be selected
  // by a log (selectable); nothing changes either way.
  ScreenStroke screenStroke(int frame, const std::vector<glm::dvec2>& uvs,
                            const render::CameraState* camera, const std::string& field);

  // Counters for tests: pose() calls that ran the passes, BVHs built, BVHs
  // refitted.
  std::uint64_t posesRun() const { return posesRun_; }
  std::uint64_t bvhBuilds() const { return bvhBuilds_; }
  std::uint64_t bvhRefits() const { return bvhRefits_; }

 private:
  const mesh::Bvh& bvh(std::size_t instance);
  int indexedInstance(const edit::Stroke& stroke, std::size_t index) const;
  std::optional<SurfaceHit> nearest(int only, bool ray, glm::dvec3 a, glm::dvec3 b);

  const Shot& shot_;
  const scene::Scene& scene_;
  render::Renderer& renderer_;
  mutable std::map<std::pair<int, int>, std::unique_ptr<mesh::Topology>> topologies_;
  // What is posed: a frame, and the expression posed alone there, if any.
  struct PoseKey {
    int frame = -1;
    std::optional<edit::ExpressionRef> solo;
    bool operator==(const PoseKey&) const = default;
  };
  PoseKey posedKey_;
  std::optional<PosedFrame> posed_;
  std::uint64_t posedGeneration_ = 0;
  std::size_t posedLights_ = 0;
  // Per instance, BVHs and the poses they are fitted to, oldest first.
  struct FittedBvh {
    PoseKey fitted;
    std::unique_ptr<mesh::Bvh> tree;
  };
  std::vector<std::deque<FittedBvh>> bvhs_;
  bool builtBvh_ = false;
  double bvhMs_ = 0.0;
  std::uint64_t posesRun_ = 0, bvhBuilds_ = 0, bvhRefits_ = 0;
};

}  // namespace locshade::session
