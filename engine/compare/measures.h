#pragma once
// What differs between a golden frame and a run's frame, measured the way a
// toon shader's output is judged (compare/thresholds.h decides): per pixel,
// the largest channel difference; per frame, how many covered pixels go
// beyond a tolerance, the largest difference, PSNR; and, for frames of
// `--view classes`, how many covered pixels changed between lit, shade and
// highlight. Free functions over RGBA8 images (top row first).
#include <array>
#include <cstdint>
#include <string_view>

#include "io/image.h"

namespace locshade::compare {

// What a replay drew where there is no surface (report.json's identity
// "background"): a pixel is covered when it differs from it. A transparent
// background is any pixel of alpha 0 (surfaces are drawn opaque).
struct Background {
  std::array<std::uint8_t, 4> rgba{0, 0, 0, 0};
  bool transparent = true;
  // No background: every pixel counts as covered (shares then are of the
  // whole image, as the project's own golden checks take them).
  bool none = false;
};

// "transparent", "#rrggbb" or "#rrggbbaa", as report.json writes it
// (replay::describeBackground). Throws locshade::Error (InvalidInput) naming
// the value otherwise.
Background parseBackground(std::string_view text);

// Whether the RGBA8 pixel at `p` shows a surface.
inline bool isCovered(const std::uint8_t* p, const Background& b) {
  if (b.none) return true;
  if (b.transparent) return p[3] != 0;
  return p[0] != b.rgba[0] || p[1] != b.rgba[1] || p[2] != b.rgba[2] || p[3] != b.rgba[3];
}

// A rectangle of pixels: x, y of its top-left corner, width, height
// (empty: width or height 0).
struct Box {
  std::uint32_t x = 0, y = 0, width = 0, height = 0;
  bool empty() const { return width == 0 || height == 0; }
};
// The smallest box holding both.
Box unite(const Box& a, const Box& b);

struct PixelMeasures {
  std::uint64_t pixels = 0;   // width * height
  std::uint64_t covered = 0;  // pixels covered in either image
  // The largest |golden - run| of any channel (RGBA) of a covered pixel,
  // 0..255. Pixels covered in neither show the background in both (under a
  // transparent background, what colour alpha 0 holds is not seen) and
  // count as equal here and below.
  int maxDifference = 0;
  // Covered pixels by their largest channel difference (0..255).
  std::array<std::uint64_t, 256> histogram{};
  // Sum over every channel of every covered pixel of (golden - run)^2.
  double sumSquared = 0.0;
  Box coveredBox;  // around every pixel covered in either image

  // Covered pixels whose largest channel difference exceeds `tolerance`.
  std::uint64_t beyond(int tolerance) const;
  // beyond(tolerance) / covered; 0 when nothing is covered.
  double shareBeyond(int tolerance) const;
  // 10 log10(255^2 / MSE) in dB over all channels of all pixels;
  // +infinity when the images are equal.
  double psnr() const;
};

// Both images must have the same size (asserted): callers check it first
// and refuse a mismatch as bad input.
PixelMeasures measurePixels(const io::ImageView& golden, const io::ImageView& run,
                            const Background& background);

// The class of one channel of a `--view classes` frame (toon.frag
// classes()): 0 shade, 128 lit, 255 lit with its highlight. Levels between
// are taken to the nearest, so a driver that rounds 128/255 to 127 still
// reads as lit.
enum class ToonClass : std::uint8_t { Shade, Lit, Highlight };
inline ToonClass classOfLevel(std::uint8_t level) {
  return level < 64 ? ToonClass::Shade : level < 192 ? ToonClass::Lit : ToonClass::Highlight;
}

// How one pixel's classes changed from the golden to the run: the first of
// these that applies (so each changed pixel has one kind).
enum class ClassChange : std::uint8_t {
  None,
  Coverage,    // covered in one image only (a silhouette moved)
  ShadeToLit,  // some light of 0-2 lights it in the run and not in the golden
  LitToShade,  // some light lit it in the golden and not in the run
  Highlight,   // only a highlight appeared or went
};
// g, r: RGBA8 pixels of two --view classes frames (inline: the measures
// and the heat map call it for every pixel).
inline ClassChange classChange(const std::uint8_t* g, const std::uint8_t* r,
                               const Background& background) {
  const bool inGolden = isCovered(g, background), inRun = isCovered(r, background);
  if (inGolden != inRun) return ClassChange::Coverage;
  if (!inGolden) return ClassChange::None;
  bool gained = false, lost = false, highlight = false;
  for (int light = 0; light < 3; ++light) {
    const ToonClass before = classOfLevel(g[light]), after = classOfLevel(r[light]);
    if (before == after) continue;
    if (before == ToonClass::Shade)
      gained = true;
    else if (after == ToonClass::Shade)
      lost = true;
    else
      highlight = true;
  }
  return gained      ? ClassChange::ShadeToLit
         : lost      ? ClassChange::LitToShade
         : highlight ? ClassChange::Highlight
                     : ClassChange::None;
}

struct ClassMeasures {
  std::uint64_t covered = 0;  // pixels covered in either image
  // Covered pixels whose class changed (for any of lights 0-2, in R, G, B),
  // by their ClassChange:
  std::uint64_t coverage = 0;
  std::uint64_t shadeToLit = 0;
  std::uint64_t litToShade = 0;
  std::uint64_t highlight = 0;
  Box coveredBox;  // around every pixel covered in either image
  std::uint64_t changed() const { return coverage + shadeToLit + litToShade + highlight; }
  // changed() / covered; 0 when nothing is covered.
  double share() const;
};

// Both images must have the same size (asserted), frames of --view classes.
ClassMeasures measureClasses(const io::ImageView& golden, const io::ImageView& run,
                             const Background& background);

}  // namespace locshade::compare
