#include "simulation/world/world.h"

#include "components/common/geometry/pose_json.h"

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <stdexcept>

namespace mqa::sim {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json Pose(const Eigen::Isometry3d& X) { return PoseToJson(X); }

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("scene json: " + where + ": " + what);
}

const json& Field(const json& j, const char* key, const std::string& where) {
  if (!j.is_object()) Fail(where, "not an object");
  const auto it = j.find(key);
  if (it == j.end()) Fail(where, std::string(key) + ": missing");
  return *it;
}

double Number(const json& j, const std::string& where) {
  if (!j.is_number()) Fail(where, "not a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(where, "not finite");
  return v;
}

Eigen::Vector3d ReadVec(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) Fail(where, "must be 3 numbers");
  return Eigen::Vector3d(Number(j[0], where), Number(j[1], where), Number(j[2], where));
}

Eigen::Isometry3d ReadPose(const json& j, const std::string& where) {
  try {
    return PoseFromJson(j, where);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("scene json: ") + e.what());
  }
}

}  // namespace

World::World(const WorldOptions& options)
    : options_(options),
      catalogue_(Catalogue::LoadFile(options.catalogue_path.empty() ? DefaultCataloguePath()
                                                                    : options.catalogue_path)) {}

World::~World() = default;

ResetStats World::Reset(uint64_t seed, Difficulty difficulty) {
  Scene scene = GenerateScene(catalogue_, seed, difficulty, options_.scene);
  return Build(std::move(scene.objects), scene.X_WO, true);
}

ResetStats World::ResetWith(std::vector<ObjectGeometry> objects,
                            const std::vector<Eigen::Isometry3d>& X_WO, bool settle) {
  if (objects.size() != X_WO.size()) {
    throw std::invalid_argument("world: poses: " + std::to_string(X_WO.size()) + " for " +
                                std::to_string(objects.size()) + " objects");
  }
  std::set<int> ids;
  for (size_t i = 0; i < objects.size(); ++i) {
    ObjectGeometry& o = objects[i];
    if (o.id < 1) throw std::invalid_argument("world: object " + std::to_string(i) + ": id < 1");
    if (!ids.insert(o.id).second) {
      throw std::invalid_argument("world: object id " + std::to_string(o.id) + ": duplicate");
    }
    ValidatePose(X_WO[i], "world: object " + std::to_string(o.id) + ": X_WO");
    CompleteGeometry(o, catalogue_.proxy_options, catalogue_.mass_floor);
  }
  return Build(std::move(objects), X_WO, settle);
}

