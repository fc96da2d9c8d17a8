#pragma once
// mqa::sim::World: the simulated bin, the API the renderer, ground truth, robot driver,
// sim node, oracle and dataset tools build on. Keep it stable.
//
//   World world(WorldOptions{});                       // loads deploy/catalogue.yaml
//   ResetStats r = world.Reset(seed, Difficulty::kHard);  // generate + settle
//   for (const ObjectGeometry& o : world.objects()) ...   // shapes, colours, ids >= 1
//   std::vector<Eigen::Isometry3d> X_WO = world.CalcPoses();  // same order as objects()
//   WorldState saved = world.SaveState();               // reuse a settled scene (tied to it)
//   ToolPathResult push = world.ExecuteToolPath({{0, p0}, {1.0, p1}});
//   world.RestoreState(saved);
//
// Frames (CONTRIBUTING.md): W at the centre of the bin floor, +z up, metres; the bin's
// inner floor is 0.5 x 0.5 m (x, y in [-0.25, 0.25]), walls 0.12 m high (for physics the
// walls have no top: nothing leaves the bin). O is an object's frame at its centre of mass.
//
// Determinism: the same seed gives bit-identical poses, in one process or another (single
// threaded, mqa::Rng, fixed-step integration).
// Errors: bad input throws std::invalid_argument naming the field.
// Not thread safe; one World per thread.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "components/common/catalogue/catalogue.h"
#include "components/common/catalogue/object_geometry.h"
#include "simulation/physics/physics_world.h"
#include "simulation/scene/scene_generator.h"

namespace mqa::sim {

struct WorldOptions {
  std::string catalogue_path;  // empty: DefaultCataloguePath()
  PhysicsParams physics;
  SceneOptions scene;
  // An object "moved" when it translated more than this or rotated more than that.
  double moved_translation_m = 0.01;
  double moved_rotation_deg = 10.0;
};

struct ResetStats {
  bool settled = false;  // every body came to rest before the time cap
  double sim_time_s = 0;
  double wall_time_s = 0;
  int64_t steps = 0;
  int num_objects = 0;
};

struct ToolPathResult {
  std::vector<int> moved_ids;  // object ids, ascending
  SettleStats push;            // while the tool moved
  SettleStats settle;          // re-settling after the tool was removed
};

// The immutable part of a scene: its objects. Each Reset/ResetWith/LoadSceneJson makes a new
// one; the World and every WorldState saved from that scene share it (identity = the pointer).
struct SceneModel {
  std::vector<ObjectGeometry> objects;
};

// A saved scene: the scene model it belongs to and the physics state of its bodies. Cheap to
// copy (the model is shared); restore any number of times. A default-constructed state holds
// no scene and cannot be restored.
class WorldState {
 public:
  WorldState() = default;
  bool empty() const { return scene_ == nullptr; }
  // The scene's objects (empty for an empty state).
  const std::vector<ObjectGeometry>& objects() const;

 private:
  friend class World;
  std::shared_ptr<const SceneModel> scene_;
  PhysicsState physics_;
};

class World {
 public:
  explicit World(const WorldOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Generates a seeded scene of the difficulty and settles it.
  ResetStats Reset(uint64_t seed, Difficulty difficulty);
  // A hand-built scene: objects (ids >= 1, unique; missing proxy/mass properties are filled
  // by CompleteGeometry) at X_WO; settles when settle is true (else poses stay exact).
  ResetStats ResetWith(std::vector<ObjectGeometry> objects,
                       const std::vector<Eigen::Isometry3d>& X_WO, bool settle);

  const std::vector<ObjectGeometry>& objects() const { return objects_; }
  // nullptr when absent.
  const ObjectGeometry* FindObject(int id) const;
  std::vector<Eigen::Isometry3d> CalcPoses() const;

  // Drives the tool (a vertical capsule, radius physics.tool_radius_m, from its tip up)
  // through the waypoints {t_s, p_WT} (tip in W; linear between waypoints), removes it and
  // re-settles. Returns the ids of objects that moved (> moved_translation_m or
  // > moved_rotation_deg between before and after).
  ToolPathResult ExecuteToolPath(const std::vector<ToolWaypoint>& path);

  // Moves one object (velocity zero) and re-settles the scene (the re-settle benchmark).
  ResetStats DisplaceObject(int id, const Eigen::Isometry3d& X_WO);

  // Saves the current scene (its model and physics state). Throws std::logic_error before
  // the first Reset (there is no scene to save).
  WorldState SaveState() const;
  // Restores a state saved from this World, of the current scene or of an earlier one (the
  // state's scene model replaces the current one, objects() included). Throws
  // std::invalid_argument for an empty state.
  void RestoreState(const WorldState& state);

  // The scene as JSON: {"format": "mqa.scene/1", "bin": {...}, "objects": [{id, category,
  // mass_kg, inertia_diag_kgm2, half_extents_m, X_WO: {p: [x, y, z], q_wxyz: [...]},
  // shapes: [{kind: box|cylinder|sphere, size: [...], X_OS: {...}, color, visual_only}],
  // proxy: [{p, r}]}]}. Sizes follow object_geometry.h (half extents, radius, half length).
  std::string ExportSceneJson() const;
  // Loads a scene written by ExportSceneJson (settles when settle is true). Throws
  // std::invalid_argument naming the field on bad input.
  ResetStats LoadSceneJson(const std::string& json, bool settle = false);

  bool IsSettled() const;
  // Deepest proxy overlap between objects or into floor/walls (m), brute force.
  double CalcMaxPenetration() const;
  const Catalogue& catalogue() const { return catalogue_; }
  const WorldOptions& options() const { return options_; }

 private:
  ResetStats Build(std::vector<ObjectGeometry> objects, const std::vector<Eigen::Isometry3d>& X_WO,
                   bool settle);
  WorldOptions options_;
  Catalogue catalogue_;
  std::shared_ptr<const SceneModel> scene_;  // nullptr before the first reset
  std::vector<ObjectGeometry> objects_;      // == scene_->objects (stable reference)
  std::unique_ptr<PhysicsWorld> physics_;
};

}  // namespace mqa::sim
