#include "session/resolver.h"

#include <algorithm>

#include "clock.h"
#include "error.h"
#include "render/view.h"
#include "scene/pose.h"
#include "session/screen.h"
#include "text.h"

namespace locshade::session {
namespace {

std::string field(std::size_t stroke, const std::string& name) {
  return "strokes[" + std::to_string(stroke) + "]." + name;
}

}  // namespace

int findTarget(const scene::Scene& scene, const std::string& name) {
  for (std::size_t i = 0; i < scene.instances.size(); ++i)
    if (scene.nodes[static_cast<std::size_t>(scene.instances[i].node)].name == name) return int(i);
  for (std::size_t i = 0; i < scene.instances.size(); ++i)
    if (scene.meshes[static_cast<std::size_t>(scene.instances[i].mesh)].name == name) return int(i);
  return -1;
}

std::string targetName(const scene::Scene& scene, std::size_t instance) {
  const scene::Instance& inst = scene.instances[instance];
  for (const std::string& name : {scene.nodes[static_cast<std::size_t>(inst.node)].name,
                                  scene.meshes[static_cast<std::size_t>(inst.mesh)].name})
    if (!name.empty() && findTarget(scene, name) == int(instance)) return name;
  return {};
}

SurfaceResolver::SurfaceResolver(const Shot& shot, render::Renderer& renderer)
    : shot_(shot), scene_(*shot.scene), renderer_(renderer) {}

const mesh::Topology& SurfaceResolver::topology(std::size_t instance) const {
  const scene::Instance& inst = scene_.instances[instance];
  auto& slot = topologies_[{inst.mesh, inst.primitive}];
  if (!slot) {
    const scene::Primitive& prim = scene_.primitive(inst);
    slot = std::make_unique<mesh::Topology>(mesh::buildTopology(prim.positions, prim.indices));
  }
  return *slot;
}

std::string SurfaceResolver::targetName(std::size_t instance) const {
  return session::targetName(scene_, instance);
}

bool SurfaceResolver::selectable(std::size_t instance) const {
  return !targetName(instance).empty() || scene_.instances.size() == 1;
}

int SurfaceResolver::findTarget(const std::string& name) const {
  return session::findTarget(scene_, name);
}

std::string SurfaceResolver::targetNames() const {
  std::vector<std::string> names;
  const auto add = [&](const std::string& name) {
    if (!name.empty() && std::find(names.begin(), names.end(), name) == names.end())
      names.push_back(name);
  };
  for (const scene::Instance& inst : scene_.instances)
    add(scene_.nodes[static_cast<std::size_t>(inst.node)].name);
  for (const scene::Instance& inst : scene_.instances)
    add(scene_.meshes[static_cast<std::size_t>(inst.mesh)].name);
  return names.empty() ? "none (no node or mesh has a name)" : quoteList(names);
}

int SurfaceResolver::indexedInstance(const edit::Stroke& stroke, std::size_t index) const {
  if (stroke.target) {
    const int i = findTarget(*stroke.target);
    if (i < 0)
      throw Error(field(index, "target") + ": no node or mesh named " + quote(*stroke.target) +
                  " (the scene has " + targetNames() + ")");
    return i;
  }
  if (scene_.instances.size() == 1) return 0;
  throw Error(field(index, "target") +
              ": vertex and triangle samples need a target when the scene has " +
              std::to_string(scene_.instances.size()) + " primitives (" + targetNames() + ")");
}

void SurfaceResolver::check(const edit::Stroke& stroke, std::size_t index) const {
  shot_.checkLight(stroke, index);
  if (scene_.instances.empty())
    throw Error(field(index, "samples") + ": the scene has no triangles to paint on");
  if (stroke.target && findTarget(*stroke.target) < 0)
    throw Error(field(index, "target") + ": no node or mesh named " + quote(*stroke.target) +
                " (the scene has " + targetNames() + ")");
  for (std::size_t s = 0; s < stroke.samples.size(); ++s) {
    const edit::Sample& sample = stroke.samples[s];
    const std::string where = field(index, "samples[" + std::to_string(s) + "]");
    const auto* v = std::get_if<edit::VertexSample>(&sample);
    const auto* t = std::get_if<edit::TriangleSample>(&sample);
    if (!v && !t) continue;
    const auto& prim = scene_.primitive(
        scene_.instances[static_cast<std::size_t>(indexedInstance(stroke, index))]);
    if (v && v->vertex >= prim.vertexCount())
      throw Error(where + ".vertex: " + std::to_string(v->vertex) +
                  " is out of range (the target has " + std::to_string(prim.vertexCount()) +
                  " vertices)");
    if (t && t->triangle >= prim.triangleCount())
      throw Error(where + ".triangle: " + std::to_string(t->triangle) +
                  " is out of range (the target has " + std::to_string(prim.triangleCount()) +
                  " triangles)");
  }
}

bool SurfaceResolver::pose(int frame, const std::optional<edit::ExpressionRef>& solo) {
  const PoseKey key{frame, solo};
  if (posedKey_ == key && renderer_.poseGeneration() == posedGeneration_) return false;
  if (!(posedKey_ == key)) posed_.emplace(shot_, frame, solo);
  renderer_.computePasses(posed_->state());
  posedKey_ = key;
  posedGeneration_ = renderer_.poseGeneration();
  posedLights_ = posed_->state().lights.size();
  ++posesRun_;
  return true;
}

edit::PositionField SurfaceResolver::positions(std::size_t instance) const {
  const render::InstanceBuffers& b = renderer_.gpuScene().instances()[instance];
  edit::PositionField f;
  f.data = b.shadedPos().as<float>().data();
  if (!b.deforms()) {
    f.transformed = true;
    f.transform = positionModel(instance);
  }
  return f;
}

const gpu::Buffer& SurfaceResolver::positionBuffer(std::size_t instance) const {
  return renderer_.gpuScene().instances()[instance].shadedPos();
}

const gpu::Buffer& SurfaceResolver::normalBuffer(std::size_t instance) const {
  return renderer_.gpuScene().instances()[instance].shadedNrm();
}

glm::dmat4 SurfaceResolver::positionModel(std::size_t instance) const {
  const render::InstanceBuffers& b = renderer_.gpuScene().instances()[instance];
  if (b.deforms()) return glm::dmat4(1.0);  // deformed positions are world space
  return glm::dmat4(scene::instanceMatrix(scene_, posed_->pose(), scene_.instances[instance]));
}

edit::FloatField SurfaceResolver::term(std::size_t instance, edit::ColumnKey column) const {
  const render::InstanceBuffers& b = renderer_.gpuScene().instances()[instance];
  return {b.terms.as<float>().data(), posedLights_ * 2,
          static_cast<std::size_t>(column.light) * 2 +
              (column.channel == edit::Channel::Specular ? 1 : 0)};
}

const mesh::Bvh& SurfaceResolver::bvh(std::size_t instance) {
  if (bvhs_.size() != scene_.instances.size()) bvhs_.resize(scene_.instances.size());
  std::deque<FittedBvh>& trees = bvhs_[instance];
  // The posed positions of a frame are the same whenever it is posed, so a
  // tree fitted to the frame stays valid across re-poses.
  for (const FittedBvh& t : trees)
    if (t.fitted == posedKey_) return *t.tree;
  const auto start = Clock::now();
  const edit::PositionField f = positions(instance);
  const std::uint32_t n = renderer_.gpuScene().instances()[instance].vertexCount;
  std::vector<glm::vec3> world(n);
  for (std::uint32_t v = 0; v < n; ++v) world[v] = glm::vec3(f.at(v));
  // a tree to fit: the oldest when all are taken, else a copy of the newest
  std::unique_ptr<mesh::Bvh> tree;
  if (trees.size() == kBvhFrames) {
    tree = std::move(trees.front().tree);
    trees.pop_front();
  } else if (!trees.empty()) {
    tree = std::make_unique<mesh::Bvh>(*trees.back().tree);
  }
  if (tree && tree->fittedTo(world)) {
    // the same positions as that tree's frame (a rigid instance that did not move)
  } else if (tree && tree->refit(world)) {
    ++bvhRefits_;
    builtBvh_ = true;
  } else {
    tree = std::make_unique<mesh::Bvh>(world, scene_.primitive(scene_.instances[instance]).indices);
    ++bvhBuilds_;
    builtBvh_ = true;
  }
  trees.push_back({posedKey_, std::move(tree)});
  bvhMs_ += msSince(start);
  return *trees.back().tree;
}

std::optional<SurfaceHit> SurfaceResolver::nearest(int only, bool ray, glm::dvec3 a, glm::dvec3 b) {
  std::optional<SurfaceHit> best;
  double bestDistance = 0.0;
  for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
    if (only >= 0 && int(i) != only) continue;
    const mesh::Bvh& tree = bvh(i);
    const auto hit = ray ? tree.raycast(a, b) : tree.closestPoint(a);
    if (hit && (!best || hit->distance < bestDistance)) {
      best = SurfaceHit{i, hit->triangle, hit->barycentric, hit->position};
      bestDistance = hit->distance;
    }
  }
  return best;
}

