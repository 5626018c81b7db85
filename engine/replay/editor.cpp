#include "replay/editor.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <map>
#include <optional>

#include <glm/gtc/matrix_transform.hpp>

#include "edit/constraints.h"
#include "edit/footprint.h"
#include "edit/rbf.h"
#include "error.h"
#include "gpu/finite.h"
#include "gpu/pipeline.h"
#include "mesh/bvh.h"
#include "replay/rbf_pass.h"
#include "scene/pose.h"
#include "shaders/blend_comp.h"
#include "shaders/intensity_comp.h"
#include "shaders/layout.h"
#include "shaders/scatter_comp.h"
#include "shaders/smooth_comp.h"

namespace locshade::replay {

namespace layout = gpu::layout;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string field(std::size_t stroke, const std::string& name) {
  return "strokes[" + std::to_string(stroke) + "]." + name;
}

// A storage buffer holding `data` (at least 16 bytes).
template <class T>
gpu::Buffer uploadBuffer(gpu::Context& context, std::span<const T> data, const char* name) {
  gpu::Buffer b(context, std::max<VkDeviceSize>(data.size_bytes(), 16),
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, name);
  b.write(data);
  return b;
}

// Where a stroke's samples landed.
struct ResolvedStroke {
  int instance = -1;
  std::vector<glm::dvec3> centreline;  // world space at the stroke's frame
  std::vector<std::uint32_t> seeds;    // welded vertices the growth starts from
};

}  // namespace

struct EditedInstance {
  std::vector<gpu::Buffer> keys;  // parallel to Impl::keyframes: [vertex][column]
  gpu::Buffer current;            // this frame's blend
  std::vector<float> oldOffsets;  // scratch: o_k at D's vertices, per glTF vertex
};

struct Editor::Impl {
  gpu::Context& context;
  render::Renderer& renderer;
  const Shot& shot;
  const ReplayOptions& options;
  const edit::StrokeLog& log;
  const scene::Scene& scene;

  std::vector<int> keyframes;                // ascending
  std::vector<std::pair<int, int>> columns;  // (light, channel)
  mutable std::map<std::pair<int, int>, std::unique_ptr<mesh::Topology>>
      topologies;                                       // per (mesh, prim)
  std::vector<std::unique_ptr<EditedInstance>> edited;  // per instance

  RbfPass rbf;
  gpu::ComputePipeline intensity, smooth, scatter, blend;

  // The pose the renderer's compute passes last ran at, and BVHs built on it.
  std::vector<std::uint32_t> lastRegion;  // glTF vertices the last stroke could write
  int posedFrame = -1;
  std::size_t posedLights = 0;
  std::vector<std::unique_ptr<mesh::Bvh>> bvhs;

  Impl(gpu::Context& c, render::Renderer& r, const Shot& s, const ReplayOptions& o)
      : context(c),
        renderer(r),
        shot(s),
        options(o),
        log(*s.log),
        scene(*s.scene),
        rbf(c),
        intensity(c, locshade_spv_intensity_comp, 2, sizeof(layout::IntensityPush), "intensity"),
        smooth(c, locshade_spv_smooth_comp, 5, sizeof(layout::SmoothPush), "smooth"),
        scatter(c, locshade_spv_scatter_comp, 3, sizeof(layout::ScatterPush), "scatter"),
        blend(c, locshade_spv_blend_comp, 3, sizeof(layout::BlendPush), "blend") {
    for (const edit::Stroke& stroke : log.strokes) {
      const std::pair<int, int> key{stroke.light,
                                    stroke.channel == edit::Channel::Specular ? 1 : 0};
      if (std::find(columns.begin(), columns.end(), key) == columns.end()) columns.push_back(key);
    }
    edited.resize(scene.instances.size());
    bvhs.resize(scene.instances.size());
  }

  std::uint32_t columnOf(const edit::Stroke& stroke) const {
    const std::pair<int, int> key{stroke.light, stroke.channel == edit::Channel::Specular ? 1 : 0};
    return static_cast<std::uint32_t>(std::find(columns.begin(), columns.end(), key) -
                                      columns.begin());
  }

  const mesh::Topology& topologyOf(std::size_t instance) const {
    const scene::Instance& inst = scene.instances[instance];
    auto& slot = topologies[{inst.mesh, inst.primitive}];
    if (!slot) {
      const scene::Primitive& prim = scene.primitive(inst);
      slot = std::make_unique<mesh::Topology>(mesh::buildTopology(prim.positions, prim.indices));
    }
    return *slot;
  }

