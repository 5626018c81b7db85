#pragma once
// Applies strokes (paper sections 3.2-3.5) to the keyframe store, one at a
// time and transactionally: every check a stroke can fail runs before
// anything changes, and what a stroke changed is kept so that it can be
// undone and redone exactly. Rooms it drives: SurfaceResolver (pose, targets,
// samples), the brush table (brushes.h), OffsetStore (keyframe buffers).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "edit/keyframes.h"
#include "edit/stroke_log.h"
#include "gpu/context.h"
#include "mesh/topology.h"
#include "render/renderer.h"
#include "session/brushes.h"
#include "session/offset_store.h"
#include "session/record.h"
#include "session/resolver.h"
#include "session/settings.h"
#include "session/shot.h"

namespace locshade::session {

// What one applied stroke changed, enough to undo and redo it bit for bit:
// the values it overwrote (and wrote) in one column of one keyframe buffer,
// over its region only, and whether it created that keyframe, column or
// instance. Memory: 12 bytes per glTF vertex of the region (index, before,
// after), plus, while undone, a keyframe it created (its buffers, kept for
// redo).
struct StrokeChange {
  std::size_t instance = 0;
  int frame = 0;
  edit::ColumnKey column;
  // Which key buffer the stroke wrote: time keyframe `frame`, the light key
  // (column.light, lightDirection), or the delta of morph target `target`.
  edit::KeyKind key = edit::KeyKind::Time;
  glm::dvec3 lightDirection{0.0};
  int target = -1;
  bool newKeyframe = false, newColumn = false, newInstance = false;
  bool newLightKey = false, newDelta = false;
  std::vector<std::uint32_t> vertices;  // the glTF vertices the stroke could write
  std::vector<float> before, after;     // their values in the column, before and after
  std::optional<OffsetStore::PendingKeyframe> removedKeyframe;  // while undone
  std::optional<OffsetStore::PendingLightKey> removedLightKey;  // while undone
  std::size_t bytes() const;
};

// What the light and expression keys of a frame blend by: the direction of
// each directional light of `state` and every instance's morph weights in
// its pose (OffsetStore::blendFrame).
FrameLayers frameLayersAt(const scene::Scene& scene, const render::FrameState& state);

class Editor {
 public:
  // `shot` (its log: camera, lights, shading, units, refine) and `renderer`
  // (whose scene the shot resolves) outlive the editor.
  Editor(gpu::Context& context, render::Renderer& renderer, const Shot& shot,
         const EditorSettings& settings);
  ~Editor();

  // The checks of stroke `index` that need the scene but no pose (lights,
  // targets, vertex and triangle indices): SurfaceResolver::check.
  void check(const edit::Stroke& stroke, std::size_t index) const;

  // Applies `stroke` as stroke `index` of the log. Throws locshade::Error
  // (naming strokes[index] and the field) when the stroke is refused: the
  // store (keyframes, columns, every offset buffer) is then exactly as it
  // was. When `change` is given it receives what the stroke changed, for
  // undo() and redo().
  StrokeRecord apply(const edit::Stroke& stroke, std::size_t index, StrokeChange* change = nullptr);
  // Undoes the last applied (or redone) change; redoes the last undone one.
  void undo(StrokeChange& change);
  void redo(StrokeChange& change);

  OffsetStore& offsets() { return store_; }
  const OffsetStore& offsets() const { return store_; }
  SurfaceResolver& resolver() { return resolver_; }
  const SurfaceResolver& resolver() const { return resolver_; }
  const Shot& shot() const { return shot_; }

  // Shorthands for the store and the resolver.
  const std::vector<int>& keyframes() const { return store_.keyframes(); }
  const std::vector<edit::ColumnKey>& columns() const { return store_.columns().keys(); }
  std::vector<float> keyframeOffsets(std::size_t instance, std::size_t k) const {
    return store_.keyframeOffsets(instance, k);
  }
  edit::BlendKey blendKey(int frame) const { return store_.blendKey(frame); }
  // The keyframes the raster pass mixes for the frame, with the weight
  // (OffsetStore::blendFrame); with light keys or expression deltas, the
  // frame's offsets composed by a pass (the frame's light directions and
  // morph weights from the shot). blendMs: its wall time.
  std::vector<render::OffsetBinding> offsetsAt(int frame, double* blendMs = nullptr);
  // The same for a frame already posed and lit as `state` (the shot's state
  // of `frame`), so the frame's pose is not evaluated again.
  std::vector<render::OffsetBinding> offsetsAt(const render::FrameState& state, int frame,
                                               double* blendMs = nullptr);
  FrameLayers layersAt(int frame, const scene::Pose& pose) const {
    return frameLayersAt(*shot_.scene, shot_.frameState(frame, pose));
  }
  const mesh::Topology& topology(std::size_t instance) const {
    return resolver_.topology(instance);
  }
  // The glTF vertices the last applied stroke could write: the copies of D
  // (boundary brushes) or of C (the others). Tests use it.
  const std::vector<std::uint32_t>& lastRegion() const { return lastRegion_; }

 private:
  gpu::Buffer& keyBuffer(const StrokeChange& change);
  const gpu::Buffer& keyBuffer(const StrokeChange& change) const;
  void writeValues(const StrokeChange& change, const std::vector<float>& values);
  std::vector<float> readValues(const StrokeChange& change) const;

  gpu::Context& context_;
  const Shot& shot_;
  EditorSettings settings_;
  SurfaceResolver resolver_;
  OffsetStore store_;
  BrushPasses passes_;
  std::vector<std::uint32_t> lastRegion_;
};

}  // namespace locshade::session
