// The perception node over DDS (in-process, its own domain): a scripted
// Observation + GroundTruth give Detections with the frame's episode and step
// and masks equal to the ids; bad frames are counted and skipped while the node
// keeps working; a late-started node serves the current frame; a learned
// backend without its model refuses to start, naming the file; a learned backend
// with a (tiny, trained here) model publishes the frame's detections without any
// truth and skips a NaN-free-less frame with an error.

#include "components/perception/perception_node.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>

#include <opencv2/core.hpp>
#include <sstream>
#include "components/common/dds/conversions.h"
#include "components/common/scene_graph/mask_rle.h"
#include "components/perception/learned/perception_trainer.h"

namespace mqa::perception {
namespace {

using ::testing::HasSubstr;
constexpr int kDomain = 84;  // this test binary's own DDS domain
constexpr int kW = 224, kH = 224;
constexpr double kTimeoutS = 20.0;

// A hand-built frame: ids, depth and truth objects of a 224 x 224 scene.
struct ScriptedFrame {
  std::string episode_id = "ep-1";
  int step = 0;
  std::vector<uint16_t> ids = std::vector<uint16_t>(kW * kH, 0);
  std::vector<float> depth = std::vector<float>(kW * kH, 1.0f);
  std::vector<std::array<uint8_t, 3>> rgb = std::vector<std::array<uint8_t, 3>>(kW * kH);
  std::vector<ObjectTruthIn> objects{{4, "key", 1.0}, {6, "notebook", 0.75}, {8, "clock", 0.0}};

  ScriptedFrame() {
    Paint(6, 60, 119, 50, 99, 0.97f);   // notebook
    Paint(4, 100, 129, 90, 94, 0.95f);  // key, partly on it
  }
  void Paint(int id, int u0, int u1, int v0, int v1, float z) {
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        ids[v * kW + u] = static_cast<uint16_t>(id);
        depth[v * kW + u] = z;
      }
    }
  }
  mqa::msg::Observation Observation(int width = kW, int height = kH,
                                    const std::string& color_encoding = "rgb8") const {
    mqa::msg::Observation o;
    o.episode_id(episode_id);
    o.step(static_cast<uint32_t>(step));
    o.header().stamp().sec(1700000000);
    o.header().frame_id("camera_color_optical_frame");
    std::vector<uint8_t> pixels(static_cast<size_t>(width) * height * 3, 90);
    dds::FillImage(width, height, color_encoding, pixels.data(), o.color());
    std::vector<float> d(static_cast<size_t>(width) * height, 1.0f);
    if (width == kW && height == kH) d = depth;
    dds::FillImage(width, height, "32FC1", d.data(), o.depth());
    return o;
  }
  mqa::msg::GroundTruth Truth() const {
    mqa::msg::GroundTruth t;
    t.episode_id(episode_id);
    t.step(static_cast<uint32_t>(step));
    for (const ObjectTruthIn& in : objects) {
      mqa::msg::ObjectTruth o;
      o.id(in.id);
      o.category(in.category);
      o.visible_fraction(static_cast<float>(in.visible_fraction));
      t.objects().push_back(o);
    }
    dds::FillImage(kW, kH, "16UC1", ids.data(), t.instances());
    return t;
  }
};

PerceptionNodeOptions Options(const std::string& backend = "ground-truth") {
  PerceptionNodeOptions o;
  o.node.component_name = "perception";
  o.node.dds.domain_id = kDomain;
  o.node.health_period_s = 0.2;
  o.backend = backend;
  return o;
}

// The test's side of the bus: publishes inputs, collects detections.
class Bench {
 public:
  Bench()
      : participant_(MakeParticipantOptions()),
        observation_pub_(participant_, dds::topics::kObservation),
        truth_pub_(participant_, dds::topics::kGroundTruthObjects),
        detections_sub_(participant_, dds::topics::kDetections,
                        [this](const mqa::msg::Detections& d, const dds::ReceiveInfo&) {
                          std::lock_guard<std::mutex> lock(mutex_);
                          received_.push_back(d);
                          cv_.notify_all();
                        }) {}

