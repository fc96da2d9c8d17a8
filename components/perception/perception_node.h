#pragma once
// PerceptionNode: perception on DDS, a thin shell around a Detector backend.
//
// Subscribes  rt/mqa/observation (the settled RGB-D frame with episode and step),
//             rt/mqa/ground_truth/objects (ground-truth backend only: the truth
//             and instance ids of the same frame)
// Publishes   rt/mqa/detections: per frame, its episode and step, width/height,
//             the backend's name and the instances, masks run-length encoded
//             into mask_runs (components/common/scene_graph/mask_rle.h).
// Observation and truth are joined by (episode_id, step), in either order, in a
// small bounded buffer; the backend runs on a worker thread, never in a DDS
// callback. Both inputs are transient local, so a node started late gets the
// current frame and publishes its detections. A bad frame (wrong encoding or
// size, NaN/inf depth, empty, truth that does not fit) is counted as an error
// in health, logged to stderr and skipped.
//
// The backend is built in the constructor: a `learned` backend whose model file
// is missing throws there (naming the file), so main() exits non-zero.

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "components/common/config/config.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "components/common/node/component_main.h"
#include "components/common/node/node.h"
#include "components/common/node/work_queue.h"
#include "components/perception/core/detector.h"
#include "components/perception/core/frame_joiner.h"
#include "mqa/msg/DetectionsPubSubTypes.h"
#include "mqa/msg/GroundTruthPubSubTypes.h"
#include "mqa/msg/ObservationPubSubTypes.h"

namespace mqa::perception {

struct PerceptionNodeOptions {
  NodeOptions node;
  std::string backend = "ground-truth";  // a name of DetectorBackendNames()
  std::string model_path;                // learned backends: the weights file
  int max_pending_frames = 4;            // per input, waiting for its partner
  int threads = 1;                       // learned backends: torch threads
  int symmetries = 0;                    // learned: test-time views averaged (0: the model's)

  // deploy/perception.yaml: `dds:` and `perception:` (backend, model, threads,
  // symmetries, max_pending_frames). A relative `model` is under deploy/ (DeployPath).
  static PerceptionNodeOptions Load(ConfigReader& config, const ComponentArgs& args);
};

class PerceptionNode : public Node {
 public:
  // Throws std::runtime_error when the backend cannot start (e.g. a missing model).
  explicit PerceptionNode(PerceptionNodeOptions options);
  ~PerceptionNode() override;

  const Detector& detector() const { return *detector_; }
  // Readers matched on rt/mqa/detections (for tests and tools).
  int detections_subscribers() const { return detections_pub_.matched_subscribers(); }

 private:
  void OnObservation(const mqa::msg::Observation& observation);
  void OnTruth(const mqa::msg::GroundTruth& truth);
  void Post(std::optional<JoinedFrame> joined);
  void Process(const JoinedFrame& joined);
  void Fail(const std::string& what, const std::string& episode_id, int step);

  PerceptionNodeOptions options_;
  std::unique_ptr<Detector> detector_;
  dds::Publisher<mqa::msg::DetectionsPubSubType> detections_pub_;
  std::mutex mutex_;  // guards joiner_
  FrameJoiner joiner_;
  WorkQueue work_;
  std::unique_ptr<dds::Subscriber<mqa::msg::ObservationPubSubType>> observation_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::GroundTruthPubSubType>> truth_sub_;
};

// Wire <-> core (public for tests). FrameFromWire and TruthFromWire throw
// std::invalid_argument naming the field for images whose step, size and data
// disagree or whose encoding is unknown or big-endian; the detector judges the
// rest (encoding, size, depth values).
RgbdFrame FrameFromWire(const mqa::msg::Observation& wire);
SimTruth TruthFromWire(const mqa::msg::GroundTruth& wire);
mqa::msg::Detections ToWire(const graph::FrameDetections& core, std::string_view backend);

}  // namespace mqa::perception