ResetStats World::Build(std::vector<ObjectGeometry> objects,
                        const std::vector<Eigen::Isometry3d>& X_WO, bool settle) {
  const auto start = std::chrono::steady_clock::now();
  auto scene = std::make_shared<SceneModel>();
  scene->objects = std::move(objects);
  auto physics = std::make_unique<PhysicsWorld>(scene->objects, options_.physics);
  physics->SetPoses(X_WO);
  objects_ = scene->objects;
  scene_ = std::move(scene);
  physics_ = std::move(physics);
  ResetStats r;
  r.num_objects = static_cast<int>(objects_.size());
  if (settle) {
    const SettleStats s = physics_->Settle(options_.physics.max_settle_time_s);
    r.settled = s.settled;
    r.sim_time_s = s.sim_time_s;
    r.steps = s.steps;
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

const ObjectGeometry* World::FindObject(int id) const {
  for (const ObjectGeometry& o : objects_) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

std::vector<Eigen::Isometry3d> World::CalcPoses() const {
  if (!physics_) return {};
  return physics_->CalcPoses();
}

ToolPathResult World::ExecuteToolPath(const std::vector<ToolWaypoint>& path) {
  if (!physics_) throw std::invalid_argument("world: no scene (call Reset first)");
  ToolPathResult result;
  const auto before = CalcPoses();
  result.push = physics_->FollowToolPath(path);
  physics_->WakeAll();
  result.settle = physics_->Settle(options_.physics.max_settle_time_s);
  const auto after = CalcPoses();
  const double max_angle = options_.moved_rotation_deg * std::numbers::pi / 180.0;
  for (size_t i = 0; i < objects_.size(); ++i) {
    const double dp = (after[i].translation() - before[i].translation()).norm();
    const double angle =
        Eigen::AngleAxisd(before[i].linear().transpose() * after[i].linear()).angle();
    if (dp > options_.moved_translation_m || std::abs(angle) > max_angle) {
      result.moved_ids.push_back(objects_[i].id);
    }
  }
  std::sort(result.moved_ids.begin(), result.moved_ids.end());
  return result;
}

ResetStats World::DisplaceObject(int id, const Eigen::Isometry3d& X_WO) {
  if (!physics_) throw std::invalid_argument("world: no scene (call Reset first)");
  int index = -1;
  for (size_t i = 0; i < objects_.size(); ++i) {
    if (objects_[i].id == id) index = static_cast<int>(i);
  }
  if (index < 0)
    throw std::invalid_argument("world: object id " + std::to_string(id) + ": unknown");
  ValidatePose(X_WO, "world: object " + std::to_string(id) + ": X_WO");
  const auto start = std::chrono::steady_clock::now();
  physics_->SetPose(index, X_WO);
  const SettleStats s = physics_->Settle(options_.physics.max_settle_time_s);
  ResetStats r;
  r.settled = s.settled;
  r.sim_time_s = s.sim_time_s;
  r.steps = s.steps;
  r.num_objects = static_cast<int>(objects_.size());
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

const std::vector<ObjectGeometry>& WorldState::objects() const {
  static const std::vector<ObjectGeometry> kNone;
  return scene_ ? scene_->objects : kNone;
}

WorldState World::SaveState() const {
  if (!scene_ || !physics_) throw std::logic_error("world: SaveState: no scene (call Reset first)");
  WorldState s;
  s.scene_ = scene_;
  s.physics_ = physics_->Save();
  return s;
}

void World::RestoreState(const WorldState& state) {
  if (state.empty()) {
    throw std::invalid_argument(
        "world: RestoreState: the state holds no scene (default-constructed; use a state "
        "returned by SaveState)");
  }
  if (state.scene_->objects.size() != state.physics_.motion.size()) {
    throw std::logic_error("world: RestoreState: the state's physics holds " +
                           std::to_string(state.physics_.motion.size()) + " bodies for " +
                           std::to_string(state.scene_->objects.size()) + " objects");
  }
  if (state.scene_ != scene_) {
    // A state of another scene: its own model comes back with it, never the current objects.
    auto physics = std::make_unique<PhysicsWorld>(state.scene_->objects, options_.physics);
    physics->Restore(state.physics_);
    objects_ = state.scene_->objects;
    scene_ = state.scene_;
    physics_ = std::move(physics);
    return;
  }
  physics_->Restore(state.physics_);
}

bool World::IsSettled() const { return physics_ && physics_->CountAwake() == 0; }

double World::CalcMaxPenetration() const { return physics_ ? physics_->CalcMaxPenetration() : 0.0; }

std::string World::ExportSceneJson() const {
  json objects = json::array();
  const auto poses = CalcPoses();
  for (size_t i = 0; i < objects_.size(); ++i) {
    const ObjectGeometry& o = objects_[i];
    json shapes = json::array();
    for (const Shape& s : o.shapes) {
      const char* kind = s.kind == ShapeKind::kBox        ? "box"
                         : s.kind == ShapeKind::kCylinder ? "cylinder"
                                                          : "sphere";
      shapes.push_back({{"kind", kind},
                        {"size", Vec(s.size)},
                        {"X_OS", Pose(s.X_OS)},
                        {"color", json::array({s.color[0], s.color[1], s.color[2]})},
                        {"visual_only", s.visual_only}});
    }
    json proxy = json::array();
    for (const ProxySphere& p : o.proxy) proxy.push_back({{"p", Vec(p.p_OS)}, {"r", p.radius_m}});
    objects.push_back({{"id", o.id},
                       {"category", o.category},
                       {"mass_kg", o.mass_kg},
                       {"inertia_diag_kgm2", Vec(o.inertia_diag_kgm2)},
                       {"half_extents_m", Vec(o.half_extents_m)},
                       {"X_WO", Pose(poses[i])},
                       {"shapes", shapes},
                       {"proxy", proxy}});
  }
  const BinGeometry& bin = options_.physics.bin;
  json root{{"format", "mqa.scene/1"},
            {"bin",
             {{"half_x_m", bin.half_x_m},
              {"half_y_m", bin.half_y_m},
              {"wall_height_m", bin.wall_height_m}}},
            {"objects", objects}};
  return root.dump(1);
}

ResetStats World::LoadSceneJson(const std::string& text, bool settle) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("scene json: syntax: ") + e.what());
  }
  const json& format = Field(root, "format", "top level");
  if (format != "mqa.scene/1") Fail("format", "expected 'mqa.scene/1'");
  const json& list = Field(root, "objects", "top level");
  if (!list.is_array()) Fail("objects", "not a list");
  std::vector<ObjectGeometry> objects;
  std::vector<Eigen::Isometry3d> poses;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "objects[" + std::to_string(i) + "]";
    const json& j = list[i];
    ObjectGeometry o;
    const json& id = Field(j, "id", where);
    if (!id.is_number_integer()) Fail(where + ": id", "not an integer");
    o.id = id.get<int>();
    const json& category = Field(j, "category", where);
    if (!category.is_string()) Fail(where + ": category", "not a string");
    o.category = category.get<std::string>();
    o.mass_kg = Number(Field(j, "mass_kg", where), where + ": mass_kg");
    if (j.contains("inertia_diag_kgm2")) {
      o.inertia_diag_kgm2 = ReadVec(j["inertia_diag_kgm2"], where + ": inertia_diag_kgm2");
    }
    const json& shapes = Field(j, "shapes", where);
    if (!shapes.is_array()) Fail(where + ": shapes", "not a list");
    for (size_t k = 0; k < shapes.size(); ++k) {
      const std::string sw = where + ": shapes[" + std::to_string(k) + "]";
      const json& js = shapes[k];
      Shape s;
      const json& kind = Field(js, "kind", sw);
      if (kind == "box") {
        s.kind = ShapeKind::kBox;
      } else if (kind == "cylinder") {
        s.kind = ShapeKind::kCylinder;
      } else if (kind == "sphere") {
        s.kind = ShapeKind::kSphere;
      } else {
        Fail(sw + ": kind", "unknown shape kind");
      }
      s.size = ReadVec(Field(js, "size", sw), sw + ": size");
      s.X_OS = ReadPose(Field(js, "X_OS", sw), sw + ": X_OS");
      if (js.contains("color")) {
        const Eigen::Vector3d c = ReadVec(js["color"], sw + ": color");
        s.color =
            Rgb{static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())};
      }
      if (js.contains("visual_only")) s.visual_only = js["visual_only"].get<bool>();
      o.shapes.push_back(s);
    }
    if (j.contains("proxy")) {
      for (const json& p : j["proxy"]) {
        o.proxy.push_back(ProxySphere{ReadVec(Field(p, "p", where + ": proxy"), where + ": proxy"),
                                      Number(Field(p, "r", where + ": proxy"), where + ": proxy")});
      }
    }
    objects.push_back(std::move(o));
    poses.push_back(ReadPose(Field(j, "X_WO", where), where + ": X_WO"));
  }
  return ResetWith(std::move(objects), poses, settle);
}

}  // namespace mqa::sim
