#pragma once
// The detector interface of perception: one RGB-D frame in, instances out.
// Pure C++ (no DDS); the node (components/perception/perception_node.h) converts
// the wire types to these and back.
//
// Input: an RgbdFrame (rgb8 + 32FC1 depth in metres along the optical axis, NaN
// where nothing was hit, REP 118) of the size the detector supports (224 x 224
// for ours), and, for backends that need it (needs_truth()), the simulator's
// truth of the same frame. Detect() validates the input and throws
// std::invalid_argument naming the field (size, encoding, inf or non-positive
// depth, an empty frame) before the backend sees it.
// Output: graph::FrameDetections (category, score, bbox, mask, visible-fraction
// estimate and p_W per instance), tied to the frame's episode and step.
//
// Plugging in another model (e.g. a Mask-RCNN-class segmenter for a real camera):
//   1. implement Detector (backend(), input_size(), DoDetect(); needs_truth()
//      stays false), in its own header/source pair and library under core/;
//      keep the ML framework's headers out of detector.h and out of the node;
//   2. add its name and factory to the table in backend_registry.cc (or call
//      RegisterDetectorBackend() before MakeDetector());
//   3. select it with `perception.backend: <name>` in deploy/perception.yaml;
//      its weights come from `perception.model`. A camera of another size needs
//      a detector whose input_size() says so (or a resize in front of it).
// The node, the wire format and the consumers do not change.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "components/common/scene_graph/detection.h"

namespace mqa::perception {

struct ImageSize {
  int width = 0;
  int height = 0;
  bool operator==(const ImageSize&) const = default;
};

// One RGB-D frame. Rows are packed (no padding), row 0 at the top.
struct RgbdFrame {
  std::string episode_id;
  int step = 0;
  int64_t stamp_ns = 0;  // sensor time (ns since the epoch), carried to the detections
  std::string frame_id;  // the camera's optical frame
  std::string color_encoding = "rgb8";
  int color_width = 0;
  int color_height = 0;
  std::vector<uint8_t> rgb;  // color_width * color_height * 3 bytes
  std::string depth_encoding = "32FC1";
  graph::DepthMap depth;  // metres along the optical axis; NaN = no hit
};

// What the simulator knows about one object of the frame (ground-truth backend).
struct ObjectTruthIn {
  int id = 0;  // its value in the instance-id image
  std::string category;
  double visible_fraction = 0;  // visible pixels / pixels when rendered alone
};

// The simulator's truth of one frame: the instance-id image (0 = background)
// and the objects. Real cameras have none.
struct SimTruth {
  std::string episode_id;
  int step = 0;
  int width = 0;
  int height = 0;
  std::vector<uint16_t> ids;  // width * height, row-major
  std::vector<ObjectTruthIn> objects;
};

class Detector {
 public:
  virtual ~Detector() = default;

  // The registry name ("ground-truth", "learned", ...), also sent on the wire.
  virtual std::string_view backend() const = 0;
  // The only frame size this detector takes.
  virtual ImageSize input_size() const = 0;
  // True when Detect() needs the simulator's truth of the frame.
  virtual bool needs_truth() const { return false; }

  // Validates `frame` (ValidateFrame) and, when needs_truth(), that `truth` is
  // given, then runs the backend. Throws std::invalid_argument naming the field.
  graph::FrameDetections Detect(const RgbdFrame& frame, const SimTruth* truth = nullptr);

 protected:
  // Called with a validated frame (and truth when needs_truth()).
  virtual graph::FrameDetections DoDetect(const RgbdFrame& frame, const SimTruth* truth) = 0;
};

// Throws std::invalid_argument naming the field when the frame is empty, not
// rgb8 + 32FC1, not of `size`, has inconsistent buffers, a depth that is inf or
// not positive, or no finite depth at all. NaN depth (no hit) is accepted.
void ValidateFrame(const RgbdFrame& frame, ImageSize size);

}  // namespace mqa::perception
