#include "compare/thresholds.h"

#include <cmath>
#include <cstdio>

namespace locshade::compare {

std::string percent(double share) {
  char text[32];
  const double p = share * 100.0;
  if (p == 0.0) return "0 %";
  // Two decimals down to 0.01 %, two significant digits below (a limit of
  // 0.005 % and a share of 0.0016 % must read as different).
  std::snprintf(text, sizeof text, p >= 0.01 ? "%.2f %%" : "%.2g %%", p);
  return text;
}

Verdict judge(const PixelMeasures& pixels, const ClassMeasures* classes, const Thresholds& t) {
  Verdict v;
  if (classes && classes->share() > t.maxClassShare) {
    v.pass = false;
    v.reasons.push_back(percent(classes->share()) +
                        " of covered pixels changed between lit, shade and highlight (limit " +
                        percent(t.maxClassShare) + ")");
  }
  const double beyond = pixels.shareBeyond(t.tolerance);
  if (beyond > t.maxBeyondShare) {
    v.pass = false;
    v.reasons.push_back(percent(beyond) + " of covered pixels differ by more than " +
                        std::to_string(t.tolerance) + "/255 (limit " + percent(t.maxBeyondShare) +
                        "; largest difference " + std::to_string(pixels.maxDifference) + "/255)");
  }
  return v;
}

}  // namespace locshade::compare
