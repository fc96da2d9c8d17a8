#include "components/common/geometry/pose_json.h"

#include <cmath>
#include <stdexcept>

namespace mqa {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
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

}  // namespace

json PoseToJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d p = X.translation();
  return json{{"p", json::array({p.x(), p.y(), p.z()})},
              {"q_wxyz", json::array({q.w(), q.x(), q.y(), q.z()})}};
}

Eigen::Isometry3d PoseFromJson(const json& j, const std::string& where) {
  const json& q = Field(j, "q_wxyz", where);
  if (!q.is_array() || q.size() != 4) Fail(where + ": q_wxyz", "must be 4 numbers");
  const Eigen::Quaterniond quat(Number(q[0], where), Number(q[1], where), Number(q[2], where),
                                Number(q[3], where));
  if (std::abs(quat.norm() - 1.0) > 1e-6) Fail(where + ": q_wxyz", "not a unit quaternion");
  const json& p = Field(j, "p", where);
  if (!p.is_array() || p.size() != 3) Fail(where + ": p", "must be 3 numbers");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  // Normalise only what is not already unit to round-off, so a written pose reads back to the
  // same bits (datasets re-serialise byte for byte).
  X.linear() = (std::abs(quat.norm() - 1.0) > 1e-12 ? quat.normalized() : quat).toRotationMatrix();
  X.translation() = Eigen::Vector3d(Number(p[0], where + ": p"), Number(p[1], where + ": p"),
                                    Number(p[2], where + ": p"));
  return X;
}

}  // namespace mqa
