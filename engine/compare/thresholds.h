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

// The defaults, from noise measured on this machine (lavapipe, Mesa 22.3.6,
// LLVM 15, 1280x720; the bundled samples: CesiumMan frames 0-48:4, textured,
// 47-61k covered pixels, and the five Lee logs, 310k covered pixels; toon
// and classes views; docs/ci.md has the table):
// - the same build twice, one rasteriser thread, OpenBLAS kernels forced to
//   Haswell or Sandy Bridge, llvmpipe without AVX-512: every frame byte for
//   byte identical (the solves' last bits move, the pixels do not);
// - llvmpipe at 128 bits (an SSE4.1-only CPU, or LP_NATIVE_VECTOR_WIDTH;
//   the device name changes, so it counts as another driver): at most
//   0.0016 % of covered pixels (5 of 310k) beyond 1 level, at band and
//   highlight edges; 0.029 % one level off under CesiumMan's texture; class
//   changes at most 0.0003 %;
// - fp64 CPU edits instead of the fp32 GPU pass (a driver whose compute
//   arithmetic rounds otherwise): at most 0.0016 % class changes;
// - another rasteriser altogether, SwiftShader in Chromium against lavapipe
//   (docs/web-player.md, "How close the player is to the engine"): classes differ on at
//   most 0.23 % of covered pixels, the toon image beyond 1 level on 0.58 %.
// Real edits for scale: one stroke's radius 2 % larger changes the class of
// 0.0035-0.095 % of covered pixels (worst frame per log), 10 % larger
// 0.017-0.86 %.
//
// Same driver (report.json device name, driver and driver_info all equal):
// 1 level absorbs texture rounding; 0.005 % is 3x the worst noise measured
// even across vector widths, 2.4 pixels of a 48k-pixel figure, and below
// every 2 % radius change but one (lee-smooth-boundary's 0.0035 %).
inline constexpr Thresholds kSameDriver{1, 0.00005, 0.00005};
// Another driver: what two rasterisers legitimately disagree on
// (SwiftShader's 0.23 % class and 0.58 % image figures, with room); only
// edits of about 10 % and more are still caught, so update goldens on the
// new driver on purpose (docs/ci.md), and use --strict where that matters.
inline constexpr Thresholds kCrossDriver{2, 0.01, 0.005};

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