  // Waits until `node` and this bench see each other on every topic.
  bool Connect(const PerceptionNode& node) {
    return observation_pub_.WaitForSubscribers(1, kTimeoutS) &&
           (!node.detector().needs_truth() || truth_pub_.WaitForSubscribers(1, kTimeoutS)) &&
           detections_sub_.WaitForPublishers(1, kTimeoutS) &&
           dds::WaitUntil([&] { return node.detections_subscribers() >= 1; }, kTimeoutS);
  }
  void Publish(const mqa::msg::Observation& o) { ASSERT_TRUE(observation_pub_.Publish(o)); }
  void Publish(const mqa::msg::GroundTruth& t) { ASSERT_TRUE(truth_pub_.Publish(t)); }

  std::optional<mqa::msg::Detections> WaitFor(const std::string& episode, uint32_t step) {
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<mqa::msg::Detections> found;
    cv_.wait_for(lock, std::chrono::duration<double>(kTimeoutS), [&] {
      for (const auto& d : received_) {
        if (d.episode_id() == episode && d.step() == step) found = d;
      }
      return found.has_value();
    });
    return found;
  }
  std::vector<mqa::msg::Detections> received() {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

 private:
  static dds::ParticipantOptions MakeParticipantOptions() {
    dds::ParticipantOptions o;
    o.domain_id = kDomain;
    o.name = "perception-test-bench";
    return o;
  }

  dds::Participant participant_;
  dds::Publisher<mqa::msg::ObservationPubSubType> observation_pub_;
  dds::Publisher<mqa::msg::GroundTruthPubSubType> truth_pub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<mqa::msg::Detections> received_;
  dds::Subscriber<mqa::msg::DetectionsPubSubType> detections_sub_;
};

bool WaitForErrors(PerceptionNode& node, uint64_t count) {
  return dds::WaitUntil([&] { return node.health().CalcReport().errors >= count; }, kTimeoutS);
}

// Detections of the scripted frame are its truth, masks decoded from the runs.
void ExpectScriptedDetections(const mqa::msg::Detections& d, const ScriptedFrame& frame) {
  EXPECT_EQ(d.episode_id(), frame.episode_id);
  EXPECT_EQ(d.step(), static_cast<uint32_t>(frame.step));
  EXPECT_EQ(d.width(), static_cast<uint32_t>(kW));
  EXPECT_EQ(d.height(), static_cast<uint32_t>(kH));
  EXPECT_EQ(d.backend(), "ground-truth");
  EXPECT_EQ(d.header().frame_id(), "camera_color_optical_frame");
  EXPECT_EQ(d.header().stamp().sec(), 1700000000);
  ASSERT_EQ(d.detections().size(), 2u);  // the clock has no visible pixel
  EXPECT_EQ(d.detections()[0].id(), 4);
  EXPECT_EQ(d.detections()[0].category(), "key");
  EXPECT_EQ(d.detections()[1].id(), 6);
  EXPECT_EQ(d.detections()[1].category(), "notebook");
  EXPECT_FLOAT_EQ(d.detections()[1].visible_fraction(), 0.75f);
  EXPECT_EQ(d.detections()[0].bbox().x(), 100.0f);
  EXPECT_EQ(d.detections()[0].bbox().y(), 90.0f);
  EXPECT_EQ(d.detections()[0].bbox().width(), 30.0f);
  EXPECT_EQ(d.detections()[0].bbox().height(), 5.0f);
  for (const mqa::msg::Detection& det : d.detections()) {
    EXPECT_EQ(det.score(), 1.0f);
    const graph::Mask mask = graph::DecodeRle(det.mask_runs(), kW, kH);
    for (int i = 0; i < kW * kH; ++i) {
      ASSERT_EQ(mask.data[i] != 0, frame.ids[i] == det.id()) << "id " << det.id() << " px " << i;
    }
  }
  // The key: centroid (114.5, 92) at 0.95 m -> x = 3 px right, y = 19.5 px up, z = 0.05.
  EXPECT_NEAR(d.detections()[0].p_WO().x(), 3.0 / 373.33 * 0.95, 1e-6);
  EXPECT_NEAR(d.detections()[0].p_WO().y(), 19.5 / 373.33 * 0.95, 1e-6);
  EXPECT_NEAR(d.detections()[0].p_WO().z(), 0.05, 1e-6);
}

TEST(PerceptionNodeTest, PublishesDetectionsOfAScriptedFrameInEitherOrder) {
  Bench bench;
  PerceptionNode node(Options());
  ASSERT_TRUE(bench.Connect(node));
  // Step 0: truth first, then the observation.
  ScriptedFrame frame;
  bench.Publish(frame.Truth());
  bench.Publish(frame.Observation());
  std::optional<mqa::msg::Detections> d = bench.WaitFor("ep-1", 0);
  ASSERT_TRUE(d);
  ExpectScriptedDetections(*d, frame);
  // Step 1: the observation first, then the truth.
  frame.step = 1;
  bench.Publish(frame.Observation());
  bench.Publish(frame.Truth());
  d = bench.WaitFor("ep-1", 1);
  ASSERT_TRUE(d);
  ExpectScriptedDetections(*d, frame);
  EXPECT_EQ(node.health().CalcReport().errors, 0u);
}

TEST(PerceptionNodeTest, BadFramesAreCountedAndSkippedAndTheNodeKeepsWorking) {
  Bench bench;
  PerceptionNode node(Options());
  ASSERT_TRUE(bench.Connect(node));
  ScriptedFrame frame;
  frame.episode_id = "ep-bad";
  // Wrong encoding (refused by the detector on the worker).
  frame.step = 0;
  bench.Publish(frame.Truth());
  bench.Publish(frame.Observation(kW, kH, "bgr8"));
  ASSERT_TRUE(WaitForErrors(node, 1));
  EXPECT_THAT(node.health().CalcReport().message, HasSubstr("expected rgb8, got 'bgr8'"));
  // Wrong size.
  frame.step = 1;
  bench.Publish(frame.Truth());
  bench.Publish(frame.Observation(100, 80));
  ASSERT_TRUE(WaitForErrors(node, 2));
  EXPECT_THAT(node.health().CalcReport().message, HasSubstr("size 100x80 is not supported"));
  // An encoding nobody knows (refused while converting, in the callback).
  frame.step = 2;
  mqa::msg::Observation odd = frame.Observation();
  odd.color().encoding("yuv422");
  bench.Publish(odd);
  ASSERT_TRUE(WaitForErrors(node, 3));
  EXPECT_THAT(node.health().CalcReport().message, HasSubstr("observation.color"));
  // NaN depth on an object.
  frame.step = 3;
  mqa::msg::Observation nan_depth = frame.Observation();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan_depth.depth().data().data() + (92 * kW + 110) * 4, &nan, 4);
  bench.Publish(frame.Truth());
  bench.Publish(nan_depth);
  ASSERT_TRUE(WaitForErrors(node, 4));
  EXPECT_THAT(node.health().CalcReport().message, HasSubstr("NaN (no hit) at pixel (110, 92)"));
  // The next good frame is served.
  frame.step = 4;
  bench.Publish(frame.Truth());
  bench.Publish(frame.Observation());
  std::optional<mqa::msg::Detections> d = bench.WaitFor("ep-bad", 4);
  ASSERT_TRUE(d);
  ExpectScriptedDetections(*d, frame);
  // Nothing was published for the bad frames.
  for (const mqa::msg::Detections& r : bench.received()) EXPECT_EQ(r.step(), 4u);
  // (The node counts a sample out once its write returned.)
  EXPECT_TRUE(
      dds::WaitUntil([&] { return node.health().CalcReport().messages_out >= 1; }, kTimeoutS));
  EXPECT_EQ(node.health().CalcReport().messages_out, 1u);
  EXPECT_EQ(node.health().CalcReport().errors, 4u);
}

