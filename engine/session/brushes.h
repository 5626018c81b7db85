#pragma once
// The brush table (paper sections 3.2-3.5): one entry per edit::Brush, each
// a check-then-write pair. prepare() runs every check that can refuse the
// stroke (a stroke with no boundary constraint, a failed solve) and changes
// nothing; the PreparedStroke it returns writes the edit into one column of a
// keyframe buffer, with the brush's GPU pass or, with
// EditorSettings::cpuReference, its fp64 CPU twin (edit/brush_twins.h,
// edit::evaluateRbf). A brush writes only the glTF copies of its region: D
// for the boundary brushes, C for the others.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "edit/fields.h"
#include "edit/footprint.h"
#include "edit/stroke_log.h"
#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "mesh/topology.h"
#include "session/rbf_pass.h"
#include "session/record.h"
#include "session/settings.h"

namespace locshade::session {

// What a brush reads: the stroke resolved on one instance at its posed frame.
struct StrokeInputs {
  const edit::Stroke& stroke;
  std::size_t index;  // the stroke's position in the log, for messages
  std::size_t instance;
  const mesh::Topology& topology;
  edit::PositionField positions;      // world space at the stroke's frame
  const gpu::Buffer& positionBuffer;  // the same on the GPU (3 floats per vertex)
  glm::dmat4 positionModel;           // positionBuffer -> world
  edit::FloatField term;              // L·N or H·N of the stroke's light
  const edit::Footprint& footprint;
  // The offsets of the stroke's keyframe and column before the stroke (0
  // where the keyframe, column or instance does not exist yet).
  edit::FloatField before;
  double threshold;      // the channel's threshold (boundary brushes)
  bool refine;           // boundary brushes: refinement on (edit::refines)
  double sceneDiagonal;  // the scene's frame-0 diagonal (scene units), for messages
};

// Where a brush writes: column `column` of `keys` ([vertex][columns] floats),
// which holds `before` when write() starts.
struct OffsetTarget {
  gpu::Buffer& keys;
  std::uint32_t columns;
  std::uint32_t column;
};

// The GPU pipelines of the brushes and their scratch, made once per editor.
class BrushPasses {
 public:
  BrushPasses(gpu::Context& context, const EditorSettings& settings);
  gpu::Context& context;
  const EditorSettings& settings;
  RbfPass rbf;
  // Shared per context (Context::computePipeline).
  const gpu::ComputePipeline &intensity, &smooth, &scatter;
  // Per glTF vertex scratch (grown on demand): a boundary stroke's offsets
  // before it at D, which write() overwrites in the keyframe buffer.
  std::vector<float> beforeD;
};

// A stroke that passed its checks.
class PreparedStroke {
 public:
  virtual ~PreparedStroke() = default;
  // Writes the edit; fills the record's evaluation/smoothing/solve split and
  // fidelity. Throws locshade::Error only on failures no check could foresee
  // (a refinement solve, a non-finite GPU result); the editor then restores
  // what the stroke wrote.
  virtual void write(const StrokeInputs& in, const OffsetTarget& out, StrokeRecord& rec) = 0;
};

struct BrushEntry {
  edit::Brush brush;
  // Every check that can refuse the stroke, before anything changes
  // (throws locshade::Error naming strokes[index] and the field); nullptr
  // when the stroke is skipped (rec.skipped, rec.note set) and writes nothing.
  std::unique_ptr<PreparedStroke> (*prepare)(BrushPasses& passes, const StrokeInputs& in,
                                             StrokeRecord& rec);
};

// The entry of `brush` (every edit::Brush has one).
const BrushEntry& brushEntry(edit::Brush brush);

// Every glTF copy of the welded vertices of D (boundary brushes) or C (the
// others): the glTF vertices a stroke may write, ascending per welded vertex.
std::vector<std::uint32_t> strokeRegion(const edit::Footprint& footprint,
                                        const mesh::Topology& topology, bool boundary);

}  // namespace locshade::session
