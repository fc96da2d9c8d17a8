#include "components/common/dds/scene_graph_wire.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "components/common/scene_graph/mask_rle.h"

namespace mqa::dds {
namespace {

static_assert(mqa::msg::RELATION_ABOVE == static_cast<int>(graph::Relation::kAbove));
static_assert(mqa::msg::RELATION_BELOW == static_cast<int>(graph::Relation::kBelow));
static_assert(mqa::msg::RELATION_NEARBY == static_cast<int>(graph::Relation::kNearby));
static_assert(mqa::msg::EDGE_OBSERVED_NOW == static_cast<int>(graph::EdgeSource::kObservedNow));
static_assert(mqa::msg::EDGE_OBSERVED_EARLIER ==
              static_cast<int>(graph::EdgeSource::kObservedEarlier));
static_assert(mqa::msg::EDGE_INFERRED == static_cast<int>(graph::EdgeSource::kInferred));

graph::BoxPx FromWire(const mqa::msg::BoundingBox2D& b) {
  return {b.x(), b.y(), b.width(), b.height()};
}

mqa::msg::BoundingBox2D ToWire(const graph::BoxPx& b) {
  mqa::msg::BoundingBox2D w;
  w.x(static_cast<float>(b.x));
  w.y(static_cast<float>(b.y));
  w.width(static_cast<float>(b.w));
  w.height(static_cast<float>(b.h));
  return w;
}

mqa::msg::Point3 ToWire(const graph::Vec3& p) {
  mqa::msg::Point3 w;
  w.x(p.x);
  w.y(p.y);
  w.z(p.z);
  return w;
}

graph::Relation RelationFromWire(uint8_t r) {
  if (r > mqa::msg::RELATION_NEARBY) {
    throw std::invalid_argument("scene graph: unknown relation " + std::to_string(r));
  }
  return static_cast<graph::Relation>(r);
}

}  // namespace

graph::SceneGraph FromWire(const mqa::msg::SceneGraph& w) {
  graph::SceneGraph g;
  g.episode_id = w.episode_id();
  g.step = static_cast<int>(w.step());
  for (const auto& n : w.nodes()) {
    graph::Node c;
    c.id = n.id();
    c.category = n.category();
    c.score = n.score();
    c.bbox = FromWire(n.bbox());
    c.mask_area_px = static_cast<int>(n.mask_area_px());
    c.visible_fraction = n.visible_fraction();
    c.max_visible_fraction = n.max_visible_fraction();
    c.p_W = {n.p_WO().x(), n.p_WO().y(), n.p_WO().z()};
    c.first_step = static_cast<int>(n.first_step());
    c.last_step = static_cast<int>(n.last_step());
    c.seen = n.seen();
    c.visible_now = n.visible_now();
    for (const auto& p : n.placements()) {
      c.placements.push_back({static_cast<int>(p.step()),
                              FromWire(p.bbox()),
                              {p.p_WO().x(), p.p_WO().y(), p.p_WO().z()}});
    }
    g.nodes.push_back(std::move(c));
  }
  for (const auto& e : w.edges()) {
    if (e.source() > mqa::msg::EDGE_INFERRED) {
      throw std::invalid_argument("scene graph: unknown edge source " + std::to_string(e.source()));
    }
    g.edges.push_back({e.src(), e.dst(), RelationFromWire(e.relation()), static_cast<int>(e.step()),
                       static_cast<graph::EdgeSource>(e.source())});
  }
  return g;
}

mqa::msg::SceneGraph ToWire(const graph::SceneGraph& g) {
  mqa::msg::SceneGraph w;
  w.episode_id(g.episode_id);
  w.step(static_cast<uint32_t>(g.step));
  for (const auto& c : g.nodes) {
    mqa::msg::SceneNode n;
    n.id(c.id);
    n.category(c.category);
    n.score(static_cast<float>(c.score));
    n.bbox(ToWire(c.bbox));
    n.visible_fraction(static_cast<float>(c.visible_fraction));
    n.max_visible_fraction(static_cast<float>(c.max_visible_fraction));
    n.p_WO(ToWire(c.p_W));
    n.mask_area_px(static_cast<uint32_t>(c.mask_area_px));
    n.first_step(static_cast<uint32_t>(c.first_step));
    n.last_step(static_cast<uint32_t>(c.last_step));
    n.seen(c.seen);
    n.visible_now(c.visible_now);
    for (const auto& p : c.placements) {
      mqa::msg::ScenePlacement wp;
      wp.step(static_cast<uint32_t>(p.step));
      wp.bbox(ToWire(p.bbox));
      wp.p_WO(ToWire(p.p_W));
      n.placements().push_back(wp);
    }
    w.nodes().push_back(std::move(n));
  }
  for (const auto& c : g.edges) {
    mqa::msg::SceneEdge e;
    e.src(c.src);
    e.dst(c.dst);
    e.relation(static_cast<uint8_t>(c.relation));
    e.step(static_cast<uint32_t>(c.step));
    e.source(static_cast<uint8_t>(c.source));
    w.edges().push_back(e);
  }
  return w;
}

graph::FrameDetections FromWire(const mqa::msg::Detections& w) {
  graph::FrameDetections f;
  f.episode_id = w.episode_id();
  f.step = static_cast<int>(w.step());
  f.width = static_cast<int>(w.width());
  f.height = static_cast<int>(w.height());
  for (const auto& d : w.detections()) {
    graph::Detection c;
    c.id = d.id();
    c.category = d.category();
    if (c.category.empty()) throw std::invalid_argument("detections: empty category");
    c.score = d.score();
    c.bbox = FromWire(d.bbox());
    if (!std::isfinite(c.bbox.x) || !std::isfinite(c.bbox.y) || !std::isfinite(c.bbox.w) ||
        !std::isfinite(c.bbox.h)) {
      throw std::invalid_argument("detections: non-finite box for detection " +
                                  std::to_string(c.id));
    }
    c.visible_fraction = d.visible_fraction();
    c.p_W = {d.p_WO().x(), d.p_WO().y(), d.p_WO().z()};
    if (!d.mask_runs().empty()) c.mask = graph::DecodeRle(d.mask_runs(), f.width, f.height);
    f.detections.push_back(std::move(c));
  }
  return f;
}

mqa::msg::Detections ToWire(const graph::FrameDetections& f, const std::string& backend) {
  mqa::msg::Detections w;
  w.episode_id(f.episode_id);
  w.step(static_cast<uint32_t>(f.step));
  w.width(static_cast<uint32_t>(f.width));
  w.height(static_cast<uint32_t>(f.height));
  w.backend(backend);
  for (const auto& c : f.detections) {
    mqa::msg::Detection d;
    d.id(c.id);
    d.category(c.category);
    d.score(static_cast<float>(c.score));
    d.bbox(ToWire(c.bbox));
    d.visible_fraction(static_cast<float>(c.visible_fraction));
    if (c.mask.width > 0) d.mask_runs(graph::EncodeRle(c.mask));
    d.p_WO(ToWire(c.p_W));
    w.detections().push_back(std::move(d));
  }
  return w;
}

}  // namespace mqa::dds