  std::uint32_t vertexCount(std::size_t instance) const {
    return renderer.gpuScene().instances()[instance].vertexCount;
  }
  VkDeviceSize offsetBytes(std::size_t instance) const {
    return sizeof(float) * VkDeviceSize{vertexCount(instance)} *
           std::max<std::size_t>(columns.size(), 1);
  }

  // ---- poses --------------------------------------------------------------

  void ensurePosed(int frame) {
    if (posedFrame == frame) return;
    const scene::Pose pose = shot.poseAt(frame);
    const render::FrameState state = shot.frameState(frame, pose);
    renderer.computePasses(state);
    posedFrame = frame;
    posedLights = state.lights.size();
    for (auto& b : bvhs) b.reset();
  }

  // World positions of an instance at the posed frame, read in place from the
  // host-mapped pass output (rigid instances: rest positions + node matrix).
  edit::PositionField positions(std::size_t instance) const {
    const render::InstanceBuffers& b = renderer.gpuScene().instances()[instance];
    edit::PositionField f;
    f.data = b.shadedPos().as<float>().data();
    if (!b.deforms()) {
      const scene::Pose pose = shot.poseAt(posedFrame);
      f.transformed = true;
      f.transform = glm::dmat4(scene::instanceMatrix(scene, pose, scene.instances[instance]));
    }
    return f;
  }

  edit::FloatField termField(std::size_t instance, const edit::Stroke& stroke) const {
    const render::InstanceBuffers& b = renderer.gpuScene().instances()[instance];
    return {b.terms.as<float>().data(), posedLights * 2,
            static_cast<std::size_t>(stroke.light) * 2 +
                (stroke.channel == edit::Channel::Specular ? 1 : 0)};
  }

  const mesh::Bvh& bvhOf(std::size_t instance) {
    if (!bvhs[instance]) {
      const edit::PositionField f = positions(instance);
      const std::uint32_t n = vertexCount(instance);
      std::vector<glm::vec3> world(n);
      for (std::uint32_t v = 0; v < n; ++v) world[v] = glm::vec3(f.at(v));
      bvhs[instance] =
          std::make_unique<mesh::Bvh>(world, scene.primitive(scene.instances[instance]).indices);
    }
    return *bvhs[instance];
  }

  // ---- keyframes ----------------------------------------------------------

  // Blends keyframes around `frame` of instance `e` into `out` (recorded).
  // The keyframes around `frame` and the blend weight (held at the ends).
  std::tuple<std::size_t, std::size_t, double> blendKey(int frame) const {
    if (keyframes.empty() || frame <= keyframes.front()) return {0, 0, 0.0};
    if (frame >= keyframes.back()) return {keyframes.size() - 1, keyframes.size() - 1, 0.0};
    const auto b = static_cast<std::size_t>(
        std::upper_bound(keyframes.begin(), keyframes.end(), frame) - keyframes.begin());
    const std::size_t a = b - 1;
    return {a, b, double(frame - keyframes[a]) / double(keyframes[b] - keyframes[a])};
  }

  // A keyframe blend of `count` floats in the keyframes' own layout.
  void recordBlend(VkCommandBuffer cb, const EditedInstance& e, int frame, const gpu::Buffer& out,
                   std::size_t count) const {
    const auto [a, b, weight] = blendKey(frame);
    layout::BlendPush push{};
    push.params.x = static_cast<float>(weight);
    push.counts.x = static_cast<std::uint32_t>(count);
    blend.dispatch(cb, {&e.keys[a], &e.keys[b], &out}, &push,
                   gpu::groupsFor(count, layout::kGroupSize));
  }

