#include "session/editor.h"

#include <chrono>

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

std::vector<float> Editor::readValues(const StrokeChange& change) const {
  const std::size_t k = *store_.timeline().find(change.frame);
  const std::uint32_t column = *store_.columns().find(change.column);
  const std::size_t columns = store_.columns().size();
  const auto data = store_.keys(change.instance, k).as<const float>();
  std::vector<float> values;
  values.reserve(change.vertices.size());
  for (std::uint32_t v : change.vertices) values.push_back(data[std::size_t{v} * columns + column]);
  return values;
}

void Editor::writeValues(const StrokeChange& change, const std::vector<float>& values) {
  const std::size_t k = *store_.timeline().find(change.frame);
  const std::uint32_t column = *store_.columns().find(change.column);
  const std::size_t columns = store_.columns().size();
  const auto data = store_.keys(change.instance, k).as<float>();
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

  // ---- checks: nothing below changes the store until "commit" ----
  check(stroke, index);
  rec.posed = resolver_.pose(stroke.frame);
  const ResolvedStroke resolved = resolver_.resolve(stroke, index);
  rec.bvhBuilt = resolver_.builtBvh();
  rec.poseMs = msSince(start);
  const std::size_t instance = resolved.instance;
  rec.instance = static_cast<int>(instance);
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
  std::optional<std::size_t> k = store_.timeline().find(stroke.frame);
  std::optional<std::uint32_t> column = store_.columns().find(columnKey);
  OffsetStore::PendingKeyframe pending;
  if (!k) pending = store_.prepareKeyframe(stroke.frame);
  edit::FloatField before;
  if (column && store_.edited(instance)) {
    const gpu::Buffer* from = k ? &store_.keys(instance, *k) : pending.seedOf(instance);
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
  if (!k) {
    k = store_.insertKeyframe(std::move(pending));
    change.newKeyframe = true;
  }
  if (!column) {
    column = store_.addColumn(columnKey);
    change.newColumn = true;
  }
  if (!store_.edited(instance)) {
    store_.addInstance(instance);
    change.newInstance = true;
  }
  change.vertices = strokeRegion(fp, topo, boundary);
  change.before = readValues(change);
  in.before = {};  // it may point at a seed buffer the store now owns and re-laid out
  const OffsetTarget target{store_.keys(instance, *k),
                            static_cast<std::uint32_t>(store_.columns().size()), *column};
  try {
    if (prepared) prepared->write(in, target, rec);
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
  if (change.newInstance) store_.removeInstance(change.instance);
  if (change.newColumn) store_.removeLastColumn();
  if (change.newKeyframe)
    change.removedKeyframe = store_.removeKeyframe(*store_.timeline().find(change.frame));
}

void Editor::redo(StrokeChange& change) {
  if (change.newKeyframe) {
    store_.insertKeyframe(std::move(*change.removedKeyframe));
    change.removedKeyframe.reset();
  }
  if (change.newColumn) store_.addColumn(change.column);
  if (change.newInstance) store_.addInstance(change.instance);
  writeValues(change, change.after);
}

std::vector<render::OffsetBinding> Editor::offsetsAt(int frame, double* blendMs) {
  const auto start = Clock::now();
  std::vector<render::OffsetBinding> bindings = store_.blendFrame(frame);
  if (blendMs) *blendMs = msSince(start);
  return bindings;
}

}  // namespace locshade::session
