#pragma once
// SimEpisodeWorld (backend "sim"): the EpisodeWorld over the real simulation.
//
//   Reset        sim::World::Reset(seed, difficulty): the seeded scene, generated and settled
//                by Simbody physics once per scene; the renderer gets the scene's objects.
//   Save/Restore sim::World::SaveState / RestoreState: every question of a scene starts from
//                the same settled state.
//   Checkpoint/  the same in a second slot: the oracle tries candidate pushes from the state
//   Rollback     of a step and keeps the best (oracle.h).
//   Observe      sim::Renderer (RGB, metric depth, instance ids, silhouettes) and
//                sim::GroundTruthCalculator (visibility, occluders, 3-D relations); the
//                oracle's footprints are oracle::FootprintOf of each object's box and pose.
//   PredictRefusal  robot::PushPlanner::Plan on a depth render of the current state (the
//                check Push starts with): the oracle drops refused candidates before trying.
//   Push         robot::WorldPusher: the push planner (cell centre pixel -> surface point from
//                the rendered depth -> tool path of 56 px = 0.15 m at the floor -> IK), its
//                contact phase driven through the objects by World::ExecuteToolPath, then
//                re-settled. Refused pushes come back with the planner's reason.
//
// Deterministic: the same calls give the same frames and truth in any process (World is
// bit-deterministic; llvmpipe renders the same pixels). Not thread safe; one per process.

#include <memory>
#include <string>

#include "simulation/dataset/episode_world.h"
#include "simulation/ground_truth/ground_truth_calculator.h"
#include "simulation/render/renderer.h"
#include "simulation/robot/world_push.h"
#include "simulation/world/world.h"

namespace mqa::dataset {

struct SimEpisodeWorldOptions {
  sim::WorldOptions world;
  sim::RendererOptions renderer;
  sim::GroundTruthOptions ground_truth;
  robot::SimPushOptions push;
};

class SimEpisodeWorld : public EpisodeWorld {
 public:
  // Throws std::runtime_error when no OSMesa context can be made, std::invalid_argument for a
  // bad catalogue.
  explicit SimEpisodeWorld(const SimEpisodeWorldOptions& options = {});
  ~SimEpisodeWorld() override;

  void Reset(uint64_t seed, Difficulty difficulty) override;
  void SaveState() override;
  void RestoreState() override;
  bool CanCheckpoint() const override { return true; }
  void Checkpoint() override;
  void Rollback() override;
  oracle::Observation Observe() override;
  oracle::PushResult Push(const oracle::PushAction& action) override;
  // The push planner's verdict (cell, out-of-bin, IK along the whole path) on the current
  // state's depth, exactly as Push would plan it, without moving anything.
  std::string PredictRefusal(const oracle::PushAction& action) override;
  const Frame& LastFrame() const override { return frame_; }
  std::string BackendName() const override { return "sim"; }

  const sim::World& world() const { return *world_; }
  const sim::ResetStats& last_reset() const { return last_reset_; }
  const robot::PushOutcome& last_push() const { return last_push_; }

 private:
  SimEpisodeWorldOptions options_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::Renderer> renderer_;
  std::unique_ptr<robot::WorldPusher> pusher_;
  sim::GroundTruthCalculator calculator_;
  sim::WorldState saved_;
  bool has_saved_ = false;
  sim::WorldState checkpoint_;
  bool has_checkpoint_ = false;
  sim::ResetStats last_reset_;
  robot::PushOutcome last_push_;
  sim::RenderedFrame rendered_;
  sim::RenderedFrame plan_depth_;  // depth for PredictRefusal, valid while plan_depth_valid_
  bool plan_depth_valid_ = false;
  sim::Silhouettes silhouettes_;
  Frame frame_;
};

}  // namespace mqa::dataset
