#pragma once
// What applying one stroke did and cost: the paper's Table 1 columns and
// more (docs/report-json.md, "strokes"). Returned by Editor::apply and Session::apply.
#include <cstddef>
#include <string>

#include <glm/glm.hpp>

#include "edit/stroke_log.h"

namespace locshade::session {

struct StrokeRecord {
  std::size_t index = 0;  // position in the session's log
  int frame = 0;
  edit::Brush brush = edit::Brush::Light;
  edit::Channel channel = edit::Channel::Diffuse;
  int light = 0;
  int instance = 0;
  double radius = 0.0;  // the stroke's radius, in the log's length units
  // What the edit is keyed to: time, the light's direction at the
  // frame (lightDirection), or morph target morphTarget of the instance.
  edit::KeyKind key = edit::KeyKind::Time;
  glm::dvec3 lightDirection{0.0};
  int morphTarget = -1;
  std::size_t cVertices = 0;         // welded vertices in C
  std::size_t dVertices = 0;         // welded vertices in D (the stroke region)
  std::size_t constraintPoints = 0;  // l: constraint points of the last solve (refinement's too)
  std::size_t constraints = 0;       // RBF centres (|{w_i}|): l for a dense solve, fewer greedy
  std::string solver;                // how the last solve ran (edit::RbfFit::method)
  // Boundary brushes: the points extraction gave (eq. 5), before
  // SolveSettings::thin and refinement.
  std::size_t constraintsExtracted = 0;
  // Refinement's rounds (local: the correction's fit rounds; global: extra
  // solves) and how it ran: "local", "global", "global after local" (the
  // local correction left a vertex wrong), or "" (refine off, or not a
  // boundary brush).
  std::size_t refinePasses = 0;
  std::string refinement;
  double residual = 0.0;
  double condition = 0.0;
  double fracCOk = 0.0;      // boundary brushes only (edit::isBoundary)
  double regionError = 0.0;  // boundary brushes only
  bool skipped = false;      // a no-op boundary stroke skipped (EditorSettings::skipNoopStrokes)
  // Boundary brushes keyed to time or a light: the stroke's own sample
  // points (those inside a triangle), each checked in the state it was
  // painted to at the stroke's frame, as the raster pass shades it (L·N +
  // offset interpolated from the triangle's own vertices). An edit is per
  // vertex, so a point keeps its old shading however well C did (frac_C_ok 1)
  // when its triangle has corners outside C (samplesCoarse: the mesh there is
  // coarser than the brush), or when its corners are painted but their own
  // normals differ from their welded vertex's (a normal seam, or flat shading
  // where every triangle has vertices of its own: the offset is one per
  // position, L·N is not).
  std::size_t samplesChecked = 0;
  std::size_t samplesWrong = 0;
  std::size_t samplesCoarse = 0;  // of samplesWrong
  // When some are wrong, in the log's length units: the median edge of their
  // triangles, and the radius at which C holds every corner of the coarse
  // ones (the largest corner distance to the centreline; 0 when none is).
  double sampleEdge = 0.0;
  double reachRadius = 0.0;
  std::string note;
  // Whether the stroke's frame was posed again (false: the pose on the GPU
  // was still the one made for this frame) and the BVH of its instance built
  // (false: reused from an earlier stroke on the same frame).
  bool posed = false;
  bool bvhBuilt = false;
  std::size_t undoBytes = 0;  // memory kept to undo and redo this stroke
  // Milliseconds, CPU wall clock (each phase waits for its GPU work). poseMs
  // covers resolving the samples too; bvhMs is the part of it spent building
  // or refitting the BVH of the stroke's frame (0 when it was reused).
  double bvhMs = 0.0;
  double poseMs = 0.0, footprintMs = 0.0, constraintsMs = 0.0, solveMs = 0.0, evalMs = 0.0,
         smoothMs = 0.0, transferMs = 0.0, totalMs = 0.0;
};

// The warning a stroke's record carries, or "" when it has none: some of its
// sample points are not in the painted state (a mesh coarser than the brush),
// with the count, the edge length there against the radius and the radius
// that reaches them. Starts with "strokes[N]".
std::string coarseStrokeWarning(const StrokeRecord& record);

}  // namespace locshade::session