  // The frame's offsets of instance i in the raster pass's vertex-attribute
  // layout ([vertex][kOffsetSlots], render::OffsetBinding).
  void recordFrameBlend(VkCommandBuffer cb, std::size_t i, int frame) const {
    const EditedInstance& e = *edited[i];
    const auto [a, b, weight] = blendKey(frame);
    layout::BlendPush push{};
    push.params.x = static_cast<float>(weight);
    const std::uint32_t vertices = vertexCount(i);
    push.counts = glm::uvec4(vertices, 1u, static_cast<std::uint32_t>(columns.size()), 0u);
    push.slotColumn0 = glm::ivec4(-1);
    push.slotColumn1 = glm::ivec4(-1);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const auto [light, channel] = columns[c];
      if (light >= static_cast<int>(layout::kMaxLights)) continue;  // dropped lights
      const int slot = 2 * light + channel;
      (slot < 4 ? push.slotColumn0[slot] : push.slotColumn1[slot - 4]) = static_cast<int>(c);
    }
    blend.dispatch(
        cb, {&e.keys[a], &e.keys[b], &e.current}, &push,
        gpu::groupsFor(std::uint64_t{vertices} * layout::kOffsetSlots, layout::kGroupSize));
  }

  // Index of keyframe `frame`, creating it seeded from the keyframes that
  // exist now (spec "Keyframe seeding": log order, not frame order).
  std::size_t ensureKeyframe(int frame) {
    const auto it = std::lower_bound(keyframes.begin(), keyframes.end(), frame);
    const std::size_t k = static_cast<std::size_t>(it - keyframes.begin());
    if (it != keyframes.end() && *it == frame) return k;
    std::vector<std::pair<std::size_t, gpu::Buffer>> seeded;
    if (!keyframes.empty()) {
      context.submit([&](VkCommandBuffer cb) {
        for (std::size_t i = 0; i < edited.size(); ++i) {
          if (!edited[i]) continue;
          gpu::Buffer buffer(context, offsetBytes(i), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                             "keyframe");
          recordBlend(cb, *edited[i], frame, buffer, offsetBytes(i) / sizeof(float));
          seeded.emplace_back(i, std::move(buffer));
        }
      });
      for (const auto& [i, buffer] : seeded)
        gpu::checkFinite(context, buffer, buffer.size() / sizeof(float),
                         "blend (keyframe " + std::to_string(frame) + " seed, instance " +
                             std::to_string(i) + ")",
                         columns.size());
    }
    keyframes.insert(it, frame);
    for (auto& [i, buffer] : seeded)
      edited[i]->keys.insert(edited[i]->keys.begin() + static_cast<std::ptrdiff_t>(k),
                             std::move(buffer));
    return k;
  }

  EditedInstance& ensureEdited(std::size_t instance) {
    if (!edited[instance]) {
      auto e = std::make_unique<EditedInstance>();
      for (std::size_t k = 0; k < keyframes.size(); ++k) {
        gpu::Buffer b(context, offsetBytes(instance), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                      "keyframe");
        std::fill_n(b.as<float>().data(), b.size() / sizeof(float), 0.0f);
        e->keys.push_back(std::move(b));
      }
      e->current = gpu::Buffer(
          context, sizeof(float) * layout::kOffsetSlots * VkDeviceSize{vertexCount(instance)},
          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, "offsets");
      e->oldOffsets.assign(vertexCount(instance), 0.0f);
      edited[instance] = std::move(e);
    }
    return *edited[instance];
  }

  // ---- samples ------------------------------------------------------------

  // The instance a stroke's `target` names (node name, else mesh name), or -1.
  int targetInstance(const std::string& target) const {
    for (std::size_t i = 0; i < scene.instances.size(); ++i)
      if (scene.nodes[static_cast<std::size_t>(scene.instances[i].node)].name == target)
        return int(i);
    for (std::size_t i = 0; i < scene.instances.size(); ++i)
      if (scene.meshes[static_cast<std::size_t>(scene.instances[i].mesh)].name == target)
        return int(i);
    return -1;
  }

  // The instance vertex/triangle samples of stroke `index` index into.
  int indexedInstance(std::size_t index) const {
    const edit::Stroke& stroke = log.strokes[index];
    if (stroke.target) {
      const int i = targetInstance(*stroke.target);
      if (i < 0)
        throw Error(field(index, "target") + ": no node or mesh named \"" + *stroke.target + "\"");
      return i;
    }
    if (scene.instances.size() == 1) return 0;
    throw Error(field(index, "target") +
                ": vertex and triangle samples need a target when the scene has " +
                std::to_string(scene.instances.size()) + " primitives");
  }

  void validateStroke(std::size_t index) const {
    const edit::Stroke& stroke = log.strokes[index];
    if (scene.instances.empty())
      throw Error(field(index, "samples") + ": the scene has no triangles to paint on");
    if (stroke.target && targetInstance(*stroke.target) < 0)
      throw Error(field(index, "target") + ": no node or mesh named \"" + *stroke.target + "\"");
    for (std::size_t s = 0; s < stroke.samples.size(); ++s) {
      const edit::Sample& sample = stroke.samples[s];
      const std::string where = field(index, "samples[" + std::to_string(s) + "]");
      if (const auto* v = std::get_if<edit::VertexSample>(&sample)) {
        const auto& prim =
            scene.primitive(scene.instances[static_cast<std::size_t>(indexedInstance(index))]);
        if (v->vertex >= prim.vertexCount())
          throw Error(where + ".vertex: " + std::to_string(v->vertex) +
                      " is out of range (the target has " + std::to_string(prim.vertexCount()) +
                      " vertices)");
      } else if (const auto* t = std::get_if<edit::TriangleSample>(&sample)) {
        const auto& prim =
            scene.primitive(scene.instances[static_cast<std::size_t>(indexedInstance(index))]);
        if (t->triangle >= prim.triangleCount())
          throw Error(where + ".triangle: " + std::to_string(t->triangle) +
                      " is out of range (the target has " + std::to_string(prim.triangleCount()) +
                      " triangles)");
      }
    }
  }

  // A world-space ray through screen point (u, v) of the stroke frame's camera.
  std::pair<glm::dvec3, glm::dvec3> screenRay(int frame, glm::dvec2 uv) const {
    const scene::Pose pose = shot.poseAt(frame);
    const render::FrameState state = shot.frameState(frame, pose);
    const glm::dmat4 viewProj = render::projectionMatrix(state.camera, shot.aspect, shot.bounds0) *
                                render::viewMatrix(state.camera);
    const glm::dmat4 inverse = glm::inverse(viewProj);
    const glm::dvec2 ndc = 2.0 * uv - 1.0;  // Vulkan: y down, so v = 0 is the top
    glm::dvec4 nearPoint = inverse * glm::dvec4(ndc, 0.0, 1.0);
    glm::dvec4 farPoint = inverse * glm::dvec4(ndc, 1.0, 1.0);
    nearPoint /= nearPoint.w;
    farPoint /= farPoint.w;
    return {glm::dvec3(nearPoint), glm::dvec3(farPoint) - glm::dvec3(nearPoint)};
  }

  // Nearest hit among the candidate instances (one, or all when -1).
  std::pair<int, mesh::SurfacePoint> nearestHit(
      int only, const std::function<std::optional<mesh::SurfacePoint>(const mesh::Bvh&)>& query) {
    int bestInstance = -1;
    mesh::SurfacePoint best;
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
      if (only >= 0 && int(i) != only) continue;
      const auto hit = query(bvhOf(i));
      if (hit && (bestInstance < 0 || hit->distance < best.distance)) {
        bestInstance = int(i);
        best = *hit;
      }
    }
    return {bestInstance, best};
  }

  void addTriangleSeeds(ResolvedStroke& r, std::uint32_t triangle) {
    const mesh::Topology& topo = topologyOf(static_cast<std::size_t>(r.instance));
    for (int c = 0; c < 3; ++c)
      r.seeds.push_back(topo.triangles[3 * triangle + static_cast<std::uint32_t>(c)]);
  }

  ResolvedStroke resolveSamples(std::size_t index) {
    const edit::Stroke& stroke = log.strokes[index];
    ResolvedStroke r;
    if (stroke.target) r.instance = targetInstance(*stroke.target);
    for (std::size_t s = 0; s < stroke.samples.size(); ++s) {
      const edit::Sample& sample = stroke.samples[s];
      const std::string where = field(index, "samples[" + std::to_string(s) + "]");
      if (std::holds_alternative<edit::VertexSample>(sample) ||
          std::holds_alternative<edit::TriangleSample>(sample)) {
        const int inst = indexedInstance(index);
        if (r.instance >= 0 && r.instance != inst)
          throw Error(where + ": lies on another primitive than the stroke's first sample");
        r.instance = inst;
        const auto i = static_cast<std::size_t>(inst);
        const edit::PositionField pos = positions(i);
        const mesh::Topology& topo = topologyOf(i);
        if (const auto* v = std::get_if<edit::VertexSample>(&sample)) {
          r.centreline.push_back(pos.at(v->vertex));
          r.seeds.push_back(topo.weldOf[v->vertex]);
        } else {
          const auto& t = std::get<edit::TriangleSample>(sample);
          const auto& idx = scene.primitive(scene.instances[i]).indices;
          glm::dvec3 p(0.0);
          for (std::uint32_t c = 0; c < 3; ++c)
            p += t.barycentric[int(c)] * pos.at(idx[3 * t.triangle + c]);
          r.centreline.push_back(p);
          addTriangleSeeds(r, t.triangle);
        }
        continue;
      }
      std::pair<int, mesh::SurfacePoint> hit;
      if (const auto* w = std::get_if<edit::WorldPoint>(&sample)) {
        hit =
            nearestHit(r.instance, [&](const mesh::Bvh& b) { return b.closestPoint(w->position); });
        if (hit.first < 0) throw Error(where + ": no surface to snap the point to");
      } else {
        const auto& sc = std::get<edit::ScreenSample>(sample);
        const auto [origin, direction] = screenRay(stroke.frame, sc.uv);
        hit = nearestHit(r.instance,
                         [&](const mesh::Bvh& b) { return b.raycast(origin, direction); });
        if (hit.first < 0)
          throw Error(where + ".screen: the ray through (" + std::to_string(sc.uv.x) + ", " +
                      std::to_string(sc.uv.y) + ") hits no surface at frame " +
                      std::to_string(stroke.frame));
      }
      r.instance = hit.first;
      r.centreline.push_back(hit.second.position);
      addTriangleSeeds(r, hit.second.triangle);
    }
    return r;
  }

  // ---- GPU passes ----------------------------------------------------------

  // Copies of D's welded vertices: (glTF vertex, its representative).
  std::vector<glm::uvec2> copiesOf(const mesh::Topology& topo,
                                   std::span<const std::uint32_t> welded) const {
    std::vector<glm::uvec2> out;
    for (std::uint32_t w : welded)
      for (std::uint32_t c : topo.copiesOf(w)) out.emplace_back(c, topo.representative[w]);
    return out;
  }

  // Evaluates `fit` at D (all copies) into keyframe buffer `keys` column `col`.
  void evaluateFit(std::size_t instance, const edit::RbfFit& fit,
                   std::span<const glm::uvec2> targets, gpu::Buffer& keys, std::uint32_t column) {
    const auto columnsCount = static_cast<std::uint32_t>(columns.size());
    if (options.cpuReference) {
      // The fp64 reference path (--cpu-reference): the same sum on the CPU.
      const edit::PositionField pos = positions(instance);
      float* out = keys.as<float>().data();
      for (const glm::uvec2& t : targets)
        out[std::size_t{t.x} * columnsCount + column] =
            static_cast<float>(edit::evaluateRbf(fit, pos.at(t.y)));
      return;
    }
    const render::InstanceBuffers& b = renderer.gpuScene().instances()[instance];
    glm::dmat4 model(1.0);
    if (!b.deforms()) model = positions(instance).transform;
    rbf.evaluate(b.shadedPos(), model, fit, targets, keys, columnsCount, column);
    gpu::checkFinite(context, keys, keys.size() / sizeof(float),
                     "rbf_eval (instance " + std::to_string(instance) + ")", columnsCount);
  }

  // ---- brushes -------------------------------------------------------------

  StrokeRecord apply(std::size_t index) {
    const auto start = Clock::now();
    const edit::Stroke& stroke = log.strokes[index];
    StrokeRecord rec;
    rec.index = index;
    rec.frame = stroke.frame;
    rec.brush = edit::describe(stroke.brush);
    rec.channel = edit::describe(stroke.channel);
    rec.light = stroke.light;

    ensurePosed(stroke.frame);
    const ResolvedStroke resolved = resolveSamples(index);
    rec.poseMs = msSince(start);
    const auto instance = static_cast<std::size_t>(resolved.instance);
    rec.instance = resolved.instance;
    const std::size_t k = ensureKeyframe(stroke.frame);
    EditedInstance& e = ensureEdited(instance);
    const mesh::Topology& topo = topologyOf(instance);
    const edit::PositionField pos = positions(instance);
    const double radius = stroke.radius * shot.lengthUnit;
    const bool boundary = edit::isBoundary(stroke.brush);
    const double band = boundary ? stroke.band * shot.lengthUnit : 0.0;

    auto t = Clock::now();
    const edit::Footprint fp = edit::computeFootprint(topo, pos, resolved.centreline,
                                                      resolved.seeds, radius, radius + band);
    rec.footprintMs = msSince(t);
    rec.cVertices = fp.cCount;
    rec.dVertices = fp.size();
    if (fp.cCount == 0)
      throw Error(field(index, "radius") + ": the painted area holds no vertex (radius " +
                  std::to_string(radius) +
                  " scene units is smaller than the triangles under the stroke)");

    lastRegion.clear();
    for (std::size_t i = 0; i < fp.size(); ++i)
      if (boundary || fp.inC[i])
        for (std::uint32_t c : topo.copiesOf(fp.vertices[i])) lastRegion.push_back(c);
    const std::uint32_t column = columnOf(stroke);
    if (stroke.brush == edit::Brush::Intensity) {
      applyIntensity(instance, stroke, fp, topo, e.keys[k], column, rec);
    } else if (stroke.brush == edit::Brush::Smooth) {
      applySmooth(instance, stroke, fp, topo, e.keys[k], column, rec);
    } else {
      applyBoundary(index, instance, stroke, fp, topo, pos, e, k, column, rec);
    }
    rec.totalMs = msSince(start);
    return rec;
  }

  void applyIntensity(std::size_t instance, const edit::Stroke& stroke, const edit::Footprint& fp,
                      const mesh::Topology& topo, gpu::Buffer& keys, std::uint32_t column,
                      StrokeRecord& rec) {
    const auto t = Clock::now();
    std::vector<glm::uvec2> entries;
    for (std::size_t i = 0; i < fp.size(); ++i) {
      if (!fp.inC[i]) continue;
      const float d = static_cast<float>(fp.distance[i]);
      std::uint32_t bits;
      std::memcpy(&bits, &d, sizeof(bits));
      for (std::uint32_t c : topo.copiesOf(fp.vertices[i])) entries.emplace_back(c, bits);
    }
    const auto columnsCount = static_cast<std::uint32_t>(columns.size());
    const double magnitude = *stroke.magnitude;
    const double radius = fp.radius;
    if (options.cpuReference) {
      float* out = keys.as<float>().data();
      for (const glm::uvec2& en : entries) {
        float d;
        std::memcpy(&d, &en.y, sizeof(d));
        const double x = std::clamp(double(d) / radius, 0.0, 1.0);
        out[std::size_t{en.x} * columnsCount + column] +=
            static_cast<float>(magnitude * (1.0 - x * x * (3.0 - 2.0 * x)));
      }
    } else {
      gpu::Buffer entryBuffer =
          uploadBuffer(context, std::span<const glm::uvec2>(entries), "entries");
      layout::IntensityPush push{};
      push.params =
          glm::vec4(static_cast<float>(magnitude), static_cast<float>(radius), 0.0f, 0.0f);
      push.counts =
          glm::uvec4(static_cast<std::uint32_t>(entries.size()), 0u, column, columnsCount);
      context.submit([&](VkCommandBuffer cb) {
        intensity.dispatch(cb, {&entryBuffer, &keys}, &push,
                           gpu::groupsFor(entries.size(), layout::kGroupSize));
        gpu::passBarrier(cb);
      });
      gpu::checkFinite(context, keys, keys.size() / sizeof(float),
                       "intensity (instance " + std::to_string(instance) + ")", columnsCount);
    }
    rec.evalMs = msSince(t);
  }

  void applySmooth(std::size_t instance, const edit::Stroke& stroke, const edit::Footprint& fp,
                   const mesh::Topology& topo, gpu::Buffer& keys, std::uint32_t column,
                   StrokeRecord& rec) {
    const auto t = Clock::now();
    std::vector<std::uint32_t> rep, ringStart{0}, ring;
    std::vector<glm::uvec2> scatterEntries;
    for (std::size_t i = 0; i < fp.size(); ++i) {
      if (!fp.inC[i]) continue;
      const std::uint32_t w = fp.vertices[i];
      const auto k = static_cast<std::uint32_t>(rep.size());
      rep.push_back(topo.representative[w]);
      for (std::uint32_t n : topo.neighbours(w)) ring.push_back(topo.representative[n]);
      ringStart.push_back(static_cast<std::uint32_t>(ring.size()));
      for (std::uint32_t c : topo.copiesOf(w)) scatterEntries.emplace_back(c, k);
    }
    const auto columnsCount = static_cast<std::uint32_t>(columns.size());
    const auto count = static_cast<std::uint32_t>(rep.size());
    if (options.cpuReference) {
      float* o = keys.as<float>().data();
      std::vector<double> next(count);
      for (int it = 0; it < stroke.iterations; ++it) {
        for (std::uint32_t k = 0; k < count; ++k) {
          const double own = o[std::size_t{rep[k]} * columnsCount + column];
          if (ringStart[k] == ringStart[k + 1]) {
            next[k] = own;
            continue;
          }
          double sum = 0.0;
          for (std::uint32_t j = ringStart[k]; j < ringStart[k + 1]; ++j)
            sum += o[std::size_t{ring[j]} * columnsCount + column];
          next[k] = (1.0 - stroke.strength) * own +
                    stroke.strength * sum / double(ringStart[k + 1] - ringStart[k]);
        }
        for (const glm::uvec2& s : scatterEntries)
          o[std::size_t{s.x} * columnsCount + column] = static_cast<float>(next[s.y]);
      }
    } else {
      gpu::Buffer repBuffer = uploadBuffer(context, std::span<const std::uint32_t>(rep), "rep");
      gpu::Buffer startBuffer =
          uploadBuffer(context, std::span<const std::uint32_t>(ringStart), "ringStart");
      gpu::Buffer ringBuffer = uploadBuffer(context, std::span<const std::uint32_t>(ring), "ring");
      gpu::Buffer scatterBuffer =
          uploadBuffer(context, std::span<const glm::uvec2>(scatterEntries), "scatter");
      gpu::Buffer result(context, std::max<VkDeviceSize>(sizeof(float) * count, 16),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "smoothed");
      layout::SmoothPush sp{};
      sp.params.x = static_cast<float>(stroke.strength);
      sp.counts = glm::uvec4(count, 0u, column, columnsCount);
      layout::ScatterPush cp{};
      cp.counts =
          glm::uvec4(static_cast<std::uint32_t>(scatterEntries.size()), 0u, column, columnsCount);
      context.submit([&](VkCommandBuffer cb) {
        for (int it = 0; it < stroke.iterations; ++it) {
          smooth.dispatch(cb, {&repBuffer, &startBuffer, &ringBuffer, &keys, &result}, &sp,
                          gpu::groupsFor(count, layout::kGroupSize));
          gpu::passBarrier(cb);
          scatter.dispatch(cb, {&scatterBuffer, &result, &keys}, &cp,
                           gpu::groupsFor(scatterEntries.size(), layout::kGroupSize));
          gpu::passBarrier(cb);
        }
      });
      const std::string which = " (instance " + std::to_string(instance) + ")";
      gpu::checkFinite(context, result, count, "smooth" + which);
      gpu::checkFinite(context, keys, keys.size() / sizeof(float), "scatter" + which, columnsCount);
    }
    rec.smoothMs = msSince(t);
  }

  // The RBF of a boundary stroke across its refinement passes: dense up to
  // kDenseSolveLimit points, else greedy; a greedy fit takes refinement's
  // points by extending (no fresh start) when none of them merges with a
  // point it has.
  struct StrokeSolve {
    std::size_t index;
    std::unique_ptr<edit::RbfGreedySolver> greedy;
    edit::RbfFit dense;
    const edit::RbfFit& fit() const { return greedy ? greedy->fit() : dense; }

    static void split(std::span<const edit::ConstraintPoint> points, std::vector<glm::dvec3>& xs,
                      std::vector<double>& ys) {
      xs.resize(points.size());
      ys.resize(points.size());
      for (std::size_t i = 0; i < points.size(); ++i) {
        xs[i] = points[i].position;
        ys[i] = points[i].value;
      }
    }
    Error failed(const Error& error) const {
      return Error("strokes[" + std::to_string(index) + "]: the RBF solve failed: " + error.what());
    }
    void solve(std::span<const edit::ConstraintPoint> points) {
      std::vector<glm::dvec3> xs;
      std::vector<double> ys;
      split(points, xs, ys);
      try {
        greedy.reset();
        if (points.size() > kDenseSolveLimit)
          greedy = std::make_unique<edit::RbfGreedySolver>(xs, ys, kGreedyTolerance);
        else
          dense = edit::solveRbf(xs, ys);
      } catch (const Error& error) {
        throw failed(error);
      }
    }
    // True when the greedy fit took `extra` as they are.
    bool extend(std::span<const edit::ConstraintPoint> extra) {
      if (!greedy) return false;
      std::vector<glm::dvec3> xs;
      std::vector<double> ys;
      split(extra, xs, ys);
      try {
        return greedy->extend(xs, ys);
      } catch (const Error& error) {
        throw failed(error);
      }
    }
  };

  void applyBoundary(std::size_t index, std::size_t instance, const edit::Stroke& stroke,
                     const edit::Footprint& fp, const mesh::Topology& topo,
                     const edit::PositionField& pos, EditedInstance& e, std::size_t k,
                     std::uint32_t column, StrokeRecord& rec) {
    const auto columnsCount = static_cast<std::size_t>(columns.size());
    const edit::FloatField term = termField(instance, stroke);
    const edit::FloatField current{e.keys[k].as<float>().data(), columnsCount, column};
    const double threshold = stroke.channel == edit::Channel::Specular
                                 ? log.shading.specularThreshold
                                 : log.shading.threshold;
    const auto brush =
        stroke.brush == edit::Brush::Light ? edit::BoundaryBrush::Light : edit::BoundaryBrush::Dark;

    auto t = Clock::now();
    std::vector<edit::ConstraintPoint> points =
        edit::extractConstraints(fp, topo, pos, term, current, threshold, brush);
    rec.constraintsMs = msSince(t);
    const bool hasBoundary =
        std::any_of(points.begin(), points.end(), [](const edit::ConstraintPoint& p) {
          return p.kind == edit::ConstraintPoint::Kind::Boundary;
        });
    if (!hasBoundary) {
      if (options.skipNoopStrokes) {
        rec.skipped = true;
        rec.note = "the painted area is already in the intended state: skipped";
        rec.fracCOk = 1.0;
        return;
      }
      throw Error(field(index, "samples") +
                  ": the boundary of the painted area yields no constraint (it is already " +
                  (brush == edit::BoundaryBrush::Light ? "lit" : "dark") +
                  "); pass --skip-noop-strokes to skip such strokes");
    }

    // o_k at D, kept for the keep constraints' reference and the metrics.
    t = Clock::now();
    for (std::uint32_t w : fp.vertices) {
      const std::uint32_t r = topo.representative[w];
      e.oldOffsets[r] = static_cast<float>(current.at(r));
    }
    const edit::FloatField old{e.oldOffsets.data(), 1, 0};
    const std::vector<glm::uvec2> targets = copiesOf(topo, fp.vertices);
    rec.transferMs += msSince(t);

    const bool refine = edit::refines(log, stroke);
    StrokeSolve solver{index, nullptr, {}};
    t = Clock::now();
    solver.solve(points);
    rec.solveMs += msSince(t);
    for (std::size_t pass = 0;; ++pass) {
      const edit::RbfFit& fit = solver.fit();
      rec.constraintPoints = points.size();
      rec.constraints = fit.centres.size();
      rec.solver = fit.method;
      rec.residual = fit.residual;
      rec.condition = fit.conditionEstimate;
      t = Clock::now();
      evaluateFit(instance, fit, targets, e.keys[k], column);
      rec.evalMs += msSince(t);
      if (!refine || pass == kMaxRefinePasses) break;
      t = Clock::now();
      const std::vector<edit::ConstraintPoint> extra =
          edit::refinementPoints(fp, topo, pos, term, old, current, threshold, brush);
      rec.constraintsMs += msSince(t);
      if (extra.empty()) break;
      t = Clock::now();
      const std::size_t before = points.size();
      points.insert(points.end(), extra.begin(), extra.end());
      points = edit::mergeConstraints(points, edit::kConstraintMergeTolerance * fp.radius);
      // nothing merged: the extra points are new, and a greedy fit extends
      if (points.size() != before + extra.size() || !solver.extend(extra)) solver.solve(points);
      rec.solveMs += msSince(t);
      rec.refinePasses = pass + 1;
    }
    const edit::RegionMetrics metrics =
        edit::regionMetrics(fp, topo, term, old, current, threshold, brush);
    rec.fracCOk = metrics.fracCOk;
    rec.regionError = metrics.regionError;
  }
};

