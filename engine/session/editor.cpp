#include "session/editor.h"

#include <chrono>
#include <utility>

#include "edit/footprint.h"
#include "error.h"

namespace locshade::session {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::vector<std::uint32_t> vertexCounts(render::Renderer& renderer) {
  std::vector<std::uint32_t> counts;
  for (const render::InstanceBuffers& b : renderer.gpuScene().instances())
    counts.push_back(b.vertexCount);
  return counts;
}

}  // namespace

std::size_t StrokeChange::bytes() const {
  std::size_t n = sizeof(*this) + vertices.capacity() * sizeof(std::uint32_t) +
                  (before.capacity() + after.capacity()) * sizeof(float);
  if (removedKeyframe)
    for (const auto& [i, buffer] : removedKeyframe->buffers) n += buffer.size();
  if (removedLightKey)
    for (const auto& [i, buffer] : removedLightKey->buffers) n += buffer.size();
  return n;
}

Editor::Editor(gpu::Context& context, render::Renderer& renderer, const Shot& shot,
               const EditorSettings& settings)
    : context_(context),
      shot_(shot),
      settings_(settings),
      resolver_(shot, renderer),
      store_(context, vertexCounts(renderer)),
      passes_(context, settings_) {}

Editor::~Editor() = default;

void Editor::check(const edit::Stroke& stroke, std::size_t index) const {
  resolver_.check(stroke, index);
}

const gpu::Buffer& Editor::keyBuffer(const StrokeChange& change) const {
  switch (change.key) {
    case edit::KeyKind::Light:
      return store_.lightKey(change.instance,
                             *store_.findLightKey(change.column.light, change.lightDirection));
    case edit::KeyKind::Expression:
      return store_.delta(*store_.findDelta({change.instance, change.target}));
    case edit::KeyKind::Time:
      break;
  }
  return store_.keys(change.instance, *store_.timeline().find(change.frame));
}

gpu::Buffer& Editor::keyBuffer(const StrokeChange& change) {
  return const_cast<gpu::Buffer&>(std::as_const(*this).keyBuffer(change));
}

FrameLayers frameLayersAt(const scene::Scene& scene, const render::FrameState& state) {
  FrameLayers layers;
  for (const render::LightState& light : state.lights)
    layers.lightDirections.push_back(light.type == render::LightState::Type::Directional
                                         ? std::optional(light.direction)
                                         : std::nullopt);
  for (const scene::Instance& inst : scene.instances)
    layers.morphWeights.push_back(state.pose->weights[static_cast<std::size_t>(inst.node)]);
  return layers;
}

std::vector<float> Editor::readValues(const StrokeChange& change) const {
  const std::uint32_t column = *store_.columns().find(change.column);
  const std::size_t columns = store_.columns().size();
  const auto data = keyBuffer(change).as<const float>();
  std::vector<float> values;
  values.reserve(change.vertices.size());
  for (std::uint32_t v : change.vertices) values.push_back(data[std::size_t{v} * columns + column]);
  return values;
}

void Editor::writeValues(const StrokeChange& change, const std::vector<float>& values) {
  const std::uint32_t column = *store_.columns().find(change.column);
  const std::size_t columns = store_.columns().size();
  const auto data = keyBuffer(change).as<float>();
  for (std::size_t i = 0; i < change.vertices.size(); ++i)
    data[std::size_t{change.vertices[i]} * columns + column] = values[i];
}

