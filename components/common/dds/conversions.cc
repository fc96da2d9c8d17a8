#include "components/common/dds/conversions.h"

#include <cstring>
#include <stdexcept>

namespace mqa::dds {

builtin_interfaces::msg::Time ToWireTime(std::chrono::system_clock::time_point t) {
  const int64_t ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  builtin_interfaces::msg::Time out;
  out.sec(static_cast<int32_t>(ns / 1000000000));
  out.nanosec(static_cast<uint32_t>(ns % 1000000000));
  return out;
}

builtin_interfaces::msg::Time WireNow() { return ToWireTime(std::chrono::system_clock::now()); }

int64_t ToNanoseconds(const builtin_interfaces::msg::Time& t) {
  return static_cast<int64_t>(t.sec()) * 1000000000 + t.nanosec();
}

int BytesPerPixel(const std::string& encoding) {
  if (encoding == "rgb8" || encoding == "bgr8") return 3;
  if (encoding == "mono8" || encoding == "8UC1") return 1;
  if (encoding == "mono16" || encoding == "16UC1") return 2;
  if (encoding == "32FC1") return 4;
  throw std::invalid_argument("image encoding: unsupported '" + encoding + "'");
}

void FillImage(uint32_t width, uint32_t height, const std::string& encoding, const void* pixels,
               sensor_msgs::msg::Image& image) {
  const uint32_t step = width * static_cast<uint32_t>(BytesPerPixel(encoding));
  image.width(width);
  image.height(height);
  image.encoding(encoding);
  image.is_bigendian(0);
  image.step(step);
  image.data().resize(static_cast<size_t>(step) * height);
  if (pixels != nullptr) std::memcpy(image.data().data(), pixels, image.data().size());
}

void ValidateImage(const sensor_msgs::msg::Image& image) {
  const int bpp = BytesPerPixel(image.encoding());
  if (image.step() < image.width() * static_cast<uint32_t>(bpp)) {
    throw std::invalid_argument("image: step " + std::to_string(image.step()) +
                                " is less than width * bytes per pixel");
  }
  if (image.data().size() != static_cast<size_t>(image.step()) * image.height()) {
    throw std::invalid_argument("image: data has " + std::to_string(image.data().size()) +
                                " bytes, expected step * height = " +
                                std::to_string(static_cast<size_t>(image.step()) * image.height()));
  }
}

}  // namespace mqa::dds
