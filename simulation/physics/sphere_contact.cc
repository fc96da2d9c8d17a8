#include "simulation/physics/sphere_contact.h"

#include <algorithm>
#include <cmath>

#include "components/common/demand.h"

namespace mqa::sim {

SphereContactModel::SphereContactModel(std::vector<Body> bodies, const BinGeometry& bin,
                                       const ContactParams& params)
    : bodies_(std::move(bodies)), bin_(bin), params_(params) {
  for (size_t b = 0; b < bodies_.size(); ++b) {
    MQA_DEMAND(bodies_[b].mass_kg > 0 && bodies_[b].inertia_diag_kgm2.minCoeff() > 0);
    for (const ProxySphere& s : bodies_[b].proxy) {
      MQA_DEMAND(s.radius_m > 0);
      sphere_body_.push_back(static_cast<int>(b));
      sphere_p_O_.push_back(s.p_OS);
      sphere_r_.push_back(s.radius_m);
      max_r_ = std::max(max_r_, s.radius_m);
    }
  }
  const size_t n = sphere_r_.size();
  sphere_p_W_.resize(n);
  cell_of_.resize(n);
  sorted_.resize(n);
  cell_ = std::max(2.0 * max_r_, 0.01) * (1.0 + 1e-9);
  nx_ = std::max(1, static_cast<int>(std::ceil(2 * bin_.half_x_m / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(2 * bin_.half_y_m / cell_)));
  nz_ = std::max(1, static_cast<int>(std::ceil(z_max_ / cell_)));
  cell_start_.assign(static_cast<size_t>(nx_) * ny_ * nz_ + 1, 0);
  body_count_.assign(bodies_.size(), 0);
  count_max_.assign(bodies_.size(), 1);
  contacts_.reserve(8 * n + 64);
}

int SphereContactModel::CellOf(const Eigen::Vector3d& p, int* ix, int* iy, int* iz) const {
  *ix = std::clamp(static_cast<int>(std::floor((p.x() + bin_.half_x_m) / cell_)), 0, nx_ - 1);
  *iy = std::clamp(static_cast<int>(std::floor((p.y() + bin_.half_y_m) / cell_)), 0, ny_ - 1);
  *iz = std::clamp(static_cast<int>(std::floor(p.z() / cell_)), 0, nz_ - 1);
  return (*iz * ny_ + *iy) * nx_ + *ix;
}

void SphereContactModel::UpdateSpheres(const std::vector<BodyMotion>& motion) {
  for (size_t s = 0; s < sphere_r_.size(); ++s) {
    const BodyMotion& m = motion[sphere_body_[s]];
    sphere_p_W_[s] = m.R_WO * sphere_p_O_[s] + m.p_WO;
  }
}

void SphereContactModel::BuildGrid() {
  std::fill(cell_start_.begin(), cell_start_.end(), 0);
  int ix, iy, iz;
  for (size_t s = 0; s < sphere_r_.size(); ++s) {
    cell_of_[s] = CellOf(sphere_p_W_[s], &ix, &iy, &iz);
    ++cell_start_[cell_of_[s] + 1];
  }
  for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  // cell_start_[c] is the start of cell c; write with a running cursor per cell kept in
  // sorted_ order by scanning spheres in index order (stable, deterministic).
  for (size_t s = 0; s < sphere_r_.size(); ++s) {
    sorted_[cell_start_[cell_of_[s]]++] = static_cast<int>(s);
  }
  // Now cell_start_[c] holds the end of cell c; shift right to restore starts.
  for (size_t c = cell_start_.size() - 1; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
  cell_start_[0] = 0;
}

double SphereContactModel::InverseMass(int body, const Eigen::Vector3d& r_W,
                                       const Eigen::Vector3d& dir_W,
                                       const std::vector<BodyMotion>& motion) const {
  const Body& B = bodies_[body];
  const Eigen::Vector3d c_O = motion[body].R_WO.transpose() * r_W.cross(dir_W);
  return 1.0 / B.mass_kg + c_O.cwiseProduct(c_O).cwiseQuotient(B.inertia_diag_kgm2).sum();
}

void SphereContactModel::Compute(const std::vector<BodyMotion>& motion,
                                 const std::vector<uint8_t>& awake, const ToolState& tool,
                                 double dt_s, std::vector<BodyWrench>* wrench,
                                 std::vector<uint8_t>* wake) {
  const int nb = num_bodies();
  MQA_DEMAND(static_cast<int>(motion.size()) == nb && static_cast<int>(awake.size()) == nb);
  wrench->resize(nb);
  wake->resize(nb);
  for (int b = 0; b < nb; ++b) (*wrench)[b] = BodyWrench{};
  std::fill(wake->begin(), wake->end(), 0);
  UpdateSpheres(motion);
  BuildGrid();
  contacts_.clear();
  std::fill(body_count_.begin(), body_count_.end(), 0);
  auto add = [&](int a, int b, const Eigen::Vector3d& n, double depth) {
    Contact c;
    c.a = a;
    c.b = b;
    c.n_W = n;
    c.depth = depth;
    ++body_count_[sphere_body_[a]];
    if (b >= 0) ++body_count_[sphere_body_[b]];
    contacts_.push_back(c);
  };

  const size_t ns = sphere_r_.size();
  for (size_t i = 0; i < ns; ++i) {
    const int bi = sphere_body_[i];
    if (!awake[bi]) continue;
    const Eigen::Vector3d& pi = sphere_p_W_[i];
    const double ri = sphere_r_[i];
    int ix, iy, iz;
    CellOf(pi, &ix, &iy, &iz);
    for (int z = std::max(0, iz - 1); z <= std::min(nz_ - 1, iz + 1); ++z) {
      for (int y = std::max(0, iy - 1); y <= std::min(ny_ - 1, iy + 1); ++y) {
        for (int x = std::max(0, ix - 1); x <= std::min(nx_ - 1, ix + 1); ++x) {
          const int c = (z * ny_ + y) * nx_ + x;
          for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
            const int j = sorted_[k];
            const int bj = sphere_body_[j];
            if (bj == bi || (awake[bj] && j < static_cast<int>(i))) continue;
            const Eigen::Vector3d d = pi - sphere_p_W_[j];
            const double rr = ri + sphere_r_[j];
            const double d2 = d.squaredNorm();
            if (d2 >= rr * rr) continue;
            const double dist = std::sqrt(d2);
            const Eigen::Vector3d n =
                dist > 1e-12 ? Eigen::Vector3d(d / dist) : Eigen::Vector3d::UnitZ();
            add(static_cast<int>(i), j, n, rr - dist);
          }
        }
      }
    }
    // Floor and walls.
    const double depth[5] = {ri - pi.z(), ri - (pi.x() + bin_.half_x_m),
                             ri - (bin_.half_x_m - pi.x()), ri - (pi.y() + bin_.half_y_m),
                             ri - (bin_.half_y_m - pi.y())};
    static const Eigen::Vector3d kNormal[5] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                               -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                               -Eigen::Vector3d::UnitY()};
    for (int p = 0; p < 5; ++p) {
      if (depth[p] > 0) add(static_cast<int>(i), -1 - p, kNormal[p], depth[p]);
    }
  }
  if (tool.active) {
    for (size_t i = 0; i < ns; ++i) {
      const Eigen::Vector3d& pi = sphere_p_W_[i];
      const double t = std::clamp((pi.z() - tool.p_WT.z()) / tool.length_m, 0.0, 1.0);
      const Eigen::Vector3d q = tool.p_WT + Eigen::Vector3d(0, 0, t * tool.length_m);
      const Eigen::Vector3d d = pi - q;
      const double rr = sphere_r_[i] + tool.radius_m;
      if (d.squaredNorm() >= rr * rr) continue;
      const int bi = sphere_body_[i];
      if (!awake[bi]) {
        (*wake)[bi] = 1;
        continue;
      }
      const double dist = d.norm();
      const Eigen::Vector3d n = dist > 1e-12 ? Eigen::Vector3d(d / dist) : Eigen::Vector3d::UnitX();
      add(static_cast<int>(i), kTool, n, rr - dist);
    }
  }

  // Contact counts only ever grow (per scene): a stiffness that jumped up when a contact
  // is lost would pump energy into rocking bodies.
  for (int b = 0; b < nb; ++b) count_max_[b] = std::max(count_max_[b], body_count_[b]);
  // Forces.
  const double w0 = params_.natural_frequency_rad_s;
  const double zeta = params_.damping_ratio;
  for (const Contact& c : contacts_) {
    const int ba = sphere_body_[c.a];
    const BodyMotion& ma = motion[ba];
    const double ra = sphere_r_[c.a];
    const Eigen::Vector3d p = sphere_p_W_[c.a] - c.n_W * (ra - 0.5 * c.depth);
    const Eigen::Vector3d arm_a = p - ma.p_WO;
    Eigen::Vector3d v_rel = ma.v_W + ma.w_W.cross(arm_a);
    Eigen::Vector3d w_rel = ma.w_W;
    int bb = -1;
    Eigen::Vector3d arm_b = Eigen::Vector3d::Zero();
    if (c.b >= 0) {
      bb = sphere_body_[c.b];
      if (awake[bb]) {
        const BodyMotion& mb = motion[bb];
        arm_b = p - mb.p_WO;
        v_rel -= mb.v_W + mb.w_W.cross(arm_b);
        w_rel -= mb.w_W;
      } else {
        if (v_rel.norm() > params_.wake_speed_m_s) (*wake)[bb] = 1;
        bb = -1;  // static obstacle this step
      }
    } else if (c.b == kTool) {
      v_rel -= tool.v_W;
    }
    // Each body's share: k = w0^2 / (N_a w_a + N_b w_b) bounds the sum over a body's
    // contacts of k * w by w0^2 (w: inverse effective mass at the contact, N: the body's
    // contact count), whatever the masses, lever arms or number of contacts.
    // Sleeping partners keep their share (a partner falling asleep must not stiffen the
    // contact either), but receive no force.
    const int bs = c.b >= 0 ? sphere_body_[c.b] : -1;
    const double na = count_max_[ba];
    const double nbb = bs >= 0 ? count_max_[bs] : 0.0;
    Eigen::Vector3d arm_s = arm_b;
    if (bs >= 0 && bb < 0) arm_s = p - motion[bs].p_WO;
    auto share = [&](const Eigen::Vector3d& dir) {
      double w = na * InverseMass(ba, arm_a, dir, motion);
      if (bs >= 0) w += nbb * InverseMass(bs, arm_s, dir, motion);
      return 1.0 / w;
    };
    const double m_share = share(c.n_W);
    const double vn = v_rel.dot(c.n_W);
    double fn = (w0 * w0 * c.depth - 2.0 * zeta * w0 * vn) * m_share;
    if (fn <= 0) continue;
    const bool is_tool = c.b == kTool;
    if (is_tool) fn = std::min(fn, params_.max_tool_force_n / na);
    Eigen::Vector3d f = fn * c.n_W;
    const Eigen::Vector3d vt = v_rel - vn * c.n_W;
    const double vt_norm = vt.norm();
    if (vt_norm > 1e-9) {
      const Eigen::Vector3d t = vt / vt_norm;
      const double mu = is_tool ? params_.tool_friction : params_.friction;
      const double limit = params_.limiter_gain * vt_norm * share(t) / dt_s;
      f -= std::min(mu * fn, limit) * t;
    }
    Eigen::Vector3d tau_roll = Eigen::Vector3d::Zero();
    const double w_norm = w_rel.norm();
    if (w_norm > 1e-9 && !is_tool) {
      double inv_i = na / bodies_[ba].inertia_diag_kgm2.minCoeff();
      if (bs >= 0) inv_i += nbb / bodies_[bs].inertia_diag_kgm2.minCoeff();
      const double limit = params_.limiter_gain * w_norm / (inv_i * dt_s);
      tau_roll = -std::min(params_.rolling_resistance * fn * ra, limit) / w_norm * w_rel;
    }
    BodyWrench& wa = (*wrench)[ba];
    wa.force_W += f;
    wa.torque_W += arm_a.cross(f) + tau_roll;
    if (bb >= 0) {
      BodyWrench& wb = (*wrench)[bb];
      wb.force_W -= f;
      wb.torque_W -= arm_b.cross(f) + tau_roll;
    }
  }
}

double SphereContactModel::CalcMaxPenetration(const std::vector<BodyMotion>& motion) const {
  std::vector<Eigen::Vector3d> p(sphere_r_.size());
  for (size_t s = 0; s < p.size(); ++s) {
    const BodyMotion& m = motion[sphere_body_[s]];
    p[s] = m.R_WO * sphere_p_O_[s] + m.p_WO;
  }
  double worst = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const double r = sphere_r_[i];
    worst = std::max({worst, r - p[i].z(), r - (p[i].x() + bin_.half_x_m),
                      r - (bin_.half_x_m - p[i].x()), r - (p[i].y() + bin_.half_y_m),
                      r - (bin_.half_y_m - p[i].y())});
    for (size_t j = i + 1; j < p.size(); ++j) {
      if (sphere_body_[i] == sphere_body_[j]) continue;
      worst = std::max(worst, r + sphere_r_[j] - (p[i] - p[j]).norm());
    }
  }
  return worst;
}

}  // namespace mqa::sim
