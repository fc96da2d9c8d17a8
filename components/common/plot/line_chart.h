#pragma once
// Line charts as PNG (OpenCV), for training curves and per-step results.
//
//   LineChart c{"training", "epoch"};
//   c.series.push_back({"train loss", xs, ys, /*right_axis=*/false});
//   WriteLineChart(c, "curve.png");
// Series on the left axis share its range (from the data); series on the right
// axis share a [0, 1] range (accuracies, precisions). Non-finite points are skipped.

#include <string>
#include <vector>

namespace mqa::plot {

struct Series {
  std::string name;
  std::vector<double> x, y;
  bool right_axis = false;
};

struct LineChart {
  std::string title;
  std::string x_label;
  std::vector<Series> series;
  int width = 900, height = 480;
};

// Throws std::invalid_argument when a series' x and y differ in length, and
// std::runtime_error naming `path` when it cannot be written.
void WriteLineChart(const LineChart& chart, const std::string& path);

}  // namespace mqa::plot
