// Backends by name: ground-truth builds, learned refuses a missing or corrupt model
// naming the file,
// unknown names list the known ones, a new backend can be registered.
#include "components/perception/backends/backend_registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace mqa::perception {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& name, const DetectorOptions& options) {
  try {
    MakeDetector(name, options);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(BackendRegistryTest, KnowsGroundTruthAndLearned) {
  const std::vector<std::string> names = DetectorBackendNames();
  ASSERT_GE(names.size(), 2u);
  EXPECT_EQ(names[0], "ground-truth");
  EXPECT_EQ(names[1], "learned");
}

TEST(BackendRegistryTest, GroundTruthBuilds) {
  std::unique_ptr<Detector> d = MakeDetector("ground-truth", {});
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->backend(), "ground-truth");
  EXPECT_TRUE(d->needs_truth());
  EXPECT_EQ(d->input_size(), (ImageSize{224, 224}));
}

TEST(BackendRegistryTest, LearnedWithMissingModelNamesTheFile) {
  EXPECT_THROW(MakeDetector("learned", {"/nonexistent/perception.pt"}), std::runtime_error);
  EXPECT_THAT(ErrorOf("learned", {"/nonexistent/perception.pt"}),
              HasSubstr("model file '/nonexistent/perception.pt' not found"));
  EXPECT_THAT(ErrorOf("learned", {""}), HasSubstr("needs a model file"));
}

TEST(BackendRegistryTest, LearnedWithACorruptModelRefusesNamingIt) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "mqa_backend_registry_test.pt").string();
  std::ofstream(path) << "not a model";
  EXPECT_THAT(ErrorOf("learned", {path}), HasSubstr("cannot load model file '" + path + "'"));
  std::remove(path.c_str());
}

TEST(BackendRegistryTest, UnknownNameListsKnownOnes) {
  EXPECT_THROW(MakeDetector("mask-rcnn", {}), std::invalid_argument);
  EXPECT_THAT(ErrorOf("mask-rcnn", {}),
              HasSubstr("unknown backend 'mask-rcnn' (known: ground-truth, learned"));
}

// A plug-in backend: implement Detector, register a name, pick it by that name.
class FixedDetector : public Detector {
 public:
  std::string_view backend() const override { return "fixed"; }
  ImageSize input_size() const override { return {64, 48}; }

 protected:
  graph::FrameDetections DoDetect(const RgbdFrame& frame, const SimTruth*) override {
    graph::FrameDetections out;
    out.episode_id = frame.episode_id;
    out.detections.resize(1);
    out.detections[0].category = "key";
    return out;
  }
};

TEST(BackendRegistryTest, APluggedInBackendIsChosenByName) {
  RegisterDetectorBackend("fixed", [](const DetectorOptions&) -> std::unique_ptr<Detector> {
    return std::make_unique<FixedDetector>();
  });
  std::unique_ptr<Detector> d = MakeDetector("fixed", {});
  RgbdFrame f;
  f.episode_id = "e";
  f.color_width = f.depth.width = 64;
  f.color_height = f.depth.height = 48;
  f.rgb.assign(64 * 48 * 3, 0);
  f.depth.data.assign(64 * 48, 1.0f);
  const graph::FrameDetections out = d->Detect(f);
  ASSERT_EQ(out.detections.size(), 1u);
  EXPECT_EQ(out.detections[0].category, "key");
  EXPECT_THROW(RegisterDetectorBackend("", [](const DetectorOptions&) { return nullptr; }),
               std::invalid_argument);
}

}  // namespace
}  // namespace mqa::perception
