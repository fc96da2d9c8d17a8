#pragma once
// Small helpers shared by every node for wire types that have no core twin:
// stamps and images. Core <-> wire conversion of a component's own types lives
// in that component's node.

#include <chrono>
#include <cstdint>
#include <string>

#include "builtin_interfaces/msg/Time.h"
#include "sensor_msgs/msg/Image.h"

namespace mqa::dds {

builtin_interfaces::msg::Time ToWireTime(std::chrono::system_clock::time_point t);
builtin_interfaces::msg::Time WireNow();
int64_t ToNanoseconds(const builtin_interfaces::msg::Time& t);

// Bytes per pixel of a sensor_msgs encoding we use (rgb8, bgr8, mono8, mono16,
// 16UC1, 32FC1); throws std::invalid_argument for any other.
int BytesPerPixel(const std::string& encoding);

// Fills header-less fields of a sensor_msgs/Image (step from encoding).
void FillImage(uint32_t width, uint32_t height, const std::string& encoding, const void* pixels,
               sensor_msgs::msg::Image& image);

// Throws std::invalid_argument when sizes, step and encoding do not agree.
void ValidateImage(const sensor_msgs::msg::Image& image);

}  // namespace mqa::dds
