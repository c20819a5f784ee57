#include "plugins/control/composite/composite_coordinates.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "plugins/base/field_error.h"

namespace gymsim {
namespace {

constexpr double kBetaStep = 1e-5;  // central-difference step for eq. (12) [rad]

// the antiderivative of 1/(a + r cos y) (a > |r|) that is continuous in y for every y:
//   F(y) = y/s - (2/s) atan(kappa sin y / (1 + kappa cos y)),  s = sqrt(a^2 - r^2),
//   kappa = r/(a + s), |kappa| < 1, so the denominator stays positive and F' = 1/(a + r cos y)
double cosine_antiderivative(double a, double r, double y) {
  const double s = std::sqrt((a - r) * (a + r));
  const double kappa = r / (a + s);
  return (y - 2 * std::atan(kappa * std::sin(y) / (1 + kappa * std::cos(y)))) / s;
}

}  // namespace

CompositeCoordinates::CompositeCoordinates(const mjModel* m)
    : m_(copy_model(m)), d_(make_data(m_.get())), chain_(inspect_chain(m_.get())) {
  const Eigen::Vector3d g(m_->opt.gravity[0], m_->opt.gravity[1], m_->opt.gravity[2]);
  if (!(g.norm() > 0)) throw std::invalid_argument("composite control needs gravity");
  g_ = g.norm();
  up_ = -g / g_;
  e_ = up_.cross(chain_.axis.normalized());
  mass_ = m_->body_subtreemass[1];
  const bool passive = !(m_->opt.disableflags & mjDSBL_PASSIVE);
  stiffness_ = passive ? m_->jnt_stiffness[0] : 0.0;
  spring_ref_ = m_->qpos_spring[0];
  damping_ = passive ? m_->dof_damping[0] : 0.0;
  h_scale_ = g_ * mass_ * chain_.reach;
  dense_.resize(static_cast<size_t>(chain_.n) * chain_.n);
}

void CompositeCoordinates::set_position(const Eigen::VectorXd& q) {
  if (q.size() != chain_.n) throw std::invalid_argument("composite: q has the wrong size");
  for (int i = 0; i < chain_.n; ++i) d_->qpos[i] = q[i];
}

CompositeValues CompositeCoordinates::evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                               int center) {
  if (qd.size() != chain_.n) throw std::invalid_argument("composite: qd has the wrong size");
  position_stages(q);
  // the velocity stage of mj_forward that the bias forces need (no actuation, no constraints)
  for (int i = 0; i < chain_.n; ++i) d_->qvel[i] = qd[i];
  mj_comVel(m_.get(), d_.get());
  mj_passive(m_.get(), d_.get());
  mj_rne(m_.get(), d_.get(), 0, d_->qfrc_bias);
  return evaluate(*d_, q, center);
}

void CompositeCoordinates::gravity_rows(const mjData& at, Eigen::VectorXd& G,
                                        Eigen::RowVectorXd& dG1) const {
  // G_k = g M_k e.(P_k - c_k) and, since turning joint k moves P_1 by (M_k/M_tot) a x (P_k - c_k)
  // and e.(a x w) = -up.w, dG1/dq_k = -g M_k up.(P_k - c_k); joint k sits on body k + 1
  const int n = chain_.n;
  G.resize(n);
  dG1.resize(n);
  for (int k = 0; k < n; ++k) {
    const int b = m_->jnt_bodyid[k];
    const Eigen::Vector3d r = Eigen::Map<const Eigen::Vector3d>(at.subtree_com + 3 * b) -
                              Eigen::Map<const Eigen::Vector3d>(at.xanchor + 3 * k);
    G[k] = g_ * m_->body_subtreemass[b] * e_.dot(r);
    dG1[k] = -g_ * m_->body_subtreemass[b] * up_.dot(r);
  }
}

