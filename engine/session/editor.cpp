#include "session/editor.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "clock.h"
#include "edit/constraints.h"
#include "edit/footprint.h"
#include "error.h"
#include "text.h"

namespace locshade::session {
namespace {

std::vector<std::uint32_t> vertexCounts(render::Renderer& renderer) {
  std::vector<std::uint32_t> counts;
  for (const render::InstanceBuffers& b : renderer.gpuScene().instances())
    counts.push_back(b.vertexCount);
  return counts;
}

std::string field(std::size_t index, const std::string& name) {
  return "strokes[" + std::to_string(index) + "]." + name;
}

}  // namespace

// What apply's steps hand on: the stroke resolved to its instance and key,
// and the offsets it starts from.
struct Editor::Draft {
  const edit::Stroke& stroke;
  std::size_t index;
  ResolvedStroke resolved;
  KeyRef key;
  edit::ColumnKey column;
  // Whether the key's buffer is not the frame's offsets as they are (a key
  // beyond time, or any key once such keys exist): the stroke then starts
  // from the frame's composed offsets and adds its change to the key.
  bool composed = false;
  FrameLayers layers;                // composed: what the frame's keys blend by
  std::optional<PendingKey> newKey;  // the key, when the store does not have it yet
  gpu::Buffer baseBuffer;            // composed: the frame's offsets before the stroke
  edit::FloatField before;           // the offsets the stroke starts from (0: none yet)
};

std::size_t StrokeChange::bytes() const {
  std::size_t n = sizeof(*this) + grew.capacity() * sizeof(Growth) +
                  vertices.capacity() * sizeof(std::uint32_t) +
                  (before.capacity() + after.capacity()) * sizeof(float);
  if (removedKey) n += removedKey->bytes();
  return n;
}

Editor::Editor(gpu::Context& context, render::Renderer& renderer, const Shot& shot,
               const EditorSettings& settings)
    : context_(context),
      shot_(shot),
      settings_(settings),
      resolver_(shot, renderer),
      store_(context, vertexCounts(renderer)),
      composer_(store_),
      passes_(context, settings_) {}

Editor::~Editor() = default;

void Editor::check(const edit::Stroke& stroke, std::size_t index) const {
  resolver_.check(stroke, index);
}

std::vector<float> Editor::readValues(const StrokeChange& change) const {
  const std::uint32_t column = *store_.columns().find(change.column);
  const std::size_t columns = store_.columns().size();
  const auto data = store_.buffer(change.instance, change.key).as<const float>();
  std::vector<float> values;
  values.reserve(change.vertices.size());
  for (std::uint32_t v : change.vertices) values.push_back(data[std::size_t{v} * columns + column]);
  return values;
}

void Editor::writeValues(const StrokeChange& change, const std::vector<float>& values) {
  const std::uint32_t column = *store_.columns().find(change.column);
  const std::size_t columns = store_.columns().size();
  const auto data = store_.buffer(change.instance, change.key).as<float>();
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
  rec.radius = stroke.radius;

  // ---- checks: nothing below changes the store until commit ----
  check(stroke, index);
  Draft draft{stroke, index, {}, {}, edit::columnKeyOf(stroke)};
  resolve(draft, rec);
  rec.poseMs = msSince(start);
  const edit::Footprint fp = footprint(draft, rec);
  base(draft);
  const std::size_t instance = draft.resolved.instance;
  const bool boundary = edit::isBoundary(stroke.brush);
  const double threshold = stroke.channel == edit::Channel::Specular
                               ? shot_.log->shading.specularThreshold
                               : shot_.log->shading.threshold;
  StrokeInputs in{stroke,
                  index,
                  instance,
                  resolver_.topology(instance),
                  resolver_.positions(instance),
                  resolver_.positionBuffer(instance),
                  resolver_.positionModel(instance),
                  resolver_.term(instance, draft.column),
                  fp,
                  draft.before,
                  threshold,
                  boundary && edit::refines(*shot_.log, stroke),
                  shot_.bounds0.diagonal()};
  const std::unique_ptr<PreparedStroke> prepared =
      brushEntry(stroke.brush).prepare(passes_, in, rec);

  // ---- commit: the key, column and instance, then the region ----
  StrokeChange change = commit(draft, fp);
  in.before = {};  // it may point at a seed buffer the store now owns and re-laid out
  write(draft, in, prepared.get(), change, rec);
  // An expression key's stroke is painted on the expression posed alone,
  // which no frame shows: nothing to check it against.
  if (boundary && prepared && stroke.key != edit::KeyKind::Expression) checkSamples(draft, in, rec);
  lastRegion_ = change.vertices;
  rec.undoBytes = change.bytes();
  rec.totalMs = msSince(start);
  if (out) *out = std::move(change);
  return rec;
}

// Poses the stroke's frame, resolves its samples and the key it edits.
void Editor::resolve(Draft& d, StrokeRecord& rec) {
  const edit::Stroke& stroke = d.stroke;
  rec.posed = resolver_.pose(stroke.frame, stroke.expression);
  d.resolved = resolver_.resolve(stroke, d.index);
  rec.bvhBuilt = resolver_.builtBvh();
  rec.bvhMs = resolver_.bvhMs();
  const std::size_t instance = d.resolved.instance;
  rec.instance = static_cast<int>(instance);
  const PosedFrame& frame = resolver_.posed();
  d.composed = stroke.key != edit::KeyKind::Time || store_.layered();
  if (d.composed) d.layers = frameLayersAt(*shot_.scene, frame.state());
  switch (stroke.key) {
    case edit::KeyKind::Time:
      d.key = KeyRef::time(stroke.frame);
      break;
    case edit::KeyKind::Light: {
      const render::LightState& light =
          frame.state().lights[static_cast<std::size_t>(stroke.light)];
      if (light.type != render::LightState::Type::Directional)
        throw Error(field(d.index, "key") +
                    ": a light key follows the direction of a directional light, and light " +
                    std::to_string(stroke.light) + " is not directional");
      rec.lightDirection = light.direction;
      d.key = KeyRef::lightKey(stroke.light, light.direction, stroke.frame);
      break;
    }
    case edit::KeyKind::Expression: {
      rec.morphTarget = shot_.expressionTarget(instance, *stroke.expression);
      if (rec.morphTarget < 0) {
        const std::string name = resolver_.targetName(instance);
        throw Error(field(d.index, "expression") + ": the painted primitive (" +
                    (name.empty() ? "instance " + std::to_string(instance) : quote(name)) +
                    ") has no morph target " + edit::describe(*stroke.expression) +
                    " (the scene's morph targets: " + shot_.expressionNames() + ")");
      }
      d.key = KeyRef::delta(instance, rec.morphTarget);
      break;
    }
  }
}

// A brush smaller than edit::kMinRadiusFraction of the scene's size reaches
// no point between vertices that its 32-bit float positions tell apart, and
// its constraint points (merged within kConstraintMergeTolerance of the
// radius) would not be either: refused by the field that makes it so.
void Editor::checkRadius(const Draft& d, double radius) const {
  const scene::Bounds& b = shot_.bounds0;
  const double size =
      std::max({b.diagonal(), std::abs(b.min.x), std::abs(b.min.y), std::abs(b.min.z),
                std::abs(b.max.x), std::abs(b.max.y), std::abs(b.max.z)});
  const double smallest = edit::kMinRadiusFraction * size;
  const bool diagonal = shot_.lengthUnit != 1.0;
  const std::string given =
      formatNumber(d.stroke.radius) +
      (diagonal ? " of the diagonal (" + formatNumber(radius) + " scene units)" : " scene units");
  if (!(radius <= edit::kMaxCoordinate))
    throw Error(field(d.index, "radius") + ": " + given + " is past " +
                formatNumber(edit::kMaxCoordinate) +
                " scene units, the largest coordinate a log may name");
  if (radius >= smallest) return;
  throw Error(field(d.index, "radius") + ": " + given +
              " is below the smallest brush this scene resolves, " +
              formatNumber(edit::kMinRadiusFraction) + " of its size " + formatNumber(size) + " (" +
              formatNumber(smallest) +
              " scene units): points closer than that are one point in its 32-bit float "
              "coordinates");
}

// C and D around the stroke's centreline (paper section 3.2).
edit::Footprint Editor::footprint(const Draft& d, StrokeRecord& rec) const {
  const edit::Stroke& stroke = d.stroke;
  const std::size_t instance = d.resolved.instance;
  const double radius = stroke.radius * shot_.lengthUnit;
  const double band = edit::isBoundary(stroke.brush) ? stroke.band * shot_.lengthUnit : 0.0;
  checkRadius(d, radius);
  const auto t = Clock::now();
  edit::Footprint fp =
      edit::computeFootprint(resolver_.topology(instance), resolver_.positions(instance),
                             d.resolved.centreline, d.resolved.seeds, radius, radius + band);
  rec.footprintMs = msSince(t);
  rec.cVertices = fp.cCount;
  rec.dVertices = fp.size();
  if (fp.cCount == 0)
    throw Error(field(d.index, "radius") + ": the painted area holds no vertex (radius " +
                std::to_string(radius) +
                " scene units is smaller than the triangles under the stroke)");
  return fp;
}

// The offsets the stroke starts from: its key's (or a new key's seed), or
// the frame's composed offsets; 0 where its column or instance has none yet.
void Editor::base(Draft& d) {
  const std::size_t instance = d.resolved.instance;
  const std::optional<std::size_t> k = store_.find(d.key);
  if (!k) d.newKey = store_.prepare(d.key, composer_);
  const std::optional<std::uint32_t> column = store_.columns().find(d.column);
  if (!column || !store_.edited(instance)) return;
  const gpu::Buffer* from = nullptr;
  if (d.composed) {
    d.baseBuffer = composer_.compose(instance, d.stroke.frame, d.layers);
    from = &d.baseBuffer;
  } else {
    from = k ? &store_.buffer(instance, d.key) : d.newKey->bufferOf(instance);
  }
  d.before = {from->as<const float>().data(), store_.columns().size(), *column};
}

// Grows what the stroke needs (its key, column, instance) and records the
// region's values before the stroke.
StrokeChange Editor::commit(Draft& d, const edit::Footprint& fp) {
  StrokeChange change;
  change.key = d.key;
  change.instance = d.resolved.instance;
  change.column = d.column;
  if (d.newKey) {
    store_.insert(std::move(*d.newKey));
    change.grew.push_back(StrokeChange::Growth::Key);
  }
  if (!store_.columns().find(d.column)) {
    store_.addColumn(d.column);
    change.grew.push_back(StrokeChange::Growth::Column);
  }
  if (!store_.edited(change.instance)) {
    store_.addInstance(change.instance);
    change.grew.push_back(StrokeChange::Growth::Instance);
  }
  change.vertices =
      strokeRegion(fp, resolver_.topology(change.instance), edit::isBoundary(d.stroke.brush));
  change.before = readValues(change);
  return change;
}

// The brush writes its edit; a failure no check foresaw puts back what the
// stroke wrote and grew.
void Editor::write(Draft& d, StrokeInputs& in, PreparedStroke* prepared, StrokeChange& change,
                   StrokeRecord& rec) {
  const std::size_t instance = change.instance;
  const auto columns = static_cast<std::uint32_t>(store_.columns().size());
  const std::uint32_t column = *store_.columns().find(d.column);
  try {
    if (prepared && !d.composed) {
      prepared->write(in, {store_.buffer(instance, d.key), columns, column}, rec);
    } else if (prepared) {
      // The brush writes the new offsets into a copy of the frame's (in the
      // store's layout now); the key gains what the brush changed. `now` is
      // the base again after the commit, equal but for the last bit where a
      // new light key's seed was summed on its own (prepare solved against
      // the base); the difference stays inside the stroke's region, which
      // undo restores exactly.
      const gpu::Buffer now = composer_.compose(instance, d.stroke.frame, d.layers);
      gpu::Buffer written = composer_.copyOf(now, instance);
      prepared->write(in, {written, columns, column}, rec);
      composer_.addChange(store_.buffer(instance, d.key), written, now, instance);
    }
  } catch (...) {
    undo(change);
    throw;
  }
  change.after = readValues(change);
  // Finite by construction in every build (the GPU passes' own checks run
  // only with validation): a stroke whose result is not is put back.
  for (std::size_t i = 0; i < change.after.size(); ++i) {
    if (std::isfinite(change.after[i])) continue;
    const float value = change.after[i];
    undo(change);
    throw Error(field(d.index, "brush") + ": the " + edit::describe(d.stroke.brush) +
                " stroke's offset at vertex " + std::to_string(change.vertices[i]) + " is " +
                formatNumber(value) + ", not finite (nothing changed)");
  }
}

void Editor::checkSamples(const Draft& d, const StrokeInputs& in, StrokeRecord& rec) {
  const std::vector<SurfaceHit>& hits = d.resolved.hits;
  if (hits.empty()) return;
  const std::size_t instance = d.resolved.instance;
  // The frame's offsets now: the key itself, or the frame's composition.
  gpu::Buffer composed;
  const gpu::Buffer* from = &store_.buffer(instance, d.key);
  if (d.composed) {
    composed = composer_.compose(instance, d.stroke.frame, d.layers);
    from = &composed;
  }
  const edit::FloatField offsets{from->as<const float>().data(), store_.columns().size(),
                                 *store_.columns().find(d.column)};
  const std::vector<std::uint32_t>& indices =
      shot_.scene->primitive(shot_.scene->instances[instance]).indices;
  std::vector<double> edges;
  double reach = 0.0;
  for (const SurfaceHit& hit : hits) {
    const std::uint32_t* corner = &indices[3 * std::size_t{hit.triangle}];
    double value = 0.0;  // interpolated as the raster pass interpolates it
    for (int c = 0; c < 3; ++c)
      value += hit.barycentric[c] * (in.term.at(corner[c]) + offsets.at(corner[c]));
    const bool painted =
        d.stroke.brush == edit::Brush::Dark ? value < in.threshold : value >= in.threshold;
    if (painted) continue;
    ++rec.samplesWrong;
    double farthest = 0.0;  // of the corners, from the centreline
    for (int c = 0; c < 3; ++c) {
      const glm::dvec3 p = in.positions.at(corner[c]);
      edges.push_back(glm::length(in.positions.at(corner[(c + 1) % 3]) - p));
      farthest = std::max(farthest, edit::distanceToPolyline(p, d.resolved.centreline));
    }
    // A corner outside C: the brush is finer than the mesh there.
    if (farthest > in.footprint.radius) {
      ++rec.samplesCoarse;
      reach = std::max(reach, farthest);
    }
  }
  rec.samplesChecked = hits.size();
  if (edges.empty()) return;
  std::nth_element(edges.begin(), edges.begin() + std::ptrdiff_t(edges.size() / 2), edges.end());
  rec.sampleEdge = edges[edges.size() / 2] / shot_.lengthUnit;
  rec.reachRadius = reach / shot_.lengthUnit;
}

void Editor::undo(StrokeChange& change) {
  writeValues(change, change.before);
  for (auto g = change.grew.rbegin(); g != change.grew.rend(); ++g) {
    switch (*g) {
      case StrokeChange::Growth::Key:
        change.removedKey = store_.remove(change.key);
        break;
      case StrokeChange::Growth::Column:
        store_.removeLastColumn();
        break;
      case StrokeChange::Growth::Instance:
        store_.removeInstance(change.instance);
        break;
    }
  }
}

void Editor::redo(StrokeChange& change) {
  for (const StrokeChange::Growth g : change.grew) {
    switch (g) {
      case StrokeChange::Growth::Key:
        store_.insert(std::move(*change.removedKey));
        change.removedKey.reset();
        break;
      case StrokeChange::Growth::Column:
        store_.addColumn(change.column);
        break;
      case StrokeChange::Growth::Instance:
        store_.addInstance(change.instance);
        break;
    }
  }
  writeValues(change, change.after);
}

std::vector<render::OffsetBinding> Editor::offsetsAt(const PosedFrame& frame, double* blendMs) {
  const auto start = Clock::now();
  std::vector<render::OffsetBinding> bindings =
      store_.layered()
          ? composer_.blendFrame(frame.frame(), frameLayersAt(*shot_.scene, frame.state()))
          : composer_.blendFrame(frame.frame());
  if (blendMs) *blendMs = msSince(start);
  return bindings;
}

std::vector<render::OffsetBinding> Editor::offsetsWithoutLightKeysAt(const PosedFrame& frame) {
  if (!store_.layered()) return composer_.blendFrame(frame.frame());
  FrameLayers layers = frameLayersAt(*shot_.scene, frame.state());
  // A light without a direction contributes no light key (FrameLayers).
  for (auto& direction : layers.lightDirections) direction.reset();
  return composer_.blendFrame(frame.frame(), layers);
}

}  // namespace locshade::session
