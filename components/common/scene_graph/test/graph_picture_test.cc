#include "components/common/scene_graph/graph_picture.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace mqa::graph {
namespace {

SceneGraph TwoStacked() {
  SceneGraph g;
  g.episode_id = "e1";
  g.step = 1;
  Node a;
  a.id = 1;
  a.category = "book";
  a.bbox = {60, 80, 50, 40};
  a.visible_now = true;
  Node b = a;
  b.id = 2;
  b.category = "pen";
  b.bbox = {75, 90, 30, 8};
  Node c = a;
  c.id = 3;
  c.category = "key";
  c.bbox = {150, 150, 12, 12};
  c.visible_now = false;
  g.nodes = {a, b, c};
  g.edges = {{2, 1, Relation::kAbove, 1, EdgeSource::kObservedNow},
             {1, 2, Relation::kBelow, 1, EdgeSource::kObservedNow},
             {1, 3, Relation::kNearby, 0, EdgeSource::kObservedEarlier}};
  return g;
}

bool IsBackground(const cv::Mat& img, int u, int v) {
  const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
  return p == cv::Vec3b(static_cast<uint8_t>(kPictureBackground[0]),
                        static_cast<uint8_t>(kPictureBackground[1]),
                        static_cast<uint8_t>(kPictureBackground[2]));
}

TEST(GraphPicture, BlankCanvasHasTheScaledSizeAndTheBoxesDrawn) {
  PictureOptions o;
  o.scale = 3;
  const cv::Mat img = DrawGraphPicture(TwoStacked(), cv::Mat(), o);
  EXPECT_EQ(img.cols, 224 * 3);
  EXPECT_EQ(img.rows, 224 * 3);
  EXPECT_EQ(img.type(), CV_8UC3);
  // The book's box edges (left edge at x = 60 px, bottom edge at y = 120 px) are drawn in
  // the book's colour; the middle of an empty region stays background.
  const cv::Vec3b book(static_cast<uint8_t>(NodeColour(1)[0]),
                       static_cast<uint8_t>(NodeColour(1)[1]),
                       static_cast<uint8_t>(NodeColour(1)[2]));
  EXPECT_EQ(img.at<cv::Vec3b>(110 * 3, 60 * 3), book);
  EXPECT_FALSE(IsBackground(img, 85 * 3, 120 * 3 - 1));
  EXPECT_TRUE(IsBackground(img, 200 * 3, 60 * 3));
  // The hidden key's dashed box is there too.
  int drawn = 0;
  for (int v = 150 * 3; v < 162 * 3; ++v) drawn += !IsBackground(img, 150 * 3, v);
  EXPECT_GT(drawn, 0);
}

TEST(GraphPicture, DrawsOverTheFrameAndThePush) {
  const cv::Mat frame(224, 224, CV_8UC3, cv::Scalar(10, 20, 30));
  PictureOptions o;
  o.scale = 1;
  o.push = PicturePush{5, 5, 0};
  const cv::Mat img = DrawGraphPicture(SceneGraph{}, frame, o);
  EXPECT_EQ(img.size(), frame.size());
  // The push arrow leaves (44, 44) along +u.
  EXPECT_NE(img.at<cv::Vec3b>(44, 70), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(img.at<cv::Vec3b>(120, 70), cv::Vec3b(10, 20, 30));
}

TEST(GraphPicture, RejectsBadInput) {
  PictureOptions o;
  o.scale = 0;
  EXPECT_THROW(DrawGraphPicture(TwoStacked(), cv::Mat(), o), std::invalid_argument);
  o.scale = 2;
  EXPECT_THROW(DrawGraphPicture(TwoStacked(), cv::Mat(10, 10, CV_8UC1), o), std::invalid_argument);
  o.push = PicturePush{28, 0, 0};
  EXPECT_THROW(DrawGraphPicture(TwoStacked(), cv::Mat(), o), std::invalid_argument);
  o.push = PicturePush{0, 0, 8};
  EXPECT_THROW(DrawGraphPicture(TwoStacked(), cv::Mat(), o), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::graph