CompositeValues CompositeCoordinates::evaluate(const mjData& at, const Eigen::VectorXd& q,
                                               int center) {
  const int n = chain_.n;
  if (center != 0) check_center(center);
  if (q.size() != n) throw std::invalid_argument("composite: q has the wrong size");
  const Eigen::Map<const Eigen::VectorXd> qd(at.qvel, n);

  CompositeValues v;
  // mass matrix (armature included) and every force but inertia and the motors
  mj_fullM(m_.get(), dense_.data(), at.qM);
  v.M = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      dense_.data(), n, n);
  v.bias = Eigen::Map<const Eigen::VectorXd>(at.qfrc_bias, n) -
           Eigen::Map<const Eigen::VectorXd>(at.qfrc_passive, n);
  if (center != 0) v.p = q[0] + integral(at, v.M(0, 0), v.M(0, center), center, q[center]);
  gravity_rows(at, v.G, v.dG1);

  // the pivot's spring joins gravity in G~1 = G1 + k1 (q1 - q1_ref) (the simulated q1: a spring
  // is not 2 pi-periodic); its damping moves into sigma_b = sigma + b1 q1 (see the header)
  const double spring = stiffness_ * (at.qpos[0] - spring_ref_);
  Eigen::RowVectorXd dG = v.dG1;
  dG[0] += stiffness_;
  v.sigma = v.M.row(0).dot(qd);
  v.sigma_d = -(v.G[0] + spring);
  v.sigma_dd = -dG.dot(qd);

  // -qd^T (d2 G1/dq2) qd = sum_k G_k (Omega_k^2 - Omega_{k-1}^2) (the spring is linear)
  double omega_prev = 0, omega = 0;
  v.quadratic = 0;
  for (int k = 0; k < n; ++k) {
    omega += qd[k];
    v.quadratic += v.G[k] * (omega * omega - omega_prev * omega_prev);
    omega_prev = omega;
  }

  // the third derivative of sigma_b = alpha tau + beta, from qdd = M^-1 (B tau - bias)
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(v.M);
  const Eigen::VectorXd Minv_dG = ldlt.solve(dG.transpose());  // M symmetric
  v.alpha = -Minv_dG.tail(n - 1).transpose();
  v.beta = v.quadratic + Minv_dG.dot(v.bias);

  // collocated form (eq. 6, 51): qdd_1 = -(sum_k d1k v_k + bias1)/d11
  v.h.resize(n);
  v.h[0] = v.quadratic + dG[0] * v.bias[0] / v.M(0, 0);
  for (int k = 1; k < n; ++k) v.h[k] = dG[0] * v.M(0, k) / v.M(0, 0) - dG[k];
  return v;
}

void CompositeCoordinates::check_center(int center) const {
  if (center < 1 || center >= chain_.n) throw FieldError("center", "must be in [1, n-1]");
}

void CompositeCoordinates::position_stages(const Eigen::VectorXd& q) {
  set_position(q);
  mj_kinematics(m_.get(), d_.get());
  mj_comPos(m_.get(), d_.get());
  mj_crb(m_.get(), d_.get());
  mj_fullM(m_.get(), dense_.data(), d_->qM);
}

double CompositeCoordinates::integral(const mjData& at, double d11, double d1c, int center,
                                      double qc) const {
  // Turning q_c by y (the other joints held) rotates the links from c outwards about the
  // anchor c_c of joint c. With u = (c_c - c_1) and v = (P_c - c_c) projected on the plane of
  // motion (a the hinge axis) and W(y) = M_c u.R(y)v = M_c (u.v cos y + u.(a x v) sin y), row 0
  // of the mass matrix is (d1k = sum over links j >= k of a'I_j a + m_j (r_j - c_1).(r_j - c_k))
  //   d11(y) = A + 2 W(y),   d1c(y) = B + W(y),   A = d11 - 2 W(0), B = d1c - W(0),
  // so d1c/d11 = 1/2 + (B - A/2)/(A + r cos(y - phi)) with r cos(y - phi) = 2 W(y), and the
  // integral over q_c from 0 has the closed form of cosine_antiderivative (d11 > 0 for
  // every y, so A > |r|). Exact for any chain of parallel hinges; whole turns need no care.
  const Eigen::Vector3d a = chain_.axis.normalized();
  auto planar = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return x - a.dot(x) * a; };
  const int b = m_->jnt_bodyid[center];
  const Eigen::Map<const Eigen::Vector3d> c1(at.xanchor), cc(at.xanchor + 3 * center);
  const Eigen::Map<const Eigen::Vector3d> Pc(at.subtree_com + 3 * b);
  const Eigen::Vector3d u = planar(cc - c1), v = planar(Pc - cc);
  const double mc = m_->body_subtreemass[b];
  const double w_cos = mc * u.dot(v), w_sin = mc * u.dot(a.cross(v));
  const double A = d11 - 2 * w_cos, B = d1c - w_cos;
  const double r = 2 * std::hypot(w_cos, w_sin), phi = std::atan2(w_sin, w_cos);
  // y = x - q_c runs from -q_c to 0 as x runs from 0 to q_c
  return 0.5 * qc + (B - 0.5 * A) * (cosine_antiderivative(A, r, -phi) -
                                     cosine_antiderivative(A, r, -qc - phi));
}

