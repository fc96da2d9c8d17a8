#pragma once
// Test helpers shared by the sim-backend dataset tests: the ground truth of a
// freshly reset World (computed without the dataset code) and comparisons of
// truth against truth and against a saved instance-id image.

#include <gtest/gtest.h>

#include <map>
#include <opencv2/core.hpp>

#include "simulation/ground_truth/ground_truth_calculator.h"
#include "simulation/render/renderer.h"
#include "simulation/world/world.h"

namespace mqa::dataset::testing {

// The ground truth of a freshly reset World, computed without SimEpisodeWorld.
inline sim::FrameTruth ReferenceTruth(uint64_t seed, sim::Difficulty difficulty) {
  sim::World world;
  world.Reset(seed, difficulty);
  sim::Renderer renderer(sim::CameraModel::DefaultTopDown());
  renderer.SetObjects(world.objects());
  sim::RenderedFrame frame;
  sim::Silhouettes silhouettes;
  return sim::GroundTruthCalculator().RenderAndCalc(&renderer, world.objects(), world.CalcPoses(),
                                                    &frame, &silhouettes);
}

inline void ExpectSameTruth(const sim::FrameTruth& a, const sim::FrameTruth& b,
                            double pose_tol = 1e-12) {
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t k = 0; k < a.objects.size(); ++k) {
    const sim::ObjectTruth &x = a.objects[k], &y = b.objects[k];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.category, y.category);
    EXPECT_LE((x.X_WO.matrix() - y.X_WO.matrix()).cwiseAbs().maxCoeff(), pose_tol) << x.id;
    EXPECT_EQ(x.visible_pixels, y.visible_pixels) << x.id;
    EXPECT_EQ(x.alone_pixels, y.alone_pixels) << x.id;
    EXPECT_EQ(x.occluders, y.occluders) << x.id;
  }
  ASSERT_EQ(a.relations.size(), b.relations.size());
  for (size_t k = 0; k < a.relations.size(); ++k) {
    EXPECT_EQ(a.relations[k].src, b.relations[k].src);
    EXPECT_EQ(a.relations[k].dst, b.relations[k].dst);
    EXPECT_EQ(a.relations[k].relation, b.relations[k].relation);
  }
}

// Pixels per id of an id image (CV_16UC1).
inline std::map<int, int> CountIds(const cv::Mat& ids) {
  std::map<int, int> n;
  for (int v = 0; v < ids.rows; ++v)
    for (int u = 0; u < ids.cols; ++u) ++n[ids.at<uint16_t>(v, u)];
  return n;
}

inline void ExpectFrameMatchesTruth(const cv::Mat& ids, const sim::FrameTruth& truth) {
  ASSERT_EQ(ids.type(), CV_16UC1);
  ASSERT_EQ(ids.rows, 224);
  const std::map<int, int> n = CountIds(ids);
  for (const sim::ObjectTruth& o : truth.objects) {
    EXPECT_EQ(n.count(o.id) ? n.at(o.id) : 0, o.visible_pixels) << o.id;
  }
}

}  // namespace mqa::dataset::testing
