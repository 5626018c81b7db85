#include "compare/heatmap.h"

#include <algorithm>
#include <cassert>
#include <cstdlib>
#include <cstring>

namespace locshade::compare {
namespace {

constexpr std::uint8_t kGutter = 96;  // grey between and behind panels

void put(std::uint8_t* p, const std::array<std::uint8_t, 3>& c) {
  p[0] = c[0];
  p[1] = c[1];
  p[2] = c[2];
  p[3] = 255;
}

// The golden's pixel as dimmed grey context (Rec. 709 luma of the sRGB
// values, a quarter of it; alpha-weighted so a transparent background is
// black).
void putContext(std::uint8_t* out, const std::uint8_t* g) {
  const int luma = (2126 * g[0] + 7152 * g[1] + 722 * g[2]) / 10000;
  const auto v = std::uint8_t(luma * g[3] / 255 / 4);
  put(out, {v, v, v});
}

// A classes pixel as dimmed context: its brightest level over three, so
// shade stays black and lit and highlight show as two greys.
void putClassContext(std::uint8_t* out, const std::uint8_t* g) {
  const auto v = std::uint8_t(std::max({g[0], g[1], g[2]}) * g[3] / 255 / 3);
  put(out, {v, v, v});
}

io::Rgba8Image blank(std::uint32_t width, std::uint32_t height) {
  io::Rgba8Image image;
  image.width = width;
  image.height = height;
  image.pixels.assign(std::size_t{width} * height * 4, 0);
  return image;
}

}  // namespace

io::Rgba8Image differenceHeat(const io::ImageView& golden, const io::ImageView& run,
                              int tolerance) {
  assert(golden.width == run.width && golden.height == run.height);
  io::Rgba8Image out = blank(golden.width, golden.height);
  const std::size_t pixels = std::size_t{golden.width} * golden.height;
  for (std::size_t i = 0; i < pixels; ++i) {
    const std::uint8_t* g = golden.pixels.data() + i * 4;
    const std::uint8_t* r = run.pixels.data() + i * 4;
    std::uint8_t* o = out.pixels.data() + i * 4;
    int d = 0;
    for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int(g[c]) - int(r[c])));
    if (d == 0) {
      putContext(o, g);
    } else if (d <= tolerance) {
      put(o, heat::kWithinTolerance);
    } else {
      const double t =
          std::clamp(double(d - tolerance) / double(heat::kSaturation - tolerance), 0.0, 1.0);
      std::array<std::uint8_t, 3> c{};
      for (std::size_t k = 0; k < 3; ++k)
        c[k] = std::uint8_t(heat::kBeyondLow[k] + t * (heat::kBeyondHigh[k] - heat::kBeyondLow[k]));
      put(o, c);
    }
  }
  return out;
}

io::Rgba8Image classChanges(const io::ImageView& golden, const io::ImageView& run,
                            const Background& background) {
  assert(golden.width == run.width && golden.height == run.height);
  io::Rgba8Image out = blank(golden.width, golden.height);
  const std::size_t pixels = std::size_t{golden.width} * golden.height;
  for (std::size_t i = 0; i < pixels; ++i) {
    const std::uint8_t* g = golden.pixels.data() + i * 4;
    const std::uint8_t* r = run.pixels.data() + i * 4;
    std::uint8_t* o = out.pixels.data() + i * 4;
    switch (classChange(g, r, background)) {
      case ClassChange::Coverage:
        put(o, heat::kCoverage);
        break;
      case ClassChange::ShadeToLit:
        put(o, heat::kShadeToLit);
        break;
      case ClassChange::LitToShade:
        put(o, heat::kLitToShade);
        break;
      case ClassChange::Highlight:
        put(o, heat::kHighlight);
        break;
      case ClassChange::None:
        putClassContext(o, g);
        break;
    }
  }
  return out;
}

