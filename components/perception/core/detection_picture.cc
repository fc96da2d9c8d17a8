#include "components/perception/core/detection_picture.h"

#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace mqa::perception {

cv::Mat DrawDetections(const cv::Mat& rgb, const std::vector<graph::Detection>& detections,
                       int scale) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::Mat out;
  cv::resize(bgr, out, {}, scale, scale, cv::INTER_NEAREST);
  for (size_t k = 0; k < detections.size(); ++k) {
    const graph::Detection& d = detections[k];
    // A colour per detection from the golden-angle hue sequence.
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar((k * 47) % 180, 220, 255)), c;
    cv::cvtColor(hsv, c, cv::COLOR_HSV2BGR);
    const cv::Vec3b colour = c.at<cv::Vec3b>(0, 0);
    if (d.mask.width == rgb.cols && d.mask.height == rgb.rows) {
      cv::Mat mask(rgb.rows, rgb.cols, CV_8UC1, const_cast<uint8_t*>(d.mask.data.data()));
      cv::Mat big;
      cv::resize(mask, big, out.size(), 0, 0, cv::INTER_NEAREST);
      for (int v = 0; v < out.rows; ++v) {
        for (int u = 0; u < out.cols; ++u) {
          if (!big.at<uint8_t>(v, u)) continue;
          cv::Vec3b& p = out.at<cv::Vec3b>(v, u);
          for (int i = 0; i < 3; ++i) p[i] = static_cast<uint8_t>((p[i] + colour[i]) / 2);
        }
      }
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(big * 255, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      cv::drawContours(out, contours, -1, cv::Scalar(colour[0], colour[1], colour[2]), 1);
    }
    const cv::Rect box(static_cast<int>(d.bbox.x * scale), static_cast<int>(d.bbox.y * scale),
                       static_cast<int>(d.bbox.w * scale), static_cast<int>(d.bbox.h * scale));
    cv::rectangle(out, box, cv::Scalar(colour[0], colour[1], colour[2]), 1);
    char label[96];
    std::snprintf(label, sizeof(label), "%d %s %.2f", d.id, d.category.c_str(), d.score);
    const cv::Point at(box.x + 1, std::max(10, box.y - 2));
    cv::putText(out, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 2,
                cv::LINE_AA);
    cv::putText(out, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
  }
  return out;
}

}  // namespace mqa::perception
