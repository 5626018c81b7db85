#include "compare/measures.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "error.h"

namespace locshade::compare {

Background parseBackground(std::string_view text) {
  if (text == "transparent") return {};
  unsigned r = 0, g = 0, b = 0, a = 255;
  char extra = 0;
  const std::string s(text);
  const bool rgb = s.size() == 7 && std::sscanf(s.c_str(), "#%2x%2x%2x%c", &r, &g, &b, &extra) == 3;
  const bool rgba =
      s.size() == 9 && std::sscanf(s.c_str(), "#%2x%2x%2x%2x%c", &r, &g, &b, &a, &extra) == 4;
  if (!rgb && !rgba)
    throw Error("background: expected transparent, #rrggbb or #rrggbbaa, got '" + s + "'");
  Background out;
  out.transparent = a == 0;
  if (!out.transparent)
    out.rgba = {std::uint8_t(r), std::uint8_t(g), std::uint8_t(b), std::uint8_t(a)};
  return out;
}

Box unite(const Box& a, const Box& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  const std::uint32_t x1 = std::max(a.x + a.width, b.x + b.width);
  const std::uint32_t y1 = std::max(a.y + a.height, b.y + b.height);
  const std::uint32_t x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  return {x0, y0, x1 - x0, y1 - y0};
}

namespace {

// Grows a box pixel by pixel, rows in order (so y0 is the first row seen).
struct BoxBuilder {
  std::uint32_t x0 = ~0u, y0 = ~0u, x1 = 0, y1 = 0;
  void add(std::uint32_t x, std::uint32_t y) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x + 1);
    if (y0 == ~0u) y0 = y;
    y1 = y + 1;
  }
  Box box() const { return x1 == 0 ? Box{} : Box{x0, y0, x1 - x0, y1 - y0}; }
};

}  // namespace

std::uint64_t PixelMeasures::beyond(int tolerance) const {
  std::uint64_t n = 0;
  for (int d = std::max(tolerance + 1, 0); d < 256; ++d) n += histogram[std::size_t(d)];
  return n;
}

double PixelMeasures::shareBeyond(int tolerance) const {
  return covered ? double(beyond(tolerance)) / double(covered) : 0.0;
}

double PixelMeasures::psnr() const {
  if (sumSquared == 0.0 || pixels == 0) return std::numeric_limits<double>::infinity();
  const double mse = sumSquared / (double(pixels) * 4.0);
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

PixelMeasures measurePixels(const io::ImageView& golden, const io::ImageView& run,
                            const Background& background) {
  assert(golden.width == run.width && golden.height == run.height);
  assert(golden.pixels.size() == run.pixels.size());
  PixelMeasures m;
  m.pixels = std::uint64_t{golden.width} * golden.height;
  BoxBuilder box;
  // Each pixel adds an integer of at most 4 * 255^2: the double total stays
  // exact up to 2^53, i.e. past 3e9 pixels all at the largest difference.
  for (std::uint32_t y = 0; y < golden.height; ++y)
    for (std::uint32_t x = 0; x < golden.width; ++x) {
      const std::size_t i = (std::size_t{y} * golden.width + x) * 4;
      const std::uint8_t* g = golden.pixels.data() + i;
      const std::uint8_t* r = run.pixels.data() + i;
      if (!isCovered(g, background) && !isCovered(r, background)) continue;
      ++m.covered;
      box.add(x, y);
      int largest = 0;
      std::uint64_t squared = 0;
      for (int c = 0; c < 4; ++c) {
        const int d = std::abs(int(g[c]) - int(r[c]));
        largest = std::max(largest, d);
        squared += std::uint64_t(d * d);
      }
      ++m.histogram[std::size_t(largest)];
      m.maxDifference = std::max(m.maxDifference, largest);
      m.sumSquared += double(squared);
    }
  m.coveredBox = box.box();
  return m;
}

double ClassMeasures::share() const {
  return covered ? double(changed()) / double(covered) : 0.0;
}

ClassMeasures measureClasses(const io::ImageView& golden, const io::ImageView& run,
                             const Background& background) {
  assert(golden.width == run.width && golden.height == run.height);
  assert(golden.pixels.size() == run.pixels.size());
  ClassMeasures m;
  BoxBuilder box;
  for (std::uint32_t y = 0; y < golden.height; ++y)
    for (std::uint32_t x = 0; x < golden.width; ++x) {
      const std::size_t i = (std::size_t{y} * golden.width + x) * 4;
      const std::uint8_t* g = golden.pixels.data() + i;
      const std::uint8_t* r = run.pixels.data() + i;
      if (!isCovered(g, background) && !isCovered(r, background)) continue;
      ++m.covered;
      box.add(x, y);
      switch (classChange(g, r, background)) {
        case ClassChange::Coverage:
          ++m.coverage;
          break;
        case ClassChange::ShadeToLit:
          ++m.shadeToLit;
          break;
        case ClassChange::LitToShade:
          ++m.litToShade;
          break;
        case ClassChange::Highlight:
          ++m.highlight;
          break;
        case ClassChange::None:
          break;
      }
    }
  m.coveredBox = box.box();
  return m;
}

}  // namespace locshade::compare
