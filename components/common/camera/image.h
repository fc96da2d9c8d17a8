#pragma once
// A minimal owning image: width x height pixels of T, row-major, row 0 at the
// top of the picture (OpenCV/ROS layout). Pixel (u, v) is column u, row v.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mqa::sim {

template <typename T>
struct Image {
  int width = 0;
  int height = 0;
  std::vector<T> data;  // width * height, row-major

  Image() = default;
  Image(int w, int h, T fill = T{}) : width(w), height(h), data(std::size_t(w) * h, fill) {}

  // Keeps the allocation when the size does not change (no allocation per frame).
  void Resize(int w, int h) {
    width = w;
    height = h;
    data.resize(std::size_t(w) * h);
  }
  bool Contains(int u, int v) const { return u >= 0 && v >= 0 && u < width && v < height; }
  T& at(int u, int v) { return data[std::size_t(v) * width + u]; }
  const T& at(int u, int v) const { return data[std::size_t(v) * width + u]; }
};

// 8-bit sRGB-encoded colour pixel, as published on rt/camera/color/image_raw (rgb8).
struct Rgb8 {
  uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb8&, const Rgb8&) = default;
};
static_assert(sizeof(Rgb8) == 3);

using ColorImage = Image<Rgb8>;
// Metres along the optical axis (REP 118, 32FC1); NaN where nothing was hit.
using DepthImage = Image<float>;
// 0 = background (bin, table), else the object id.
using InstanceImage = Image<uint16_t>;

}  // namespace mqa::sim