ResolvedStroke SurfaceResolver::resolve(const edit::Stroke& stroke, std::size_t index) {
  builtBvh_ = false;
  bvhMs_ = 0.0;
  pose(stroke.frame, stroke.expression);
  int instance = stroke.target ? findTarget(*stroke.target) : -1;
  ResolvedStroke r;
  const auto addTriangleSeeds = [&](std::size_t i, std::uint32_t triangle) {
    const mesh::Topology& topo = topology(i);
    for (std::uint32_t c = 0; c < 3; ++c) r.seeds.push_back(topo.triangles[3 * triangle + c]);
  };
  for (std::size_t s = 0; s < stroke.samples.size(); ++s) {
    const edit::Sample& sample = stroke.samples[s];
    const std::string where = field(index, "samples[" + std::to_string(s) + "]");
    if (std::holds_alternative<edit::VertexSample>(sample) ||
        std::holds_alternative<edit::TriangleSample>(sample)) {
      const int inst = indexedInstance(stroke, index);
      if (instance >= 0 && instance != inst)
        throw Error(where + ": lies on another primitive than the stroke's first sample");
      instance = inst;
      const auto i = static_cast<std::size_t>(inst);
      const edit::PositionField pos = positions(i);
      if (const auto* v = std::get_if<edit::VertexSample>(&sample)) {
        r.centreline.push_back(pos.at(v->vertex));
        r.seeds.push_back(topology(i).weldOf[v->vertex]);
      } else {
        const auto& t = std::get<edit::TriangleSample>(sample);
        const auto& idx = scene_.primitive(scene_.instances[i]).indices;
        glm::dvec3 p(0.0);
        for (std::uint32_t c = 0; c < 3; ++c)
          p += t.barycentric[int(c)] * pos.at(idx[3 * t.triangle + c]);
        r.centreline.push_back(p);
        r.hits.push_back({i, t.triangle, t.barycentric, p});
        addTriangleSeeds(i, t.triangle);
      }
      continue;
    }
    std::optional<SurfaceHit> hit;
    if (const auto* w = std::get_if<edit::WorldPoint>(&sample)) {
      hit = nearest(instance, false, w->position, {});
      if (!hit) throw Error(where + ": no surface to snap the point to");
    } else {
      const auto& sc = std::get<edit::ScreenSample>(sample);
      const auto [origin, direction] =
          screenRay(posed_->state().camera, shot_.aspect, shot_.bounds0, sc.uv);
      hit = nearest(instance, true, origin, direction);
      if (!hit)
        throw Error(where + ".screen: the ray through (" + std::to_string(sc.uv.x) + ", " +
                    std::to_string(sc.uv.y) + ") hits no surface at frame " +
                    std::to_string(stroke.frame));
    }
    instance = static_cast<int>(hit->instance);
    r.centreline.push_back(hit->position);
    r.hits.push_back(*hit);
    addTriangleSeeds(hit->instance, hit->triangle);
  }
  r.instance = static_cast<std::size_t>(instance);
  return r;
}