Box coveredBox(std::span<const io::ImageView> images, const Background& background) {
  assert(!images.empty());
  const std::uint32_t width = images[0].width, height = images[0].height;
  std::uint32_t x0 = width, y0 = height, x1 = 0, y1 = 0;
  for (const io::ImageView& image : images) {
    assert(image.width == width && image.height == height);
    for (std::uint32_t y = 0; y < height; ++y) {
      const std::uint8_t* row = image.pixels.data() + std::size_t{y} * width * 4;
      // The first covered pixel from the left, then the last from the right
      // down to the box found so far: a row of the figure is read only at its
      // two margins.
      std::uint32_t left = 0;
      while (left < width && !isCovered(row + std::size_t{left} * 4, background)) ++left;
      if (left == width) continue;
      x0 = std::min(x0, left);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y + 1);
      std::uint32_t right = width;
      while (right > std::max(x1, left + 1) &&
             !isCovered(row + std::size_t{right - 1} * 4, background))
        --right;
      x1 = std::max(x1, right);
    }
  }
  if (x0 >= x1) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

Box grow(const Box& box, std::uint32_t pad, std::uint32_t width, std::uint32_t height) {
  if (box.empty()) return {0, 0, width, height};
  const std::uint32_t x0 = box.x > pad ? box.x - pad : 0;
  const std::uint32_t y0 = box.y > pad ? box.y - pad : 0;
  const std::uint32_t x1 = std::min(width, box.x + box.width + pad);
  const std::uint32_t y1 = std::min(height, box.y + box.height + pad);
  return {x0, y0, x1 - x0, y1 - y0};
}

io::Rgba8Image crop(const io::ImageView& image, const Box& box) {
  assert(box.x + box.width <= image.width && box.y + box.height <= image.height);
  io::Rgba8Image out = blank(box.width, box.height);
  const std::size_t row = std::size_t{box.width} * 4;
  for (std::uint32_t y = 0; y < box.height; ++y)
    std::copy_n(image.pixels.data() + ((std::size_t{box.y} + y) * image.width + box.x) * 4, row,
                out.pixels.data() + std::size_t{y} * row);
  return out;
}

io::Rgba8Image tile(std::span<const std::span<const io::ImageView>> rows) {
  constexpr std::uint32_t gap = 4;
  std::uint32_t width = 0, height = gap;
  for (const auto& row : rows) {
    std::uint32_t w = gap, h = 0;
    for (const io::ImageView& panel : row) {
      w += panel.width + gap;
      h = std::max(h, panel.height);
    }
    width = std::max(width, w);
    height += h + gap;
  }
  io::Rgba8Image out = blank(width, height);
  for (std::size_t i = 0; i < out.pixels.size(); i += 4)
    put(&out.pixels[i], {kGutter, kGutter, kGutter});
  std::uint32_t y0 = gap;
  for (const auto& row : rows) {
    std::uint32_t x0 = gap, h = 0;
    for (const io::ImageView& panel : row) {
      for (std::uint32_t y = 0; y < panel.height; ++y) {
        const std::uint8_t* in = panel.pixels.data() + std::size_t{y} * panel.width * 4;
        std::uint8_t* o = out.pixels.data() + (std::size_t{y0 + y} * width + x0) * 4;
        bool opaque = true;
        for (std::uint32_t x = 0; x < panel.width && opaque; ++x) opaque = in[x * 4 + 3] == 255;
        if (opaque) {  // most rows: copied as they are
          std::memcpy(o, in, std::size_t{panel.width} * 4);
          continue;
        }
        // Straight alpha over the gutter grey.
        for (std::uint32_t x = 0; x < panel.width; ++x)
          for (std::size_t c = 0; c < 3; ++c) {
            const std::uint32_t a = in[x * 4 + 3];
            o[x * 4 + c] = std::uint8_t((in[x * 4 + c] * a + kGutter * (255 - a)) / 255);
          }
      }
      x0 += panel.width + gap;
      h = std::max(h, panel.height);
    }
    y0 += h + gap;
  }
  return out;
}

}  // namespace locshade::compare
