#pragma once
// Applies strokes (paper sections 3.2-3.5) to the offset store, one at a
// time and transactionally: every check a stroke can fail runs before
// anything changes, and what a stroke changed is kept so that it can be
// undone and redone exactly. Rooms it drives: SurfaceResolver (pose, targets,
// samples), the brush table (brushes.h), OffsetStore (key buffers) and
// FrameComposer (a frame's offsets).
//
// The editor is the session's private part (session/session.h is the door
// for front ends: it keeps the log, the undo stack and the key tracks). The
// stroke benchmarks (bench/bench_editor.h) and the store tests drive an
// editor directly, over a renderer and shot of their own, to measure or
// inspect strokes without a session's log bookkeeping.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "edit/footprint.h"
#include "edit/keyframes.h"
#include "edit/stroke_log.h"
#include "gpu/context.h"
#include "mesh/topology.h"
#include "render/renderer.h"
#include "session/brushes.h"
#include "session/composer.h"
#include "session/keys.h"
#include "session/offset_store.h"
#include "session/record.h"
#include "session/resolver.h"
#include "session/settings.h"
#include "session/shot.h"

namespace locshade::session {

// What one applied stroke changed, enough to undo and redo it bit for bit:
// the key it wrote (with the column and instance), what it grew to do so (a
// new key, column or instance, in the order it grew them: undo takes them
// back in reverse, redo adds them again in order), and the values it
// overwrote and wrote in that key's column, over its region only. Memory: 12
// bytes per glTF vertex of the region (index, before, after), plus, while
// undone, a key it created (its buffers, kept for redo).
struct StrokeChange {
  enum class Growth { Key, Column, Instance };
  KeyRef key;
  std::size_t instance = 0;
  edit::ColumnKey column;
  std::vector<Growth> grew;
  std::optional<PendingKey> removedKey;  // the new key's buffers while undone
  std::vector<std::uint32_t> vertices;   // the glTF vertices the stroke could write
  std::vector<float> before, after;      // their values in the column, before and after
  std::size_t bytes() const;
};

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
  // store (keys, columns, every offset buffer) is then exactly as it was.
  // When `change` is given it receives what the stroke changed, for undo()
  // and redo().
  StrokeRecord apply(const edit::Stroke& stroke, std::size_t index, StrokeChange* change = nullptr);
  // Undoes the last applied (or redone) change; redoes the last undone one.
  void undo(StrokeChange& change);
  void redo(StrokeChange& change);

  const OffsetStore& offsets() const { return store_; }
  // The store and its composer, writable: the store tests grow, shrink and
  // compose them directly.
  OffsetStore& offsets() { return store_; }
  FrameComposer& composer() { return composer_; }
  SurfaceResolver& resolver() { return resolver_; }
  const SurfaceResolver& resolver() const { return resolver_; }
  const Shot& shot() const { return shot_; }

  // The raster pass's offsets for a frame posed as `frame` (the shot's):
  // the keyframes it mixes with the weight, or with light keys or
  // expression deltas the frame's offsets composed by a pass
  // (FrameComposer::blendFrame). blendMs: its wall time.
  std::vector<render::OffsetBinding> offsetsAt(const PosedFrame& frame, double* blendMs = nullptr);
  // The same without the light keys' layer (the keyframe blend and the
  // expression deltas only): what a light-swept bake adds its keys to.
  std::vector<render::OffsetBinding> offsetsWithoutLightKeysAt(const PosedFrame& frame);
  std::vector<render::OffsetBinding> offsetsAt(int frame) { return offsetsAt(shot_.frame(frame)); }
  // Shorthands for the store.
  const std::vector<int>& keyframes() const { return store_.keyframes(); }
  const std::vector<edit::ColumnKey>& columns() const { return store_.columns().keys(); }
  std::vector<float> keyframeOffsets(std::size_t instance, std::size_t k) const {
    return store_.keyframeOffsets(instance, k);
  }
  const mesh::Topology& topology(std::size_t instance) const {
    return resolver_.topology(instance);
  }
  // The glTF vertices the last applied stroke could write: the copies of D
  // (boundary brushes) or of C (the others). Tests use it.
  const std::vector<std::uint32_t>& lastRegion() const { return lastRegion_; }

 private:
  struct Draft;
  // apply's steps, in order: check -> resolve -> footprint -> base ->
  // prepare (the brush's) -> commit -> write.
  void resolve(Draft& draft, StrokeRecord& rec);
  edit::Footprint footprint(const Draft& draft, StrokeRecord& rec) const;
  void base(Draft& draft);
  StrokeChange commit(Draft& draft, const edit::Footprint& fp);
  void write(Draft& draft, StrokeInputs& in, PreparedStroke* prepared, StrokeChange& change,
             StrokeRecord& rec);
  // After a boundary stroke: its sample points in the state they were
  // painted to (StrokeRecord::samplesWrong); reads only.
  void checkSamples(const Draft& draft, const StrokeInputs& in, StrokeRecord& rec);

  void writeValues(const StrokeChange& change, const std::vector<float>& values);
  std::vector<float> readValues(const StrokeChange& change) const;

  gpu::Context& context_;
  const Shot& shot_;
  EditorSettings settings_;
  SurfaceResolver resolver_;
  OffsetStore store_;
  FrameComposer composer_;
  BrushPasses passes_;
  std::vector<std::uint32_t> lastRegion_;
};

}  // namespace locshade::session
