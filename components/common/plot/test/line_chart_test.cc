#include "components/common/plot/line_chart.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace mqa::plot {
namespace {

TEST(LineChart, WritesAPictureWithTheSeriesDrawn) {
  const std::string path = ::testing::TempDir() + "/line_chart_test.png";
  LineChart c{
      "loss",
      "epoch",
      {{"train", {0, 1, 2}, {3, 2, 1}, false}, {"recall", {0, 1, 2}, {0.2, 0.5, 0.9}, true}}};
  WriteLineChart(c, path);
  const cv::Mat img = cv::imread(path);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 900);
  // Some pixels carry the first series' colour (blue-ish, BGR 200,80,30).
  int coloured = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u)
      if (img.at<cv::Vec3b>(v, u) == cv::Vec3b(200, 80, 30)) ++coloured;
  EXPECT_GT(coloured, 50);
}

TEST(LineChart, RefusesMismatchedSeries) {
  LineChart c{"x", "y", {{"bad", {0, 1}, {1}, false}}};
  EXPECT_THROW(WriteLineChart(c, ::testing::TempDir() + "/bad.png"), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::plot