StrokeRecord Editor::apply(const edit::Stroke& stroke, std::size_t index, StrokeChange* out) {
  const auto start = Clock::now();
  StrokeRecord rec;
  rec.index = index;
  rec.frame = stroke.frame;
  rec.brush = stroke.brush;
  rec.channel = stroke.channel;
  rec.light = stroke.light;

  rec.key = stroke.key;

  // ---- checks: nothing below changes the store until "commit" ----
  check(stroke, index);
  rec.posed = resolver_.pose(stroke.frame, stroke.expression);
  const ResolvedStroke resolved = resolver_.resolve(stroke, index);
  rec.bvhBuilt = resolver_.builtBvh();
  rec.poseMs = msSince(start);
  const std::size_t instance = resolved.instance;
  rec.instance = static_cast<int>(instance);
  // A stroke on a layered store (or keyed to light or expression) starts from
  // the frame's offsets of all three layers and adds its change to its key.
  const bool layered = stroke.key != edit::KeyKind::Time || store_.layered();
  FrameLayers layers;
  if (layered) layers = layersAt(stroke.frame, shot_.poseAt(stroke.frame, stroke.expression));
  if (stroke.key == edit::KeyKind::Light) {
    const auto& d = layers.lightDirections[static_cast<std::size_t>(stroke.light)];
    if (!d)
      throw Error("strokes[" + std::to_string(index) + "].key: a light key follows the direction " +
                  "of a directional light, and light " + std::to_string(stroke.light) +
                  " is not directional");
    rec.lightDirection = *d;
  }
  if (stroke.key == edit::KeyKind::Expression) {
    rec.morphTarget = shot_.expressionTarget(instance, *stroke.expression);
    if (rec.morphTarget < 0)
      throw Error("strokes[" + std::to_string(index) + "].expression: the painted primitive (" +
                  (resolver_.targetName(instance).empty()
                       ? "instance " + std::to_string(instance)
                       : "\"" + resolver_.targetName(instance) + "\"") +
                  ") has no morph target " + edit::describe(*stroke.expression) +
                  " (the scene's morph targets: " + shot_.expressionNames() + ")");
  }
  const mesh::Topology& topo = resolver_.topology(instance);
  const edit::PositionField positions = resolver_.positions(instance);
  const bool boundary = edit::isBoundary(stroke.brush);
  const double radius = stroke.radius * shot_.lengthUnit;
  const double band = boundary ? stroke.band * shot_.lengthUnit : 0.0;

  auto t = Clock::now();
  const edit::Footprint fp = edit::computeFootprint(topo, positions, resolved.centreline,
                                                    resolved.seeds, radius, radius + band);
  rec.footprintMs = msSince(t);
  rec.cVertices = fp.cCount;
  rec.dVertices = fp.size();
  if (fp.cCount == 0)
    throw Error("strokes[" + std::to_string(index) +
                "].radius: the painted area holds no vertex (radius " + std::to_string(radius) +
                " scene units is smaller than the triangles under the stroke)");

  // The offsets the stroke starts from: its keyframe's (or the seed of a new
  // one), 0 where its column or instance has none yet.
  const edit::ColumnKey columnKey = edit::columnKeyOf(stroke);
  const bool timeKey = stroke.key == edit::KeyKind::Time;
  std::optional<std::size_t> k = store_.timeline().find(stroke.frame);
  std::optional<std::uint32_t> column = store_.columns().find(columnKey);
  OffsetStore::PendingKeyframe pending;
  if (timeKey && !k) pending = store_.prepareKeyframe(stroke.frame);
  const bool newLightKey =
      stroke.key == edit::KeyKind::Light && !store_.findLightKey(stroke.light, rec.lightDirection);
  OffsetStore::PendingLightKey pendingLight;
  if (newLightKey)
    pendingLight = store_.prepareLightKey({stroke.light, rec.lightDirection, stroke.frame});
  edit::FloatField before;
  gpu::Buffer base;  // layered: the frame's offsets before the stroke
  if (column && store_.edited(instance)) {
    const gpu::Buffer* from = nullptr;
    if (layered) {
      base = store_.compose(instance, stroke.frame, layers);
      from = &base;
    } else {
      from = k ? &store_.keys(instance, *k) : pending.seedOf(instance);
    }
    before = {from->as<const float>().data(), store_.columns().size(), *column};
  }
  const double threshold = stroke.channel == edit::Channel::Specular
                               ? shot_.log->shading.specularThreshold
                               : shot_.log->shading.threshold;
  StrokeInputs in{stroke,
                  index,
                  instance,
                  topo,
                  positions,
                  resolver_.positionBuffer(instance),
                  resolver_.positionModel(instance),
                  resolver_.term(instance, columnKey),
                  fp,
                  before,
                  threshold,
                  boundary && edit::refines(*shot_.log, stroke),
                  shot_.bounds0.diagonal()};
  const std::unique_ptr<PreparedStroke> prepared =
      brushEntry(stroke.brush).prepare(passes_, in, rec);

  // ---- commit: the keyframe, column and instance, then the region ----
  StrokeChange change;
  change.instance = instance;
  change.frame = stroke.frame;
  change.column = columnKey;
  change.key = stroke.key;
  change.lightDirection = rec.lightDirection;
  change.target = rec.morphTarget;
  if (timeKey && !k) {
    k = store_.insertKeyframe(std::move(pending));
    change.newKeyframe = true;
  }
  if (newLightKey) {
    store_.insertLightKey(std::move(pendingLight));
    change.newLightKey = true;
  }
  if (!column) {
    column = store_.addColumn(columnKey);
    change.newColumn = true;
  }
  if (!store_.edited(instance)) {
    store_.addInstance(instance);
    change.newInstance = true;
  }
  if (stroke.key == edit::KeyKind::Expression && !store_.findDelta({instance, rec.morphTarget})) {
    store_.addDelta({instance, rec.morphTarget});
    change.newDelta = true;
  }
  change.vertices = strokeRegion(fp, topo, boundary);
  change.before = readValues(change);
  in.before = {};  // it may point at a seed buffer the store now owns and re-laid out
  const auto columns = static_cast<std::uint32_t>(store_.columns().size());
  try {
    if (!layered) {
      if (prepared) prepared->write(in, {store_.keys(instance, *k), columns, *column}, rec);
    } else if (prepared) {
      // The brush writes the new offsets into a copy of the frame's (in the
      // store's layout now); the key gains what the brush changed. `now` is
      // `base` again after the commit, equal but for the last bit where a new
      // light key's seed was summed on its own (prepare solved against
      // `base`); the difference stays inside the stroke's region, which undo
      // restores exactly.
      const gpu::Buffer now = store_.compose(instance, stroke.frame, layers);
      gpu::Buffer written = store_.copyOf(now, instance);
      prepared->write(in, {written, columns, *column}, rec);
      store_.addChange(keyBuffer(change), written, now, instance);
    }
  } catch (...) {
    undo(change);  // a failure no check foresaw: put back what the stroke wrote
    throw;
  }
  change.after = readValues(change);
  lastRegion_ = change.vertices;
  rec.undoBytes = change.bytes();
  rec.totalMs = msSince(start);
  if (out) *out = std::move(change);
  return rec;
}

