#pragma once
// When a frame passes: the thresholds on compare/measures.h's figures, with
// the defaults and the noise they were chosen from (docs/ci.md has the
// measurements).
#include <string>
#include <vector>

#include "compare/measures.h"

namespace locshade::compare {

struct Thresholds {
  // Levels of 255: a covered pixel whose largest channel difference is at
  // most this counts as unchanged.
  int tolerance = 0;
  // A frame fails when more than this share of its covered pixels goes
  // beyond `tolerance`...
  double maxBeyondShare = 0.0;
  // ...or, where classes are compared, when more than this share of its
  // covered pixels changed between lit, shade and highlight.
  double maxClassShare = 0.0;
};

// Provisional (to be measured).
inline constexpr Thresholds kSameDriver{2, 0.0005, 0.0005};
inline constexpr Thresholds kCrossDriver{5, 0.01, 0.005};

struct Verdict {
  bool pass = true;
  // Why it failed, one line per threshold crossed, with the figure and the
  // limit ("1.52 % of covered pixels changed class (limit 0.05 %)").
  std::vector<std::string> reasons;
};

// classes: null where the frame's classes were not compared.
Verdict judge(const PixelMeasures& pixels, const ClassMeasures* classes, const Thresholds& t);

// A share as a percentage with enough digits to tell it from its limit
// ("0.0123 %").
std::string percent(double share);

}  // namespace locshade::compare
