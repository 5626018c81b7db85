#include "session/views.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <utility>

namespace locshade::session {
namespace {

struct ViewEntry {
  View view;
  std::string_view name;
  render::ViewMode mode;
};

constexpr std::array<ViewEntry, 5> kViews{{
    {View::Toon, "toon", render::ViewMode::Toon},
    {View::Offset, "offset", render::ViewMode::Offset},
    {View::Contours, "contours", render::ViewMode::Contours},
    {View::BeforeAfter, "before-after", render::ViewMode::Toon},
    {View::Classes, "classes", render::ViewMode::Classes},
}};

const ViewEntry& entry(View view) {
  const auto it = std::find_if(kViews.begin(), kViews.end(),
                               [&](const ViewEntry& e) { return e.view == view; });
  assert(it != kViews.end());
  return *it;
}

}  // namespace

std::string describeView(View view) {
  return std::string(entry(view).name);
}

std::optional<View> findView(std::string_view name) {
  for (const ViewEntry& e : kViews)
    if (e.name == name) return e.view;
  return std::nullopt;
}

render::ViewMode rasterMode(View view) {
  return entry(view).mode;
}

render::FrameImage sideBySide(const render::FrameImage& left, const render::FrameImage& right) {
  assert(left.width == right.width && left.height == right.height && left.isFloat == right.isFloat);
  render::FrameImage out;
  out.width = left.width * 2;
  out.height = left.height;
  out.isFloat = left.isFloat;
  const std::size_t bpp = left.isFloat ? 8 : 4;
  const std::size_t row = std::size_t{left.width} * bpp;
  out.pixels.resize(row * 2 * left.height);
  for (std::size_t y = 0; y < left.height; ++y) {
    std::copy_n(left.pixels.data() + y * row, row, out.pixels.data() + y * 2 * row);
    std::copy_n(right.pixels.data() + y * row, row, out.pixels.data() + y * 2 * row + row);
  }
  return out;
}

}  // namespace locshade::session
