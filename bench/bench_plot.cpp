#include "bench_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

namespace locshade::bench {
namespace {

namespace IBA = OIIO::ImageBufAlgo;

const std::array<std::array<float, 3>, 11> kColours{{{0.12f, 0.47f, 0.71f},
                                                     {1.00f, 0.50f, 0.05f},
                                                     {0.17f, 0.63f, 0.17f},
                                                     {0.84f, 0.15f, 0.16f},
                                                     {0.58f, 0.40f, 0.74f},
                                                     {0.55f, 0.34f, 0.29f},
                                                     {0.89f, 0.47f, 0.76f},
                                                     {0.50f, 0.50f, 0.50f},
                                                     {0.74f, 0.74f, 0.13f},
                                                     {0.09f, 0.75f, 0.81f},
                                                     {0.10f, 0.10f, 0.35f}}};

std::array<float, 3> colour(int series) {
  return kColours[static_cast<std::size_t>(std::max(series, 0)) % kColours.size()];
}

struct Axes {
  int left, top, right, bottom;
  double x0, x1, y0, y1;  // log10 ranges
  int px(double x) const {
    const double t = (std::log10(x) - x0) / (x1 - x0);
    return left + static_cast<int>(std::lround(t * (right - left)));
  }
  int py(double y) const {
    const double t = (std::log10(y) - y0) / (y1 - y0);
    return bottom - static_cast<int>(std::lround(t * (bottom - top)));
  }
};

// OIIO's default font lookup fails on Debian 12; name a file it can open.
const std::string& fontPath() {
  static const std::string path = [] {
    for (const char* p : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                          "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
                          "/usr/share/fonts/TTF/DejaVuSans.ttf"})
      if (std::filesystem::exists(p)) return std::string(p);
    return std::string();
  }();
  return path;
}

void text(OIIO::ImageBuf& img, int x, int y, const std::string& s, int size,
          IBA::TextAlignX ax = IBA::TextAlignX::Left) {
  const float black[3] = {0.1f, 0.1f, 0.1f};
  IBA::render_text(img, x, y, s, size, fontPath(), black, ax);  // no font: no label
}

std::string decade(int e) {
  char b[32];
  if (e >= 0 && e <= 4) {
    std::snprintf(b, sizeof b, "%.0f", std::pow(10.0, e));
  } else if (e < 0 && e >= -3) {
    std::snprintf(b, sizeof b, "%.*f", -e, std::pow(10.0, e));
  } else {
    std::snprintf(b, sizeof b, "1e%d", e);
  }
  return b;
}

void marker(OIIO::ImageBuf& img, int x, int y, const std::array<float, 3>& c) {
  IBA::render_box(img, x - 3, y - 3, x + 3, y + 3, c, true);
}

}  // namespace

std::vector<std::size_t> paretoFront(const std::vector<PlotPoint>& points, int group) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].group == group) idx.push_back(i);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return points[a].x < points[b].x || (points[a].x == points[b].x && points[a].y < points[b].y);
  });
  std::vector<std::size_t> front;
  double best = INFINITY;
  for (std::size_t i : idx) {
    if (points[i].y < best) {
      front.push_back(i);
      best = points[i].y;
    }
  }
  return front;
}