Editor::Editor(gpu::Context& context, render::Renderer& renderer, const Shot& shot,
               const ReplayOptions& options)
    : impl_(std::make_unique<Impl>(context, renderer, shot, options)) {}

Editor::~Editor() = default;

void Editor::validate() const {
  for (std::size_t i = 0; i < impl_->log.strokes.size(); ++i) impl_->validateStroke(i);
}

StrokeRecord Editor::apply(std::size_t index) {
  return impl_->apply(index);
}

const std::vector<int>& Editor::keyframes() const {
  return impl_->keyframes;
}

const std::vector<std::pair<int, int>>& Editor::columns() const {
  return impl_->columns;
}

const mesh::Topology& Editor::topology(std::size_t instance) const {
  return impl_->topologyOf(instance);
}

const std::vector<std::uint32_t>& Editor::lastRegion() const {
  return impl_->lastRegion;
}

std::vector<render::OffsetBinding> Editor::offsetsAt(int frame, double* blendMs) {
  const auto start = Clock::now();
  std::vector<render::OffsetBinding> bindings;
  if (impl_->keyframes.empty()) return bindings;
  bindings.resize(impl_->edited.size());
  impl_->context.submit([&](VkCommandBuffer cb) {
    for (std::size_t i = 0; i < impl_->edited.size(); ++i) {
      if (!impl_->edited[i]) continue;
      impl_->recordFrameBlend(cb, i, frame);
    }
    gpu::passBarrier(cb);
  });
  for (std::size_t i = 0; i < impl_->edited.size(); ++i) {
    if (!impl_->edited[i]) continue;
    const gpu::Buffer& current = impl_->edited[i]->current;
    gpu::checkFinite(
        impl_->context, current, current.size() / sizeof(float),
        "blend (frame " + std::to_string(frame) + ", instance " + std::to_string(i) + ")",
        layout::kOffsetSlots);
    bindings[i].buffer = &current;
  }
  if (blendMs) *blendMs = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return bindings;
}

std::tuple<std::size_t, std::size_t, double> Editor::blendKey(int frame) const {
  return impl_->blendKey(frame);
}

std::vector<float> Editor::keyframeOffsets(std::size_t instance, std::size_t keyframe) const {
  if (!impl_->edited[instance]) return {};
  const auto data = impl_->edited[instance]->keys[keyframe].as<float>();
  return {data.begin(), data.end()};
}

}  // namespace locshade::replay