TEST(PerceptionNodeTest, ALateStartedNodeServesTheCurrentFrame) {
  Bench bench;
  ScriptedFrame frame;
  frame.episode_id = "ep-late";
  frame.step = 5;
  bench.Publish(frame.Truth());
  bench.Publish(frame.Observation());
  // Both inputs are transient local: the node gets them on joining, and waits
  // for the bench's (already running) reader before its first publication.
  PerceptionNode node(Options());
  std::optional<mqa::msg::Detections> d = bench.WaitFor("ep-late", 5);
  ASSERT_TRUE(d);
  ExpectScriptedDetections(*d, frame);
  EXPECT_TRUE(
      dds::WaitUntil([&] { return node.health().CalcReport().messages_out >= 1; }, kTimeoutS));
  EXPECT_EQ(node.health().CalcReport().errors, 0u);
  EXPECT_EQ(node.health().CalcReport().messages_in, 2u);
}

// A tiny model trained on copies of the scripted frame (a few seconds), then the
// node with the learned backend: detections with the frame's episode, step, size
// and backend, masks of the frame's size, no truth topic needed; a frame with no
// valid depth is an error in health and skipped, and the next one is served.
TEST(PerceptionNodeTest, LearnedBackendPublishesDetectionsWithoutTruth) {
  const ScriptedFrame frame;
  std::vector<LabelledFrame> frames;
  for (int k = 0; k < 4; ++k) {
    LabelledFrame f;
    f.dataset = "scripted";
    f.episode_id = "ep-" + std::to_string(k);
    f.scene_index = k;
    f.rgb = cv::Mat(kH, kW, CV_8UC3, cv::Scalar(90, 90, 90));
    f.depth = cv::Mat(kH, kW, CV_32FC1);
    f.ids = cv::Mat(kH, kW, CV_16UC1);
    for (int i = 0; i < kW * kH; ++i) {
      f.depth.ptr<float>()[i] = frame.depth[i];
      f.ids.ptr<uint16_t>()[i] = frame.ids[i];
      if (frame.ids[i] == 4) f.rgb.ptr<cv::Vec3b>()[i] = {200, 180, 40};
      if (frame.ids[i] == 6) f.rgb.ptr<cv::Vec3b>()[i] = {40, 60, 200};
    }
    f.objects = {{4, "key", 1.0}, {6, "notebook", 0.75}};
    frames.push_back(std::move(f));
  }
  PerceptionTrainOptions t;
  t.out = (std::filesystem::temp_directory_path() / "mqa_perception_node_tiny.pt").string();
  t.epochs = 2;
  t.batch = 4;
  t.base_channels = 4;
  t.val_fraction = 0;
  t.resume = false;
  t.log_every_batches = 0;
  std::ostringstream log;
  TrainPerception(frames, t, log);

  Bench bench;
  PerceptionNodeOptions o = Options("learned");
  o.model_path = t.out;
  PerceptionNode node(o);
  EXPECT_FALSE(node.detector().needs_truth());
  ASSERT_TRUE(bench.Connect(node));
  ScriptedFrame scripted;
  scripted.episode_id = "ep-learned";
  scripted.step = 3;
  bench.Publish(scripted.Observation());
  std::optional<mqa::msg::Detections> d = bench.WaitFor("ep-learned", 3);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->backend(), "learned");
  EXPECT_EQ(d->width(), static_cast<uint32_t>(kW));
  EXPECT_EQ(d->height(), static_cast<uint32_t>(kH));
  EXPECT_EQ(d->header().stamp().sec(), 1700000000);
  for (const mqa::msg::Detection& det : d->detections()) {
    EXPECT_TRUE(det.category() == "key" || det.category() == "notebook") << det.category();
    EXPECT_EQ(graph::DecodeRle(det.mask_runs(), kW, kH).data.size(), static_cast<size_t>(kW * kH));
  }
  // No valid depth at all: an error, skipped; the next frame is served.
  mqa::msg::Observation bad = scripted.Observation();
  bad.step(4);
  std::vector<float> nan_depth(kW * kH, std::numeric_limits<float>::quiet_NaN());
  dds::FillImage(kW, kH, "32FC1", nan_depth.data(), bad.depth());
  bench.Publish(bad);
  EXPECT_TRUE(WaitForErrors(node, 1));
  scripted.step = 5;
  bench.Publish(scripted.Observation());
  ASSERT_TRUE(bench.WaitFor("ep-learned", 5));
  for (const auto& r : bench.received()) EXPECT_NE(r.step(), 4u);
}

