#include "bench_common.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>

#include "error.h"
#include "mesh/bvh.h"
#include "render/view.h"
#include "session/editor.h"

namespace locshade::bench {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::size_t repsFor(double warmupMs, std::size_t reps, double budgetMs) {
  if (warmupMs <= 0.0) return reps;
  if (warmupMs > 2.0 * budgetMs) return 0;  // the warm-up run is the one sample
  // at least 3 while 3 runs take at most twice the budget, else 1
  const auto fit = static_cast<std::size_t>(budgetMs / warmupMs);
  const std::size_t floor = warmupMs * 3.0 <= 2.0 * budgetMs ? 3 : 1;
  return std::clamp<std::size_t>(fit, std::min(floor, reps), reps);
}

SceneRig::SceneRig(gpu::Context& context, scene::Scene s) : scene(std::move(s)) {
  render::RenderSettings settings;
  settings.width = 64;  // the benchmark never rasterises; keep the target small
  settings.height = 36;
  renderer = std::make_unique<render::Renderer>(context, scene, settings);
  for (const scene::Instance& inst : scene.instances) {
    const scene::Primitive& prim = scene.primitive(inst);
    topologies.push_back(mesh::buildTopology(prim.positions, prim.indices));
  }
}

std::size_t SceneRig::vertexCount() const {
  std::size_t n = 0;
  for (const scene::Instance& inst : scene.instances) n += scene.primitive(inst).vertexCount();
  return n;
}

PosedFields poseFields(SceneRig& rig, const session::Shot& shot, const edit::Stroke& stroke,
                       std::size_t instance, const float* offsets, std::size_t columns,
                       std::size_t column) {
  PosedFields p;
  p.pose = shot.poseAt(stroke.frame);
  const render::FrameState state = shot.frameState(stroke.frame, p.pose);
  rig.renderer->computePasses(state);
  p.instance = instance;
  const render::InstanceBuffers& b = rig.renderer->gpuScene().instances()[instance];
  StrokeFields& f = p.fields;
  f.topology = &rig.topologies[instance];
  f.positions.data = b.shadedPos().as<float>().data();
  f.positionBuffer = &b.shadedPos();
  if (!b.deforms()) {
    f.model = glm::dmat4(scene::instanceMatrix(rig.scene, p.pose, rig.scene.instances[instance]));
    f.positions.transformed = true;
    f.positions.transform = f.model;
  }
  // as the editor's termField: [vertex][light][2] over the posed lights
  f.term = {b.terms.as<float>().data(), state.lights.size() * 2,
            static_cast<std::size_t>(stroke.light) * 2 +
                (stroke.channel == edit::Channel::Specular ? 1 : 0)};
  f.offset = {offsets, columns, column};
  return p;
}

namespace {

std::pair<glm::dvec3, glm::dvec3> screenRay(const session::Shot& shot, int frame, glm::dvec2 uv) {
  const scene::Pose pose = shot.poseAt(frame);
  const render::FrameState state = shot.frameState(frame, pose);
  const glm::dmat4 viewProj = render::projectionMatrix(state.camera, shot.aspect, shot.bounds0) *
                              render::viewMatrix(state.camera);
  const glm::dmat4 inverse = glm::inverse(viewProj);
  const glm::dvec2 ndc = 2.0 * uv - 1.0;
  glm::dvec4 nearPoint = inverse * glm::dvec4(ndc, 0.0, 1.0);
  glm::dvec4 farPoint = inverse * glm::dvec4(ndc, 1.0, 1.0);
  nearPoint /= nearPoint.w;
  farPoint /= farPoint.w;
  return {glm::dvec3(nearPoint), glm::dvec3(farPoint) - glm::dvec3(nearPoint)};
}

int targetInstance(const scene::Scene& scene, const edit::Stroke& stroke) {
  if (!stroke.target) return scene.instances.size() == 1 ? 0 : -1;
  for (std::size_t i = 0; i < scene.instances.size(); ++i)
    if (scene.nodes[static_cast<std::size_t>(scene.instances[i].node)].name == *stroke.target)
      return int(i);
  for (std::size_t i = 0; i < scene.instances.size(); ++i)
    if (scene.meshes[static_cast<std::size_t>(scene.instances[i].mesh)].name == *stroke.target)
      return int(i);
  return -1;
}

}  // namespace

Resolved resolveStroke(SceneRig& rig, const session::Shot& shot, const edit::Stroke& stroke) {
  const scene::Pose pose = shot.poseAt(stroke.frame);
  const render::FrameState state = shot.frameState(stroke.frame, pose);
  rig.renderer->computePasses(state);
  const auto positionsOf = [&](std::size_t i) {
    const render::InstanceBuffers& b = rig.renderer->gpuScene().instances()[i];
    edit::PositionField f;
    f.data = b.shadedPos().as<float>().data();
    if (!b.deforms()) {
      f.transformed = true;
      f.transform = glm::dmat4(scene::instanceMatrix(rig.scene, pose, rig.scene.instances[i]));
    }
    return f;
  };
  std::vector<std::unique_ptr<mesh::Bvh>> bvhs(rig.scene.instances.size());
  const auto bvhOf = [&](std::size_t i) -> const mesh::Bvh& {
    if (!bvhs[i]) {
      const edit::PositionField f = positionsOf(i);
      const std::size_t n = rig.scene.primitive(rig.scene.instances[i]).vertexCount();
      std::vector<glm::vec3> world(n);
      for (std::size_t v = 0; v < n; ++v) world[v] = glm::vec3(f.at(static_cast<std::uint32_t>(v)));
      bvhs[i] =
          std::make_unique<mesh::Bvh>(world, rig.scene.primitive(rig.scene.instances[i]).indices);
    }
    return *bvhs[i];
  };
  Resolved r;
  int instance = stroke.target ? targetInstance(rig.scene, stroke) : -1;
  StrokeGeometry& g = r.geometry;
  for (const edit::Sample& sample : stroke.samples) {
    if (std::holds_alternative<edit::VertexSample>(sample) ||
        std::holds_alternative<edit::TriangleSample>(sample)) {
      instance = targetInstance(rig.scene, stroke);
      if (instance < 0) throw Error("bench: vertex/triangle samples need a single target");
      const auto i = static_cast<std::size_t>(instance);
      const edit::PositionField pos = positionsOf(i);
      const mesh::Topology& topo = rig.topologies[i];
      if (const auto* v = std::get_if<edit::VertexSample>(&sample)) {
        g.centreline.push_back(pos.at(v->vertex));
        g.seeds.push_back(topo.weldOf[v->vertex]);
      } else {
        const auto& t = std::get<edit::TriangleSample>(sample);
        const auto& idx = rig.scene.primitive(rig.scene.instances[i]).indices;
        glm::dvec3 p(0.0);
        for (std::uint32_t c = 0; c < 3; ++c)
          p += t.barycentric[int(c)] * pos.at(idx[3 * t.triangle + c]);
        g.centreline.push_back(p);
        for (std::uint32_t c = 0; c < 3; ++c) g.seeds.push_back(topo.triangles[3 * t.triangle + c]);
      }
      continue;
    }
    std::function<std::optional<mesh::SurfacePoint>(const mesh::Bvh&)> query;
    if (const auto* w = std::get_if<edit::WorldPoint>(&sample)) {
      query = [p = w->position](const mesh::Bvh& b) { return b.closestPoint(p); };
    } else {
      const auto [origin, direction] =
          screenRay(shot, stroke.frame, std::get<edit::ScreenSample>(sample).uv);
      query = [o = origin, d = direction](const mesh::Bvh& b) { return b.raycast(o, d); };
    }
    int best = -1;
    mesh::SurfacePoint hit;
    for (std::size_t i = 0; i < rig.scene.instances.size(); ++i) {
      if (instance >= 0 && int(i) != instance) continue;
      const auto h = query(bvhOf(i));
      if (h && (best < 0 || h->distance < hit.distance)) {
        best = int(i);
        hit = *h;
      }
    }
    if (best < 0) throw Error("bench: a sample hits no surface");
    instance = best;
    g.centreline.push_back(hit.position);
    const mesh::Topology& topo = rig.topologies[static_cast<std::size_t>(best)];
    for (std::uint32_t c = 0; c < 3; ++c) g.seeds.push_back(topo.triangles[3 * hit.triangle + c]);
  }
  if (instance < 0) throw Error("bench: the stroke has no samples");
  r.instance = static_cast<std::size_t>(instance);
  g.radius = stroke.radius * shot.lengthUnit;
  g.band = stroke.band * shot.lengthUnit;
  g.brush =
      stroke.brush == edit::Brush::Light ? edit::BoundaryBrush::Light : edit::BoundaryBrush::Dark;
  g.threshold = stroke.channel == edit::Channel::Specular ? shot.log->shading.specularThreshold
                                                          : shot.log->shading.threshold;
  return r;
}

EditorRun runEditor(gpu::Context& context, SceneRig& rig, const session::Shot& shot,
                    std::size_t timed, std::size_t extra, bool cpuReference, bool keep) {
  session::EditorSettings options;
  options.cpuReference = cpuReference;
  session::Editor editor(context, *rig.renderer, shot, options);
  EditorRun run;
  for (std::size_t j = 0; j < timed; ++j) editor.apply(shot.log->strokes[j], j);
  const edit::Stroke& stroke = shot.log->strokes[timed];
  const auto column =
      std::find(editor.columns().begin(), editor.columns().end(), edit::columnKeyOf(stroke)) -
      editor.columns().begin();
  run.columns = editor.columns().size();
  run.column = static_cast<std::size_t>(column);
  std::vector<std::vector<float>> beforeAll;  // per instance (empty: unedited)
  if (keep && !editor.keyframes().empty()) {
    const auto bindings = editor.offsetsAt(stroke.frame);
    beforeAll.resize(bindings.size());
    for (std::size_t i = 0; i < bindings.size(); ++i) {
      if (!bindings[i].buffer) continue;
      const auto data = bindings[i].buffer->as<float>();
      beforeAll[i].assign(data.begin(), data.end());
    }
  }
  run.stroke = editor.apply(shot.log->strokes[timed], timed);
  for (std::size_t j = 1; j <= extra; ++j) {
    const session::StrokeRecord rec = editor.apply(shot.log->strokes[timed + j], timed + j);
    if (j == 1) run.extra = rec;
  }
  if (keep) {
    const auto instance = static_cast<std::size_t>(run.stroke.instance);
    const auto& keys = editor.keyframes();
    const auto k = static_cast<std::size_t>(
        std::lower_bound(keys.begin(), keys.end(), stroke.frame) - keys.begin());
    run.after = editor.keyframeOffsets(instance, k);
    if (instance < beforeAll.size()) run.before = std::move(beforeAll[instance]);
    if (run.before.size() != run.after.size()) run.before.assign(run.after.size(), 0.0f);
  }
  return run;
}

CsvWriter::CsvWriter(const std::string& path) : out_(path) {
  out_ << "section,case,variant,path,mesh_vertices,d_vertices,c_vertices,constraints_extracted,"
          "centres,refine_passes,reps,pose_ms,footprint_ms,constraints_ms,solve_ms,evaluation_ms,"
          "smoothing_ms,transfer_ms,total_ms,residual,frac_c_ok,region_error,max_abs_delta_o,"
          "method\n";
}

void CsvWriter::write(const Row& r) {
  const auto num = [&](double v) -> std::ostream& {
    if (v < 0.0) return out_ << "";
    return out_ << std::setprecision(6) << v;
  };
  std::string method = r.method;
  std::replace(method.begin(), method.end(), ',', ';');
  out_ << r.section << ',' << r.caseName << ',' << r.variant << ',' << r.path << ','
       << r.meshVertices << ',' << r.dVertices << ',' << r.cVertices << ',' << r.extracted << ','
       << r.centres << ',' << r.refinePasses << ',' << r.reps << ',';
  for (double v :
       {r.poseMs, r.ms.footprint, r.ms.constraints, r.ms.solve, r.ms.evaluation, r.ms.smoothing,
        r.ms.transfer, r.ms.total, r.residual, r.fracCOk, r.regionError, r.maxDeltaO}) {
    num(v) << ',';
  }
  out_ << '"' << method << "\"\n";
}

}  // namespace locshade::bench
