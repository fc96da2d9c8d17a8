#pragma once
// ToyWorld (backend "toy-test"): a TEST backend, a fast, deterministic 2.5-D stand-in for
// the Simbody world, for unit tests of the dataset tool and the oracle only. Real datasets
// use the "sim" backend (sim_episode_world.h).
// Objects are flat oriented boxes stacked in layers (a higher layer lies on
// every lower object it overlaps); rendering is a per-pixel top-most test in
// the 224 x 224 top-down view; a push sweeps a 4 px tool 56 px along the
// direction from the cell centre and translates every object it meets by the
// rest of the stroke (kept inside the bin). Ground truth (visible fraction,
// occluders, above/below/nearby) is computed from the renders as
// simulation/ground_truth does. Scenes: easy 5-8 objects, hard 10-15, placed
// around 1-3 cluster centres so that objects overlap.

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "simulation/dataset/episode_world.h"

namespace mqa::dataset {

struct ToyObject {
  int id = 0;
  std::string category;
  double u = 0, v = 0;    // centre (px)
  double hu = 0, hv = 0;  // half sizes (px) before rotation
  double angle = 0;       // rad
  int layer = 0;          // stacking order, higher is on top
  double height_m = 0.02;
};

class ToyWorld : public EpisodeWorld {
 public:
  explicit ToyWorld(std::vector<std::string> categories);
  void Reset(uint64_t seed, Difficulty difficulty) override;
  void SaveState() override { saved_ = objects_; }
  void RestoreState() override { objects_ = saved_; }
  bool CanCheckpoint() const override { return true; }
  void Checkpoint() override { checkpoint_ = objects_; }
  void Rollback() override { objects_ = checkpoint_; }
  oracle::Observation Observe() override;
  oracle::PushResult Push(const oracle::PushAction& action) override;
  // The out-of-range and outside-the-bin refusals of Push, and the test's unreachable cells
  // when predict_unreachable is set.
  std::string PredictRefusal(const oracle::PushAction& action) override;
  const Frame& LastFrame() const override { return frame_; }
  std::string BackendName() const override { return "toy-test"; }

  // For tests: replace the scene.
  void SetObjects(std::vector<ToyObject> objects) { objects_ = std::move(objects); }
  const std::vector<ToyObject>& objects() const { return objects_; }
  // For tests: start cells (grid_x, grid_y) that Push refuses as "unreachable" (as the robot's
  // IK does far from its base); PredictRefusal reports them only when `predict` is true.
  void SetUnreachable(std::set<std::pair<int, int>> cells, bool predict) {
    unreachable_ = std::move(cells);
    predict_unreachable_ = predict;
  }
  static oracle::Footprint FootprintOf(const ToyObject& o);

 private:
  std::vector<std::string> categories_;
  std::vector<ToyObject> objects_, saved_, checkpoint_;
  std::set<std::pair<int, int>> unreachable_;
  bool predict_unreachable_ = false;
  Frame frame_;
};

}  // namespace mqa::dataset
