#pragma once
// The diff image written for a failing frame: the golden, the run and where
// they differ, side by side, so a reviewer sees at a glance which pixels
// changed and how (docs/ci.md shows one and its legend).
#include <span>

#include "compare/measures.h"
#include "io/png_read.h"

namespace locshade::compare {

// Colours of the difference panels (sRGB), named for the legend.
namespace heat {
inline constexpr std::array<std::uint8_t, 3> kWithinTolerance{40, 90, 200};  // blue
inline constexpr std::array<std::uint8_t, 3> kBeyondLow{255, 230, 0};        // yellow
inline constexpr std::array<std::uint8_t, 3> kBeyondHigh{255, 0, 0};         // red
inline constexpr std::array<std::uint8_t, 3> kShadeToLit{255, 140, 0};       // orange
inline constexpr std::array<std::uint8_t, 3> kLitToShade{30, 120, 255};      // blue
inline constexpr std::array<std::uint8_t, 3> kHighlight{255, 0, 255};        // magenta
inline constexpr std::array<std::uint8_t, 3> kCoverage{255, 255, 255};       // white
// Where a difference saturates to kBeyondHigh: a lit/shade flip of a white
// surface is 0.6 of the range (153 levels), and of a dark texture still
// well over 64.
inline constexpr int kSaturation = 64;
}  // namespace heat

// Per pixel: unchanged pixels show the golden's luminance dimmed to a
// quarter (for context); a difference within `tolerance` is kWithinTolerance;
// beyond it, kBeyondLow blending to kBeyondHigh at kSaturation levels.
// Opaque; same size as the inputs (asserted equal).
io::Rgba8Image differenceHeat(const io::ImageView& golden, const io::ImageView& run, int tolerance);

// Per pixel of two --view classes frames: unchanged pixels grey (the
// golden's brightest level over three: shade black, lit and highlight two
// greys); changed ones coloured by their ClassChange (kCoverage,
// kShadeToLit, kLitToShade, kHighlight). Same size (asserted).
io::Rgba8Image classChanges(const io::ImageView& golden, const io::ImageView& run,
                            const Background& background);

// The smallest box holding every pixel covered in any of `images` (all of
// one size, asserted); empty when nothing is. (The measures find the same
// box on their way: PixelMeasures::coveredBox.)
Box coveredBox(std::span<const io::ImageView> images, const Background& background);

// `box` grown by `pad` pixels on every side, kept inside a width x height
// image; the whole image when `box` is empty. Diff images show only this:
// a figure covers a tenth of a frame, the rest is background in both.
Box grow(const Box& box, std::uint32_t pad, std::uint32_t width, std::uint32_t height);

// The pixels of `box` (inside `image`, asserted) as an image of their own.
io::Rgba8Image crop(const io::ImageView& image, const Box& box);

// Images laid out in rows (each row left to right, rows top to bottom) with
// a 4-pixel grey gutter, over opaque grey; panels of a row need not share a
// size. Transparent pixels of a panel show the grey.
io::Rgba8Image tile(std::span<const std::span<const io::ImageView>> rows);

}  // namespace locshade::compare
