#include "components/perception/core/detector.h"

#include <cmath>
#include <stdexcept>

namespace mqa::perception {

namespace {
std::string SizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }
std::string PixelText(int u, int v) {
  return "(" + std::to_string(u) + ", " + std::to_string(v) + ")";
}
}  // namespace

void ValidateFrame(const RgbdFrame& frame, ImageSize size) {
  // Encodings first: a wrong encoding explains a wrong byte count.
  if (frame.color_encoding != "rgb8") {
    throw std::invalid_argument("frame.color.encoding: expected rgb8, got '" +
                                frame.color_encoding + "'");
  }
  if (frame.depth_encoding != "32FC1") {
    throw std::invalid_argument("frame.depth.encoding: expected 32FC1 (metres), got '" +
                                frame.depth_encoding + "'");
  }
  // Sizes: not empty, the detector's, colour and depth alike.
  if (frame.color_width <= 0 || frame.color_height <= 0) {
    throw std::invalid_argument("frame.color: empty frame (" +
                                SizeText(frame.color_width, frame.color_height) + ")");
  }
  if (frame.color_width != size.width || frame.color_height != size.height) {
    throw std::invalid_argument(
        "frame.color: size " + SizeText(frame.color_width, frame.color_height) +
        " is not supported; this detector takes " + SizeText(size.width, size.height));
  }
  if (frame.depth.width != frame.color_width || frame.depth.height != frame.color_height) {
    throw std::invalid_argument(
        "frame.depth: size " + SizeText(frame.depth.width, frame.depth.height) +
        " differs from the colour image's " + SizeText(frame.color_width, frame.color_height));
  }
  const size_t pixels = static_cast<size_t>(size.width) * size.height;
  if (frame.rgb.size() != pixels * 3) {
    throw std::invalid_argument("frame.color: " + std::to_string(frame.rgb.size()) +
                                " bytes, expected " + std::to_string(pixels * 3) + " for " +
                                SizeText(size.width, size.height) + " rgb8");
  }
  if (frame.depth.data.size() != pixels) {
    throw std::invalid_argument("frame.depth: " + std::to_string(frame.depth.data.size()) +
                                " values, expected " + std::to_string(pixels));
  }
  // Depth values: NaN means no hit; inf or <= 0 is a broken sensor value.
  size_t hits = 0;
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const float z = frame.depth.At(u, v);
      if (std::isnan(z)) continue;
      if (std::isinf(z)) {
        throw std::invalid_argument("frame.depth: inf at pixel " + PixelText(u, v) +
                                    " (only NaN marks no hit)");
      }
      if (z <= 0.0f) {
        throw std::invalid_argument("frame.depth: non-positive depth " + std::to_string(z) +
                                    " m at pixel " + PixelText(u, v));
      }
      ++hits;
    }
  }
  if (hits == 0) throw std::invalid_argument("frame.depth: empty frame (no pixel hit anything)");
}

graph::FrameDetections Detector::Detect(const RgbdFrame& frame, const SimTruth* truth) {
  ValidateFrame(frame, input_size());
  if (needs_truth() && truth == nullptr) {
    throw std::invalid_argument("truth: the " + std::string(backend()) +
                                " backend needs the simulator's truth of the frame");
  }
  return DoDetect(frame, truth);
}

}  // namespace mqa::perception