double CompositeCoordinates::p(const Eigen::VectorXd& q, int center) {
  check_center(center);
  position_stages(q);
  return q[0] + integral(*d_, dense_[0], dense_[center], center, q[center]);
}

Eigen::VectorXd CompositeCoordinates::p_rate_coefficients(const Eigen::VectorXd& q, int center) {
  const int n = chain_.n;
  check_center(center);
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(n);
  for (int k = 1; k < n; ++k) {
    if (k == center) continue;
    Eigen::VectorXd shifted = q;
    shifted[k] = q[k] + kBetaStep;
    position_stages(shifted);
    const double above = integral(*d_, dense_[0], dense_[center], center, q[center]);
    shifted[k] = q[k] - kBetaStep;
    position_stages(shifted);
    const double below = integral(*d_, dense_[0], dense_[center], center, q[center]);
    position_stages(q);
    beta[k] = (above - below) / (2 * kBetaStep) - dense_[k] / dense_[0];
  }
  return beta;
}

double CompositeCoordinates::com_offset(const Eigen::VectorXd& q) {
  set_position(q);
  mj_kinematics(m_.get(), d_.get());
  mj_comPos(m_.get(), d_.get());
  const int b = m_->jnt_bodyid[0];
  const Eigen::Map<const Eigen::Vector3d> P(d_->subtree_com + 3 * b);
  const Eigen::Map<const Eigen::Vector3d> c(d_->xanchor);
  return e_.dot(P - c);
}

Eigen::RowVectorXd CompositeCoordinates::com_offset_jacobian(const Eigen::VectorXd& q) {
  set_position(q);
  mj_kinematics(m_.get(), d_.get());
  mj_comPos(m_.get(), d_.get());
  Eigen::VectorXd G;
  Eigen::RowVectorXd dG1;
  gravity_rows(*d_, G, dG1);
  return dG1 / (g_ * mass_);
}

Eigen::VectorXd CompositeCoordinates::balanced_posture(const Eigen::VectorXd& joints) {
  const int n = chain_.n;
  if (joints.size() != n - 1)
    throw std::invalid_argument("composite: a posture needs n - 1 joint angles");
  Eigen::VectorXd q(n);
  q << chain_.top_angle, joints;
  // rotating the chain by d about the axis a takes e to e cos d + up sin d, so the centre of
  // mass at angle psi = atan2(e.r, up.r) from up comes over the pivot for d = psi
  set_position(q);
  mj_kinematics(m_.get(), d_.get());
  mj_comPos(m_.get(), d_.get());
  const int b = m_->jnt_bodyid[0];
  const Eigen::Vector3d r = Eigen::Map<const Eigen::Vector3d>(d_->subtree_com + 3 * b) -
                            Eigen::Map<const Eigen::Vector3d>(d_->xanchor);
  q[0] += std::atan2(e_.dot(r), up_.dot(r));
  // polish by Newton on G~1/(g M) = offset + k1 (q1 - q1_ref)/(g M) (d/dq1 about -|r| + k1/(g M))
  auto balance = [&](const Eigen::VectorXd& x) {
    return com_offset(x) + stiffness_ * (x[0] - spring_ref_) / (g_ * mass_);
  };
  for (int it = 0; it < 3; ++it) {
    const double x = balance(q);
    const double dx = com_offset_jacobian(q)[0] + stiffness_ / (g_ * mass_);
    if (dx != 0) q[0] -= x / dx;
  }
  if (stiffness_ == 0) q[0] = chain_.top_angle + std::remainder(q[0] - chain_.top_angle, 2 * M_PI);
  set_position(q);
  mj_kinematics(m_.get(), d_.get());
  mj_comPos(m_.get(), d_.get());
  const Eigen::Vector3d r2 = Eigen::Map<const Eigen::Vector3d>(d_->subtree_com + 3 * b) -
                             Eigen::Map<const Eigen::Vector3d>(d_->xanchor);
  if (!(up_.dot(r2) > 0) || std::abs(balance(q)) > 1e-9 * chain_.reach) {
    throw std::invalid_argument(
        "composite: no inverted posture with the centre of mass over the pivot for these joint "
        "angles (the centre of mass coincides with the pivot, or the pivot's spring holds it "
        "away)");
  }
  return q;
}

}  // namespace gymsim