void Editor::undo(StrokeChange& change) {
  writeValues(change, change.before);
  if (change.newDelta) store_.removeDelta(*store_.findDelta({change.instance, change.target}));
  if (change.newInstance) store_.removeInstance(change.instance);
  if (change.newColumn) store_.removeLastColumn();
  if (change.newLightKey)
    change.removedLightKey =
        store_.removeLightKey(*store_.findLightKey(change.column.light, change.lightDirection));
  if (change.newKeyframe)
    change.removedKeyframe = store_.removeKeyframe(*store_.timeline().find(change.frame));
}

void Editor::redo(StrokeChange& change) {
  if (change.newKeyframe) {
    store_.insertKeyframe(std::move(*change.removedKeyframe));
    change.removedKeyframe.reset();
  }
  if (change.newLightKey) {
    store_.insertLightKey(std::move(*change.removedLightKey));
    change.removedLightKey.reset();
  }
  if (change.newColumn) store_.addColumn(change.column);
  if (change.newInstance) store_.addInstance(change.instance);
  if (change.newDelta) store_.addDelta({change.instance, change.target});
  writeValues(change, change.after);
}

std::vector<render::OffsetBinding> Editor::offsetsAt(const render::FrameState& state, int frame,
                                                     double* blendMs) {
  const auto start = Clock::now();
  std::vector<render::OffsetBinding> bindings =
      store_.layered() ? store_.blendFrame(frame, frameLayersAt(*shot_.scene, state))
                       : store_.blendFrame(frame);
  if (blendMs) *blendMs = msSince(start);
  return bindings;
}

std::vector<render::OffsetBinding> Editor::offsetsAt(int frame, double* blendMs) {
  const scene::Pose pose = shot_.poseAt(frame);
  return offsetsAt(shot_.frameState(frame, pose), frame, blendMs);
}

}  // namespace locshade::session