TEST(PerceptionNodeTest, LearnedBackendWithoutItsModelRefusesToStart) {
  PerceptionNodeOptions o = Options("learned");
  o.model_path = "/nonexistent/perception.pt";
  try {
    PerceptionNode node(o);
    FAIL() << "the node started without its model";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'/nonexistent/perception.pt' not found"));
  }
}

// The binary: configured `learned` with a missing model, it exits non-zero naming the file.
TEST(PerceptionNodeTest, BinaryExitsNonZeroNamingAMissingModel) {
  const char* bin = std::getenv("MQA_BIN_DIR");
  ASSERT_NE(bin, nullptr);
  const std::string config =
      (std::filesystem::temp_directory_path() / "mqa_perception_learned.yaml").string();
  std::ofstream(config) << "perception:\n  backend: learned\n  model: /nonexistent/model.pt\n";
  const std::string command = std::string(bin) + "/mqa-perception-node --domain-id " +
                              std::to_string(kDomain + 1) + " --config " + config + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  std::array<char, 256> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = pclose(pipe);
  std::remove(config.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  EXPECT_THAT(output, HasSubstr("/nonexistent/model.pt"));
}

TEST(PerceptionNodeTest, ConfigIsValidated) {
  // The shipped file loads, with the learned backend.
  const char* source = std::getenv("MQA_SOURCE_DIR");
  ASSERT_NE(source, nullptr);
  ConfigReader shipped = ConfigReader::LoadFile(std::string(source) + "/deploy/perception.yaml");
  const PerceptionNodeOptions o = PerceptionNodeOptions::Load(shipped, {});
  shipped.Finish();
  EXPECT_EQ(o.backend, "learned");
  EXPECT_EQ(o.model_path, std::string(source) + "/deploy/models/perception.pt");
  EXPECT_EQ(o.max_pending_frames, 4);
  // An unknown backend, a typo and an out-of-range value are named.
  auto error_of = [](const std::string& yaml) -> std::string {
    try {
      ConfigReader c = ConfigReader::Parse(yaml, "perception.yaml");
      PerceptionNodeOptions::Load(c, {});
      c.Finish();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_THAT(error_of("perception:\n  backend: mask-rcnn\n"), HasSubstr("perception.backend"));
  EXPECT_THAT(error_of("perception:\n  backnd: learned\n"), HasSubstr("perception.backnd"));
  EXPECT_THAT(error_of("perception:\n  max_pending_frames: 0\n"),
              HasSubstr("perception.max_pending_frames"));
  EXPECT_THAT(error_of("perception:\n  first_publish_wait_s: 2\n"),
              HasSubstr("perception.first_publish_wait_s"));  // removed: unknown key
  // Test-time views: 0 (the model's), 1, 2, 4 or 8; flip_average was replaced by them.
  EXPECT_EQ(o.symmetries, 0);
  EXPECT_THAT(error_of("perception:\n  symmetries: 3\n"), HasSubstr("perception.symmetries"));
  EXPECT_THAT(error_of("perception:\n  symmetries: 16\n"), HasSubstr("perception.symmetries"));
  EXPECT_THAT(error_of("perception:\n  flip_average: true\n"),
              HasSubstr("perception.flip_average"));
  EXPECT_EQ(error_of("perception:\n  symmetries: 4\n"), "");
}

// ---- conversions (no DDS) ----

TEST(PerceptionWireTest, FrameFromWireDropsRowPaddingAndKeepsTheStamp) {
  mqa::msg::Observation o = ScriptedFrame().Observation();
  // Pad every colour row by 4 bytes.
  mqa::msg::Observation padded = o;
  padded.color().step(kW * 3 + 4);
  padded.color().data().assign(static_cast<size_t>(kW * 3 + 4) * kH, 0);
  for (int v = 0; v < kH; ++v) {
    std::memcpy(padded.color().data().data() + v * (kW * 3 + 4),
                o.color().data().data() + v * kW * 3, kW * 3);
  }
  const RgbdFrame f = FrameFromWire(padded);
  EXPECT_EQ(f.rgb, o.color().data());
  EXPECT_EQ(f.depth.width, kW);
  EXPECT_EQ(f.depth.At(110, 92), 0.95f);
  EXPECT_EQ(f.stamp_ns, 1700000000LL * 1000000000LL);
  // An image whose data disagrees with its step is named.
  padded.depth().data().resize(10);
  EXPECT_THROW(FrameFromWire(padded), std::invalid_argument);
}

TEST(PerceptionWireTest, TruthFromWireNeedsSixteenBitIds) {
  mqa::msg::GroundTruth t = ScriptedFrame().Truth();
  const SimTruth truth = TruthFromWire(t);
  EXPECT_EQ(truth.ids[92 * kW + 110], 4);
  ASSERT_EQ(truth.objects.size(), 3u);
  EXPECT_EQ(truth.objects[1].category, "notebook");
  t.instances().encoding("mono8");
  try {
    TruthFromWire(t);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("ground_truth.instances.encoding: expected 16UC1"));
  }
}

}  // namespace
}  // namespace mqa::perception
