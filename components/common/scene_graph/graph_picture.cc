#include "components/common/scene_graph/graph_picture.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>

namespace mqa::graph {
namespace {

const cv::Scalar kNow(40, 40, 230);        // red
const cv::Scalar kEarlier(0, 150, 255);    // orange
const cv::Scalar kInferred(200, 60, 200);  // magenta
const cv::Scalar kNearby(140, 140, 140);   // grey
const cv::Scalar kPush(0, 215, 255);       // yellow
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kWhite(255, 255, 255);

cv::Point2d Centre(const Node& n, double s) { return {n.bbox.CentreX() * s, n.bbox.CentreY() * s}; }

void DashedLine(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& c, int thickness,
                double dash, double gap) {
  const cv::Point2d d = b - a;
  const double len = std::hypot(d.x, d.y);
  if (len < 1e-9) return;
  const cv::Point2d u = d / len;
  for (double t = 0; t < len; t += dash + gap) {
    const double e = std::min(len, t + dash);
    cv::line(img, a + u * t, a + u * e, c, thickness, cv::LINE_AA);
  }
}

// A line (dashed or not) with an arrowhead at b; the head stops short of b by `inset`.
void Arrow(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& c, int thickness,
           bool dashed, double head) {
  const cv::Point2d d = b - a;
  const double len = std::hypot(d.x, d.y);
  if (len < 1e-9) return;
  const cv::Point2d u = d / len, n(-u.y, u.x);
  const cv::Point2d base = b - u * head;
  if (dashed) {
    DashedLine(img, a, base, c, thickness, 8, 6);
  } else {
    cv::line(img, a, base, c, thickness, cv::LINE_AA);
  }
  const std::vector<cv::Point> tri = {
      cv::Point(cvRound(b.x), cvRound(b.y)),
      cv::Point(cvRound((base + n * head * 0.45).x), cvRound((base + n * head * 0.45).y)),
      cv::Point(cvRound((base - n * head * 0.45).x), cvRound((base - n * head * 0.45).y))};
  cv::fillConvexPoly(img, tri, c, cv::LINE_AA);
}

void DashedRect(cv::Mat& img, cv::Point2d p0, cv::Point2d p1, const cv::Scalar& c, int t) {
  DashedLine(img, p0, {p1.x, p0.y}, c, t, 6, 5);
  DashedLine(img, {p1.x, p0.y}, p1, c, t, 6, 5);
  DashedLine(img, p1, {p0.x, p1.y}, c, t, 6, 5);
  DashedLine(img, {p0.x, p1.y}, p0, c, t, 6, 5);
}

// Text on a filled box, clamped inside the image; returns the box drawn.
cv::Rect Label(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& bg,
               double font_scale) {
  int baseline = 0;
  const cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font_scale, 1, &baseline);
  cv::Rect r(at.x, at.y - sz.height - 4, sz.width + 4, sz.height + baseline + 4);
  r.x = std::clamp(r.x, 0, std::max(0, img.cols - r.width));
  r.y = std::clamp(r.y, 0, std::max(0, img.rows - r.height));
  cv::rectangle(img, r, bg, cv::FILLED);
  const double lum = 0.114 * bg[0] + 0.587 * bg[1] + 0.299 * bg[2];
  cv::putText(img, text, {r.x + 2, r.y + sz.height + 2}, cv::FONT_HERSHEY_SIMPLEX, font_scale,
              lum > 140 ? kBlack : kWhite, 1, cv::LINE_AA);
  return r;
}

}  // namespace

cv::Scalar NodeColour(int id) {
  // A fixed palette of well-separated hues (BGR), repeated.
  static const cv::Scalar kPalette[] = {
      {180, 119, 31},  {14, 127, 255},  {44, 160, 44},   {40, 39, 214},   {189, 103, 148},
      {75, 86, 140},   {194, 119, 227}, {34, 189, 188},  {207, 190, 23},  {232, 199, 174},
      {120, 187, 255}, {138, 223, 152}, {150, 152, 255}, {213, 176, 197}, {148, 156, 196}};
  constexpr int n = sizeof(kPalette) / sizeof(kPalette[0]);
  return kPalette[((id % n) + n) % n];
}

