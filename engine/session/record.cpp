#include "session/record.h"

#include <cmath>
#include <cstdio>

namespace locshade::session {
namespace {

// Two significant digits, rounded up: a radius that still reaches.
double roundedUp(double value) {
  if (!(value > 0.0)) return value;
  const double scale = std::pow(10.0, std::floor(std::log10(value)) - 1.0);
  return std::ceil(value / scale * (1.0 - 1e-12)) * scale;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

}  // namespace

std::string coarseStrokeWarning(const StrokeRecord& r) {
  if (r.samplesWrong == 0) return {};
  const char* state = r.brush == edit::Brush::Dark ? "dark" : "lit";
  const auto points = [&](std::size_t n) {
    return std::to_string(n) + " of its " + std::to_string(r.samplesChecked) +
           (n == 1 ? " sample points is" : " sample points are");
  };
  std::string text = "strokes[" + std::to_string(r.index) + "]: ";
  if (r.samplesCoarse > 0)
    text += points(r.samplesCoarse) + " not " + state +
            " after the stroke: the mesh there is coarser than the brush (edges of " +
            number(r.sampleEdge) + " under them, radius " + number(r.radius) +
            "), and an edit is per vertex, so a point keeps its shading until its triangle's "
            "corners are painted; radius " +
            number(roundedUp(r.reachRadius)) + " reaches them";
  if (r.samplesWrong > r.samplesCoarse)
    text += std::string(r.samplesCoarse ? "; " : "") + points(r.samplesWrong - r.samplesCoarse) +
            " not " + state +
            " after the stroke though their triangles' corners are painted: the corners have "
            "normals of their own there (flat shading, or a normal seam), while the offset is "
            "one per position, so L.N + offset differs from corner to corner; smooth normals "
            "in the file (shared vertices) let the edit reach them";
  return text;
}

}  // namespace locshade::session
