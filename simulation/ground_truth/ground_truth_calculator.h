#pragma once
// Ground truth of a frame from the scene geometry, the poses and the rendered
// instance ids (simulation/ground_truth/ground_truth.h has the result types).
//
// Visibility: visible_pixels counts the object's id in the full render;
// alone_pixels counts its silhouette drawn alone from the same camera
// (Renderer::RenderSilhouettes); occluders are the objects whose ids cover
// pixels of that silhouette in the full render.
//
// Above/below, in 3-D from the geometry (not from the image): every object's
// solid (non visual_only) shapes are sampled on vertical lines through a
// world xy grid (column_cell_m). On a line crossing both A and B, A is over B
// when A's lowest point on that line is no lower than B's highest point minus
// contact_tolerance_m (settled contacts interpenetrate by a few mm). A is
// above B (and B below A) when the lines with A over B cover at least
// min_above_area_m2 and outnumber the lines with B over A. This holds for
// direct contact (a pen on a book) and for stacks (a pen on a book on a
// keyboard is above both), and for a pen leaning on a book's edge.
//
// Nearby: A and B are in no above/below relation and their xy footprints
// (the convex hulls of their solid shapes projected on the floor) are at most
// nearby_distance_m apart. Listed both ways.

#include <Eigen/Geometry>
#include <vector>

#include "components/common/camera/image.h"
#include "components/common/catalogue/object_geometry.h"
#include "simulation/ground_truth/ground_truth.h"
#include "simulation/render/renderer.h"

namespace mqa::sim {

struct GroundTruthOptions {
  double column_cell_m = 0.004;
  double contact_tolerance_m = 0.006;
  double min_above_area_m2 = 1.0e-4;  // 1 cm^2
  double nearby_distance_m = 0.03;
  int min_occluder_pixels = 1;
};

class GroundTruthCalculator {
 public:
  explicit GroundTruthCalculator(const GroundTruthOptions& options = {});

  // Above/below and nearby relations, sorted by (src, dst, relation).
  // Throws std::invalid_argument if X_WO.size() != objects.size().
  std::vector<RelationTruth> CalcRelations(const std::vector<ObjectGeometry>& objects,
                                           const std::vector<Eigen::Isometry3d>& X_WO) const;

  // Full ground truth from a rendered id image and the silhouettes of the same
  // objects and poses (silhouettes.mask(k) belongs to objects[k]).
  FrameTruth Calc(const std::vector<ObjectGeometry>& objects,
                  const std::vector<Eigen::Isometry3d>& X_WO, const InstanceImage& ids,
                  const Silhouettes& silhouettes) const;

  // Renders (into *frame, whose buffers are reused) and computes. The renderer
  // must hold `objects` (Renderer::SetObjects).
  FrameTruth RenderAndCalc(Renderer* renderer, const std::vector<ObjectGeometry>& objects,
                           const std::vector<Eigen::Isometry3d>& X_WO, RenderedFrame* frame,
                           Silhouettes* silhouettes) const;

  const GroundTruthOptions& options() const { return options_; }

 private:
  GroundTruthOptions options_;
};

}  // namespace mqa::sim