cv::Mat DrawGraphPicture(const SceneGraph& graph, const cv::Mat& bgr,
                         const PictureOptions& options) {
  if (options.scale < 1 || options.scale > 8) {
    throw std::invalid_argument("scale: expected 1..8, got " + std::to_string(options.scale));
  }
  cv::Mat img;
  if (bgr.empty()) {
    if (options.width <= 0 || options.height <= 0) {
      throw std::invalid_argument("width/height: the blank canvas must not be empty");
    }
    img = cv::Mat(options.height * options.scale, options.width * options.scale, CV_8UC3,
                  kPictureBackground);
  } else {
    if (bgr.type() != CV_8UC3) {
      throw std::invalid_argument("rgb: expected an 8-bit 3-channel frame");
    }
    cv::resize(bgr, img, {}, options.scale, options.scale, cv::INTER_NEAREST);
  }
  if (options.push) {
    const PicturePush& p = *options.push;
    if (p.grid_x < 0 || p.grid_x > 27 || p.grid_y < 0 || p.grid_y > 27) {
      throw std::invalid_argument("push: grid cell outside 0..27");
    }
    if (p.direction < 0 || p.direction > 7) {
      throw std::invalid_argument("push: direction outside 0..7");
    }
    if (!(p.length_px > 0)) throw std::invalid_argument("push: length_px must be > 0");
  }
  const double s = options.scale;
  const double font = 0.35 + 0.05 * s;
  const int thick = std::max(1, options.scale / 2 + 1);

  std::map<int, const Node*> nodes;
  for (const Node& n : graph.nodes) {
    if (n.visible_now || options.show_hidden) nodes[n.id] = &n;
  }

  // Nearby: thin grey lines at half opacity, under everything.
  {
    cv::Mat overlay = img.clone();
    for (const Edge& e : graph.edges) {
      if (e.relation != Relation::kNearby) continue;
      auto a = nodes.find(e.src), b = nodes.find(e.dst);
      if (a == nodes.end() || b == nodes.end()) continue;
      cv::line(overlay, Centre(*a->second, s), Centre(*b->second, s), kNearby, 1, cv::LINE_AA);
    }
    cv::addWeighted(overlay, 0.5, img, 0.5, 0, img);
  }

  // Boxes.
  for (const auto& [id, n] : nodes) {
    const cv::Point2d p0(n->bbox.x * s, n->bbox.y * s);
    const cv::Point2d p1((n->bbox.x + n->bbox.w) * s - 1, (n->bbox.y + n->bbox.h) * s - 1);
    const cv::Scalar c = NodeColour(id);
    if (n->visible_now) {
      cv::rectangle(img, p0, p1, kBlack, thick + 2, cv::LINE_AA);
      cv::rectangle(img, p0, p1, c, thick, cv::LINE_AA);
    } else {
      DashedRect(img, p0, p1, c, thick);
    }
  }

  // Above -> below: one arrow per (upper, lower, source), upper's centre to lower's.
  std::set<std::tuple<int, int, EdgeSource>> stacked;
  for (const Edge& e : graph.edges) {
    if (e.relation == Relation::kAbove) stacked.insert({e.src, e.dst, e.source});
    if (e.relation == Relation::kBelow) stacked.insert({e.dst, e.src, e.source});
  }
  for (const auto& [up, low, source] : stacked) {
    auto a = nodes.find(up), b = nodes.find(low);
    if (a == nodes.end() || b == nodes.end()) continue;
    const cv::Scalar c = source == EdgeSource::kObservedNow ? kNow
                         : source == EdgeSource::kInferred  ? kInferred
                                                            : kEarlier;
    const cv::Point2d pa = Centre(*a->second, s), pb = Centre(*b->second, s);
    const bool dashed = source != EdgeSource::kObservedNow;
    Arrow(img, pa, pb, kBlack, thick + 2, dashed, 4 * s + 2);
    Arrow(img, pa, pb, c, thick, dashed, 4 * s);
    cv::circle(img, pa, static_cast<int>(1.5 * s), c, cv::FILLED, cv::LINE_AA);
  }

  if (options.push) {
    const PicturePush& p = *options.push;
    const double a = p.direction * M_PI / 4;
    const cv::Point2d start((8 * p.grid_x + 4) * s, (8 * p.grid_y + 4) * s);
    const cv::Point2d end = start + cv::Point2d(std::cos(a), std::sin(a)) * (p.length_px * s);
    Arrow(img, start, end, kBlack, thick + 4, false, 6 * s + 3);
    Arrow(img, start, end, kPush, thick + 2, false, 6 * s);
    cv::circle(img, start, static_cast<int>(2 * s), kBlack, cv::FILLED, cv::LINE_AA);
    cv::circle(img, start, static_cast<int>(1.5 * s), kPush, cv::FILLED, cv::LINE_AA);
  }

  // Labels on top, at each box's top-left corner.
  for (const auto& [id, n] : nodes) {
    std::string text = std::to_string(id) + ": " + n->category;
    if (!n->visible_now) text += " (hidden)";
    Label(img, text, {cvRound(n->bbox.x * s), cvRound(n->bbox.y * s)}, NodeColour(id), font);
  }

  // Title and legend.
  Label(img, graph.episode_id + "  step " + std::to_string(graph.step), {2, 20},
        cv::Scalar(60, 60, 60), font);
  const int lh = static_cast<int>(font * 30) + 6;
  const int y = img.rows - 2;
  cv::Rect r = Label(img, "red: above -> below (now)", {2, y - lh}, kNow, font);
  if (options.push) Label(img, "yellow: push", {r.x + r.width + 4, y - lh}, kPush, font);
  r = Label(img, "dashed: earlier", {2, y}, kEarlier, font);
  r = Label(img, "dashed: inferred", {r.x + r.width + 4, y}, kInferred, font);
  Label(img, "grey: nearby", {r.x + r.width + 4, y}, kNearby, font);
  return img;
}

}  // namespace mqa::graph
