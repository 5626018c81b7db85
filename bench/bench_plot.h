#pragma once
// PNG plots on log-log axes, drawn with OpenImageIO's render_* calls (labels
// need a system font, render_text; the plot is still written without one):
// - run time against error, with the Pareto front (no other point both
//   faster and more accurate) of each group of points drawn as a line;
// - cost curves: each series' points joined in order of x.
#include <filesystem>
#include <string>
#include <vector>

namespace locshade::bench {

struct PlotPoint {
  double x = 0.0;  // > 0 (log axis)
  double y = 0.0;  // >= 0: values below the axis floor are drawn on it
  int series = 0;  // colour / legend entry
  int group = 0;   // points of one group share a Pareto front
};

// One panel: its own y axis (log, values below yFloor drawn on the floor).
struct PlotPanel {
  std::string yLabel;
  double yFloor = 1e-5;
  std::vector<PlotPoint> points;
};

// How points are joined: the Pareto front of each group (stepped, black), or
// each series by increasing x (in the series' colour).
enum class PlotLines { ParetoFront, SeriesByX };

struct PlotSpec {
  std::string title, xLabel;
  PlotLines lines = PlotLines::ParetoFront;
  std::vector<std::string> series;  // legend, by PlotPoint::series
  std::vector<PlotPanel> panels;    // side by side, sharing the x label
  int panelWidth = 700, height = 760;
};

// Writes the plot to `path` (PNG). Returns false with `error` set on failure.
bool writePlot(const std::filesystem::path& path, const PlotSpec& spec, std::string& error);

// Indices of the Pareto-optimal points of `points` within `group`
// (minimising x and y), by increasing x.
std::vector<std::size_t> paretoFront(const std::vector<PlotPoint>& points, int group);

}  // namespace locshade::bench
