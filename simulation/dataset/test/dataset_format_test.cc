#include "simulation/dataset/dataset_format.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

namespace mqa::dataset {
namespace {

using ::testing::HasSubstr;

TEST(DatasetFormatTest, SplitSeedsAreDisjoint) {
  std::set<uint64_t> seen;
  for (const Split s : {Split::kTrain, Split::kVal, Split::kTest}) {
    for (uint64_t base : {0u, 1u, 7u}) {
      for (uint64_t i = 0; i < 2000; ++i) EXPECT_TRUE(seen.insert(SceneSeed(s, base, i)).second);
    }
  }
  EXPECT_EQ(SceneSeed(Split::kTest, 3, 5), SceneSeed(Split::kTest, 3, 5));
  EXPECT_THROW(ParseSplit("dev"), std::invalid_argument);
  EXPECT_EQ(EpisodeId(12, 3), "s000012_q3");
}

TEST(DatasetFormatTest, TruthAndQuestionRoundTrip) {
  sim::FrameTruth t;
  sim::ObjectTruth o;
  o.id = 4;
  o.category = "pen";
  o.X_WO =
      Eigen::Translation3d(0.1, -0.05, 0.01) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  o.visible_pixels = 10, o.alone_pixels = 40, o.visible_fraction = 0.25;
  o.bbox_x = 1, o.bbox_y = 2, o.bbox_w = 3, o.bbox_h = 4;
  o.occluders = {2, 7};
  t.objects.push_back(o);
  t.relations.push_back({4, 2, sim::Relation::kBelow});
  const sim::FrameTruth back = FrameTruthFromJson(nlohmann::json::parse(ToJson(t).dump()));
  ASSERT_EQ(back.objects.size(), 1u);
  EXPECT_EQ(back.objects[0].occluders, o.occluders);
  EXPECT_TRUE(back.objects[0].X_WO.isApprox(o.X_WO, 1e-12));
  EXPECT_EQ(back.relations[0].relation, sim::Relation::kBelow);
  EXPECT_EQ(ToJson(back).dump(), ToJson(t).dump());
  // Version 3 writes the one pose spelling; version 1 and 2 truth (flat p_WO, q_WO) still reads.
  const nlohmann::json v3 = ToJson(t);
  EXPECT_TRUE(v3["objects"][0]["X_WO"].contains("q_wxyz"));
  nlohmann::json v2 = v3;
  v2["objects"][0].erase("X_WO");
  v2["objects"][0].erase("occluder_pixels");
  const Eigen::Quaterniond q_WO(o.X_WO.rotation());
  v2["objects"][0]["p_WO"] = {0.1, -0.05, 0.01};
  v2["objects"][0]["q_WO"] = {q_WO.w(), q_WO.x(), q_WO.y(), q_WO.z()};
  EXPECT_TRUE(FrameTruthFromJson(v2).objects[0].X_WO.isApprox(o.X_WO, 1e-12));
  v2["objects"][0]["q_WO"] = {1, 0, 0};
  EXPECT_THROW(FrameTruthFromJson(v2), std::runtime_error);
  questions::Question q{{questions::QuestionType::kSpatialYesNo, "pen", "book"},
                        "spatial_yesno",
                        1,
                        "Is there a pen below the book?",
                        "yes",
                        "hidden",
                        2};
  EXPECT_EQ(QuestionFromJson(ToJson(q)), q);
  EXPECT_EQ(ToJson(q).at("evidence_layers_above"), 2);
  q.reference_at_frame0.clear();  // version 1: no field, read as ""
  q.evidence_layers_above = -1;   // before version 5: no field, read as -1
  EXPECT_FALSE(ToJson(q).contains("reference_at_frame0"));
  EXPECT_FALSE(ToJson(q).contains("evidence_layers_above"));
  EXPECT_EQ(QuestionFromJson(ToJson(q)), q);
}

TEST(DatasetFormatTest, ManifestRoundTripAndCorruption) {
  Manifest m;
  m.config.scenes = 3;
  m.config.split = Split::kTest;
  m.config.templates_fingerprint = "abc";
  m.config.catalogue_fingerprint = "0123456789abcdef";
  m.complete = true;
  m.episodes = {"s000000_q0"};
  const Manifest back = ManifestFromJson(ToJson(m));
  EXPECT_EQ(ConfigDifference(back.config, m.config), "");
  EXPECT_EQ(back.episodes, m.episodes);
  nlohmann::json j = ToJson(m);
  j.erase("scenes");
  EXPECT_THAT(
      [&] {
        try {
          ManifestFromJson(j);
        } catch (const std::runtime_error& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("'scenes'"));
  EXPECT_EQ(back.version, 5);
  EXPECT_EQ(back.config.catalogue_fingerprint, "0123456789abcdef");
  j = ToJson(m);
  EXPECT_EQ(j.at("version"), 5);
  // Another catalogue is another dataset: a rerun into the directory is refused on this field.
  Manifest other = m;
  other.config.catalogue_fingerprint = "fedcba9876543210";
  EXPECT_EQ(ConfigDifference(other.config, m.config), "catalogue_fingerprint");
  other = m;
  other.config.oracle_trials = 0;
  EXPECT_EQ(ConfigDifference(other.config, m.config), "oracle_trials");
  EXPECT_EQ(ManifestFromJson(ToJson(other)).config.oracle_trials, 0);
  // Version 5: the reach bound of the questions is part of the dataset; older ones had none.
  other = m;
  other.config.max_layers_above = 1;
  EXPECT_EQ(ConfigDifference(other.config, m.config), "max_layers_above");
  EXPECT_EQ(ManifestFromJson(ToJson(other)).config.max_layers_above, 1);
  {
    nlohmann::json v4 = ToJson(m);
    v4["version"] = 4;
    v4.erase("max_layers_above");
    EXPECT_EQ(ManifestFromJson(v4).config.max_layers_above, -1);
    v4["version"] = 5;
    EXPECT_THROW(ManifestFromJson(v4), std::runtime_error);
  }
  // Version 4 requires the field; versions 1 to 3 had none and stay readable.
  j.erase("catalogue_fingerprint");
  EXPECT_THROW(ManifestFromJson(j), std::runtime_error);
  j["version"] = 1;
  EXPECT_EQ(ManifestFromJson(j).version, 1);
  j["version"] = 2;
  EXPECT_EQ(ManifestFromJson(j).version, 2);
  j["version"] = 3;
  EXPECT_EQ(ManifestFromJson(j).version, 3);
  EXPECT_EQ(ManifestFromJson(j).config.catalogue_fingerprint, "");
  j["version"] = 6;
  EXPECT_THROW(ManifestFromJson(j), std::runtime_error);
  j["version"] = 0;
  EXPECT_THROW(ManifestFromJson(j), std::runtime_error);
  const std::string dir = ::testing::TempDir() + "/corrupt_manifest";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/manifest.json") << "{\"format\": \"mqa-dataset\", \"vers";
  try {
    ReadManifest(dir);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("corrupt JSON"));
    EXPECT_THAT(e.what(), HasSubstr("manifest.json"));
  }
}

TEST(DatasetFormatTest, DepthMillimetres) {
  cv::Mat d(2, 2, CV_32FC1, cv::Scalar(0.9876f));
  d.at<float>(0, 0) = 0.0f;
  const cv::Mat mm = DepthToMillimetres(d);
  EXPECT_EQ(mm.at<uint16_t>(0, 0), 0);
  EXPECT_EQ(mm.at<uint16_t>(1, 1), 988);
  EXPECT_NEAR(DepthFromMillimetres(mm).at<float>(1, 1), 0.988f, 1e-6);
}

}  // namespace
}  // namespace mqa::dataset