namespace {

void drawSeriesLines(OIIO::ImageBuf& img, const PlotPanel& panel, const Axes& a, double yFloor) {
  std::set<int> series;
  for (const PlotPoint& p : panel.points) series.insert(p.series);
  for (int s : series) {
    std::vector<PlotPoint> pts;
    for (const PlotPoint& p : panel.points)
      if (p.series == s && p.x > 0.0) pts.push_back(p);
    std::sort(pts.begin(), pts.end(),
              [](const PlotPoint& l, const PlotPoint& r) { return l.x < r.x; });
    const std::array<float, 3> c = colour(s);
    for (std::size_t k = 1; k < pts.size(); ++k)
      IBA::render_line(img, a.px(pts[k - 1].x), a.py(std::max(pts[k - 1].y, yFloor)),
                       a.px(pts[k].x), a.py(std::max(pts[k].y, yFloor)), c);
  }
}

void drawParetoFronts(OIIO::ImageBuf& img, const PlotPanel& panel, const Axes& a, double yFloor) {
  const float axis[3] = {0.2f, 0.2f, 0.2f};
  const auto clampY = [&](double y) { return std::max(y, yFloor); };
  std::set<int> groups;
  for (const PlotPoint& p : panel.points) groups.insert(p.group);
  for (int g : groups) {
    const std::vector<std::size_t> front = paretoFront(panel.points, g);
    for (std::size_t k = 1; k < front.size(); ++k) {
      const PlotPoint& p = panel.points[front[k - 1]];
      const PlotPoint& q = panel.points[front[k]];
      IBA::render_line(img, a.px(p.x), a.py(clampY(p.y)), a.px(q.x), a.py(clampY(p.y)), axis);
      IBA::render_line(img, a.px(q.x), a.py(clampY(p.y)), a.px(q.x), a.py(clampY(q.y)), axis);
    }
  }
}

void drawPanel(OIIO::ImageBuf& img, const PlotPanel& panel, const Axes& frame,
               const std::string& xLabel, PlotLines lines) {
  Axes a = frame;
  double xmin = INFINITY, xmax = 0, ymax = panel.yFloor;
  for (const PlotPoint& p : panel.points) {
    if (!(p.x > 0.0)) continue;
    xmin = std::min(xmin, p.x);
    xmax = std::max(xmax, p.x);
    ymax = std::max(ymax, p.y);
  }
  if (!std::isfinite(xmin)) xmin = xmax = 1.0;
  a.x0 = std::floor(std::log10(xmin));
  a.x1 = std::max(a.x0 + 1.0, std::ceil(std::log10(xmax)));
  a.y0 = std::floor(std::log10(panel.yFloor));
  a.y1 = std::max(a.y0 + 1.0, std::ceil(std::log10(ymax)));
  const float grid[3] = {0.88f, 0.88f, 0.88f}, axis[3] = {0.2f, 0.2f, 0.2f};
  for (int e = static_cast<int>(a.x0); e <= static_cast<int>(a.x1); ++e) {
    const int x = a.px(std::pow(10.0, e));
    IBA::render_line(img, x, a.top, x, a.bottom, grid);
    text(img, x, a.bottom + 22, decade(e), 16, IBA::TextAlignX::Center);
  }
  for (int e = static_cast<int>(a.y0); e <= static_cast<int>(a.y1); ++e) {
    const int y = a.py(std::pow(10.0, e));
    IBA::render_line(img, a.left, y, a.right, y, grid);
    text(img, a.left - 8, y + 5, e == static_cast<int>(a.y0) ? "<=" + decade(e) : decade(e), 16,
         IBA::TextAlignX::Right);
  }
  IBA::render_box(img, a.left, a.top, a.right, a.bottom, axis, false);
  text(img, (a.left + a.right) / 2, a.bottom + 50, xLabel, 18, IBA::TextAlignX::Center);
  text(img, a.left, a.top - 12, panel.yLabel, 18);

  if (lines == PlotLines::SeriesByX)
    drawSeriesLines(img, panel, a, panel.yFloor);
  else
    drawParetoFronts(img, panel, a, panel.yFloor);
  const auto clampY = [&](double y) { return std::max(y, panel.yFloor); };
  for (const PlotPoint& p : panel.points)
    if (p.x > 0.0) marker(img, a.px(p.x), a.py(clampY(p.y)), colour(p.series));
}

}  // namespace

bool writePlot(const std::filesystem::path& path, const PlotSpec& spec, std::string& error) {
  constexpr int kLegend = 290;
  const int panels = std::max<int>(1, static_cast<int>(spec.panels.size()));
  const int width = panels * spec.panelWidth + kLegend;
  OIIO::ImageSpec is(width, spec.height, 3, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf img(is);
  const float white[3] = {1.0f, 1.0f, 1.0f};
  IBA::fill(img, white);
  text(img, width / 2, 30, spec.title, 20, IBA::TextAlignX::Center);
  for (int i = 0; i < static_cast<int>(spec.panels.size()); ++i) {
    const int x0 = i * spec.panelWidth;
    const Axes frame{x0 + 90, 70, x0 + spec.panelWidth - 30, spec.height - 90, 0, 1, 0, 1};
    drawPanel(img, spec.panels[static_cast<std::size_t>(i)], frame, spec.xLabel, spec.lines);
  }
  for (std::size_t s = 0; s < spec.series.size(); ++s) {
    const int y = 90 + static_cast<int>(s) * 26;
    const int x = panels * spec.panelWidth + 10;
    marker(img, x, y, colour(static_cast<int>(s)));
    text(img, x + 12, y + 6, spec.series[s], 15);
  }
  if (!img.write(path.string(), OIIO::TypeDesc::UINT8)) {
    error = img.geterror();
    return false;
  }
  return true;
}

}  // namespace locshade::bench
