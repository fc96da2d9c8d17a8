#include "components/perception/perception_node.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "components/common/config/deploy_path.h"
#include "components/common/dds/conversions.h"
#include "components/common/log/log.h"
#include "components/common/scene_graph/mask_rle.h"
#include "components/perception/backends/backend_registry.h"
#include "components/perception/learned/segmenter.h"

namespace mqa::perception {

// ---- options -------------------------------------------------------------------

PerceptionNodeOptions PerceptionNodeOptions::Load(ConfigReader& config, const ComponentArgs& args) {
  PerceptionNodeOptions o;
  o.node = NodeOptions::LoadComponent(config, args.domain_id, "perception");
  ConfigReader p = config.Child("perception");
  o.backend = p.GetChoice("backend", DetectorBackendNames(), o.backend);
  const std::string model = p.GetString("model", "models/perception.pt");
  o.model_path = model.empty() || model.front() == '/' ? model : DeployPath(model);
  o.max_pending_frames =
      static_cast<int>(p.GetInt("max_pending_frames", o.max_pending_frames, 1, 64));
  o.threads = static_cast<int>(p.GetInt("threads", o.threads, 1, 64));
  o.symmetries = static_cast<int>(p.GetInt("symmetries", o.symmetries, 0, 8));
  if (o.symmetries != 0 && !IsSegmenterSymmetryCount(o.symmetries)) {
    p.Fail("symmetries",
           "expected 0 (the model's), 1, 2, 4 or 8, got " + std::to_string(o.symmetries));
  }
  p.Finish();
  return o;
}

// ---- conversions -------------------------------------------------------------------

namespace {

// The packed rows of a validated image (its step may carry padding).
std::vector<uint8_t> PackedRows(const sensor_msgs::msg::Image& image, const std::string& field) {
  try {
    dds::ValidateImage(image);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(field + ": " + e.what());
  }
  if (image.is_bigendian() != 0) {
    throw std::invalid_argument(field + ": big-endian pixel data is not supported");
  }
  const size_t row = static_cast<size_t>(image.width()) * dds::BytesPerPixel(image.encoding());
  std::vector<uint8_t> out(row * image.height());
  for (uint32_t v = 0; v < image.height(); ++v) {
    std::memcpy(out.data() + v * row, image.data().data() + static_cast<size_t>(v) * image.step(),
                row);
  }
  return out;
}

}  // namespace

RgbdFrame FrameFromWire(const mqa::msg::Observation& w) {
  RgbdFrame f;
  f.episode_id = w.episode_id();
  f.step = static_cast<int>(w.step());
  f.stamp_ns = dds::ToNanoseconds(w.header().stamp());
  f.frame_id = w.header().frame_id();
  // Colour: the bytes as sent; the detector checks encoding and size.
  f.color_encoding = w.color().encoding();
  f.color_width = static_cast<int>(w.color().width());
  f.color_height = static_cast<int>(w.color().height());
  f.rgb = PackedRows(w.color(), "observation.color");
  // Depth: floats only when 32FC1 (anything else is refused by its encoding).
  const std::vector<uint8_t> depth = PackedRows(w.depth(), "observation.depth");
  f.depth_encoding = w.depth().encoding();
  f.depth.width = static_cast<int>(w.depth().width());
  f.depth.height = static_cast<int>(w.depth().height());
  if (f.depth_encoding == "32FC1") {
    f.depth.data.resize(depth.size() / sizeof(float));
    std::memcpy(f.depth.data.data(), depth.data(), depth.size());
  }
  return f;
}

SimTruth TruthFromWire(const mqa::msg::GroundTruth& w) {
  SimTruth t;
  t.episode_id = w.episode_id();
  t.step = static_cast<int>(w.step());
  // The instance ids: 16-bit, as the sim renders them.
  const sensor_msgs::msg::Image& ids = w.instances();
  if (ids.encoding() != "16UC1" && ids.encoding() != "mono16") {
    throw std::invalid_argument("ground_truth.instances.encoding: expected 16UC1, got '" +
                                ids.encoding() + "'");
  }
  const std::vector<uint8_t> bytes = PackedRows(ids, "ground_truth.instances");
  t.width = static_cast<int>(ids.width());
  t.height = static_cast<int>(ids.height());
  t.ids.resize(bytes.size() / sizeof(uint16_t));
  std::memcpy(t.ids.data(), bytes.data(), bytes.size());
  for (const mqa::msg::ObjectTruth& o : w.objects()) {
    t.objects.push_back({o.id(), o.category(), o.visible_fraction()});
  }
  return t;
}

mqa::msg::Detections ToWire(const graph::FrameDetections& c, std::string_view backend) {
  mqa::msg::Detections w;
  w.episode_id(c.episode_id);
  w.step(static_cast<uint32_t>(c.step));
  w.width(static_cast<uint32_t>(c.width));
  w.height(static_cast<uint32_t>(c.height));
  w.backend(std::string(backend));
  for (const graph::Detection& d : c.detections) {
    mqa::msg::Detection out;
    out.id(d.id);
    out.category(d.category);
    out.score(static_cast<float>(d.score));
    out.bbox().x(static_cast<float>(d.bbox.x));
    out.bbox().y(static_cast<float>(d.bbox.y));
    out.bbox().width(static_cast<float>(d.bbox.w));
    out.bbox().height(static_cast<float>(d.bbox.h));
    out.visible_fraction(static_cast<float>(d.visible_fraction));
    out.mask_runs(graph::EncodeRle(d.mask));
    out.p_WO().x(d.p_W.x);
    out.p_WO().y(d.p_W.y);
    out.p_WO().z(d.p_W.z);
    w.detections().push_back(std::move(out));
  }
  return w;
}

// ---- node -----------------------------------------------------------------------

PerceptionNode::PerceptionNode(PerceptionNodeOptions options)
    : Node(options.node),
      options_(std::move(options)),
      detector_(MakeDetector(options_.backend,
                             {options_.model_path, options_.threads, options_.symmetries})),
      detections_pub_(participant(), dds::topics::kDetections),
      joiner_(static_cast<size_t>(options_.max_pending_frames), detector_->needs_truth()) {
  // Subscriptions last: their transient-local history may arrive at once.
  observation_sub_ = std::make_unique<dds::Subscriber<mqa::msg::ObservationPubSubType>>(
      participant(), dds::topics::kObservation,
      [this](const mqa::msg::Observation& o, const dds::ReceiveInfo&) { OnObservation(o); });
  if (detector_->needs_truth()) {
    truth_sub_ = std::make_unique<dds::Subscriber<mqa::msg::GroundTruthPubSubType>>(
        participant(), dds::topics::kGroundTruthObjects,
        [this](const mqa::msg::GroundTruth& t, const dds::ReceiveInfo&) { OnTruth(t); });
  }
  health().SetState(HealthState::kOk, "backend " + std::string(detector_->backend()));
}

PerceptionNode::~PerceptionNode() {
  truth_sub_.reset();
  observation_sub_.reset();
  work_.Stop();
  StopHealth();
}

// DDS callbacks: convert and join only (cheap); nothing escapes.
void PerceptionNode::OnObservation(const mqa::msg::Observation& o) {
  health().CountIn();
  try {
    RgbdFrame frame = FrameFromWire(o);
    std::lock_guard<std::mutex> lock(mutex_);
    Post(joiner_.AddFrame(std::move(frame)));
  } catch (const std::exception& e) {
    Fail(e.what(), o.episode_id(), static_cast<int>(o.step()));
  }
}

void PerceptionNode::OnTruth(const mqa::msg::GroundTruth& t) {
  health().CountIn();
  try {
    SimTruth truth = TruthFromWire(t);
    std::lock_guard<std::mutex> lock(mutex_);
    Post(joiner_.AddTruth(std::move(truth)));
  } catch (const std::exception& e) {
    Fail(e.what(), t.episode_id(), static_cast<int>(t.step()));
  }
}

void PerceptionNode::Post(std::optional<JoinedFrame> joined) {
  if (!joined) return;
  auto job = std::make_shared<JoinedFrame>(std::move(*joined));
  work_.Post([this, job] { Process(*job); });
}

// Worker thread: run the backend, publish; a bad frame is counted and skipped.
void PerceptionNode::Process(const JoinedFrame& joined) {
  try {
    const graph::FrameDetections detections =
        detector_->Detect(joined.frame, joined.truth ? &*joined.truth : nullptr);
    mqa::msg::Detections wire = ToWire(detections, detector_->backend());
    wire.header().stamp().sec(static_cast<int32_t>(joined.frame.stamp_ns / 1000000000));
    wire.header().stamp().nanosec(static_cast<uint32_t>(joined.frame.stamp_ns % 1000000000));
    wire.header().frame_id(joined.frame.frame_id);
    // Latest-state QoS: a reader that matches later still gets these detections.
    detections_pub_.Publish(wire);
    health().CountOut();
  } catch (const std::exception& e) {
    Fail(e.what(), joined.frame.episode_id, joined.frame.step);
  }
}

void PerceptionNode::Fail(const std::string& what, const std::string& episode_id, int step) {
  const std::string message =
      "frame (episode '" + episode_id + "', step " + std::to_string(step) + ") skipped: " + what;
  Log().warn("{}", message);
  health().CountError(message);
}

}  // namespace mqa::perception
