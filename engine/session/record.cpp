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
  return "strokes[" + std::to_string(r.index) + "]: " + std::to_string(r.samplesWrong) +
         " of its " + std::to_string(r.samplesChecked) + " sample points are not " + state +
         " after the stroke: the mesh there is coarser than the brush (edges of " +
         number(r.sampleEdge) + " under them, radius " + number(r.radius) +
         "), and an edit is per vertex, so a point keeps its shading until its triangle's "
         "corners are painted; radius " +
         number(roundedUp(r.reachRadius)) + " reaches them";
}

}  // namespace locshade::session