std::optional<SurfaceHit> SurfaceResolver::pick(int frame, glm::dvec2 uv,
                                                const render::CameraState* camera) {
  pose(frame);
  const render::CameraState& cam = camera ? *camera : posed_->state().camera;
  const auto [origin, direction] = screenRay(cam, shot_.aspect, shot_.bounds0, uv);
  return nearest(-1, true, origin, direction);
}

ScreenStroke SurfaceResolver::screenStroke(int frame, const std::vector<glm::dvec2>& uvs,
                                           const render::CameraState* camera,
                                           const std::string& field) {
  ScreenStroke out;
  std::optional<std::size_t> instance;
  for (const glm::dvec2& uv : uvs) {
    const auto hit = pick(frame, uv, camera);
    if (!hit || (instance && hit->instance != *instance)) continue;
    instance = hit->instance;
    out.hits.push_back(*hit);
  }
  if (!instance)
    throw Error(field + ": none of the " + std::to_string(uvs.size()) +
                " points lands on a surface at frame " + std::to_string(frame) +
                " in this view; nothing changed");
  if (!selectable(*instance))
    throw Error(field +
                ": the painted surface has no name that selects it (a node or mesh name used "
                "once), so a log cannot name its target; nothing changed");
  out.instance = *instance;
  out.target = targetName(*instance);
  return out;
}

}  // namespace locshade::session
