#include "components/common/plot/line_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace mqa::plot {

namespace {

const cv::Scalar kColours[] = {{200, 80, 30},  {40, 140, 40},  {30, 60, 200},
                               {150, 50, 150}, {20, 150, 180}, {90, 90, 90}};

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), std::fabs(v) >= 100 ? "%.0f" : "%.3g", v);
  return buf;
}

}  // namespace

void WriteLineChart(const LineChart& chart, const std::string& path) {
  // Ranges: x over every series, left y over the left-axis series.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0;
  double y0 = x0, y1 = -x0;
  for (const Series& s : chart.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("line chart: series '" + s.name + "' has " +
                                  std::to_string(s.x.size()) + " x and " +
                                  std::to_string(s.y.size()) + " y values");
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      if (!s.right_axis) {
        y0 = std::min(y0, s.y[i]);
        y1 = std::max(y1, s.y[i]);
      }
    }
  }
  if (!(x1 > x0)) {
    x0 = std::isfinite(x0) ? x0 - 1 : 0;
    x1 = x0 + 2;
  }
  if (!(y1 > y0)) {
    y0 = std::isfinite(y0) ? y0 - 1 : 0;
    y1 = y0 + 2;
  }
  y0 = std::min(y0, 0.0);

  const int w = chart.width, h = chart.height;
  const int left = 70, right = w - 60, top = 40, bottom = h - 50;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto px = [&](double x) {
    return left + static_cast<int>((x - x0) / (x1 - x0) * (right - left));
  };
  const auto py = [&](double y, bool r) {
    const double lo = r ? 0.0 : y0, hi = r ? 1.0 : y1;
    return bottom - static_cast<int>((y - lo) / (hi - lo) * (bottom - top));
  };
  // Grid and axis labels.
  for (int k = 0; k <= 4; ++k) {
    const int y = bottom - k * (bottom - top) / 4;
    cv::line(img, {left, y}, {right, y}, {225, 225, 225}, 1);
    cv::putText(img, Number(y0 + (y1 - y0) * k / 4), {5, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                {60, 60, 60}, 1, cv::LINE_AA);
    cv::putText(img, Number(k / 4.0), {right + 6, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                {60, 60, 60}, 1, cv::LINE_AA);
  }
  for (int k = 0; k <= 5; ++k) {
    const double x = x0 + (x1 - x0) * k / 5;
    cv::putText(img, Number(x), {px(x) - 10, bottom + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                {60, 60, 60}, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {left, top}, {right, bottom}, {120, 120, 120}, 1);
  cv::putText(img, chart.title, {left, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1,
              cv::LINE_AA);
  cv::putText(img, chart.x_label, {(left + right) / 2 - 20, h - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              {0, 0, 0}, 1, cv::LINE_AA);
  // Series, with a legend.
  for (size_t k = 0; k < chart.series.size(); ++k) {
    const Series& s = chart.series[k];
    const cv::Scalar c = kColours[k % (sizeof(kColours) / sizeof(kColours[0]))];
    cv::Point prev{-1, -1};
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const cv::Point p{px(s.x[i]), py(s.y[i], s.right_axis)};
      if (prev.x >= 0) cv::line(img, prev, p, c, 2, cv::LINE_AA);
      cv::circle(img, p, 2, c, cv::FILLED);
      prev = p;
    }
    const int ly = top + 16 + 16 * static_cast<int>(k);
    cv::line(img, {left + 10, ly - 4}, {left + 30, ly - 4}, c, 2);
    cv::putText(img, s.name + (s.right_axis ? " (right)" : ""), {left + 36, ly},
                cv::FONT_HERSHEY_SIMPLEX, 0.42, {0, 0, 0}, 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path, img)) throw std::runtime_error(path + ": cannot write the chart");
}

}  // namespace mqa::plot
