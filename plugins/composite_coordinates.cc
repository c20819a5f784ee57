#include "plugins/composite_coordinates.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace gymsim {
namespace {

// 8-point Gauss-Legendre nodes and weights on [-1, 1]
constexpr std::array<double, 4> kNodes = {0.1834346424956498, 0.5255324099163290,
                                          0.7966664774136267, 0.9602898564975363};
constexpr std::array<double, 4> kWeights = {0.3626837833783620, 0.3137066458778873,
                                            0.2223810344533745, 0.1012285362903763};
constexpr double kPanel = 0.5;      // widest quadrature panel [rad]
constexpr double kBetaStep = 1e-5;  // central-difference step for eq. (12) [rad]

}  // namespace

CompositeCoordinates::CompositeCoordinates(const mjModel* m)
    : m_(copy_model(m)), d_(make_data(m_.get())), chain_(inspect_chain(m_.get())) {
  const Eigen::Vector3d g(m_->opt.gravity[0], m_->opt.gravity[1], m_->opt.gravity[2]);
  if (!(g.norm() > 0)) throw std::invalid_argument("composite control needs gravity");
  g_ = g.norm();
  up_ = -g / g_;
  e_ = up_.cross(chain_.axis.normalized());
  mass_ = m_->body_subtreemass[1];
  h_scale_ = g_ * mass_ * chain_.reach;
  dense_.resize(static_cast<size_t>(chain_.n) * chain_.n);
  jac_.resize(3 * static_cast<size_t>(chain_.n));
}

void CompositeCoordinates::set_position(const Eigen::VectorXd& q) {
  if (q.size() != chain_.n) throw std::invalid_argument("composite: q has the wrong size");
  for (int i = 0; i < chain_.n; ++i) d_->qpos[i] = q[i];
}

CompositeValues CompositeCoordinates::evaluate(const Eigen::VectorXd& q,
                                               const Eigen::VectorXd& qd) {
  const int n = chain_.n;
  set_position(q);
  if (qd.size() != n) throw std::invalid_argument("composite: qd has the wrong size");
  for (int i = 0; i < n; ++i) d_->qvel[i] = qd[i];
  for (int a = 0; a < m_->nu; ++a) d_->ctrl[a] = 0;
  mj_forward(m_.get(), d_.get());

  CompositeValues v;
  // mass matrix and bias forces
  mj_fullM(m_.get(), dense_.data(), d_->qM);
  v.M = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      dense_.data(), n, n);
  v.bias = Eigen::Map<const Eigen::VectorXd>(d_->qfrc_bias, n);

  // gravity torques G_k = g M_k e.(P_k - c_k): joint k sits on body k + 1
  v.G.resize(n);
  for (int k = 0; k < n; ++k) {
    const int b = m_->jnt_bodyid[k];
    const Eigen::Map<const Eigen::Vector3d> P(d_->subtree_com + 3 * b);
    const Eigen::Map<const Eigen::Vector3d> c(d_->xanchor + 3 * k);
    v.G[k] = g_ * m_->body_subtreemass[b] * e_.dot(P - c);
  }

  // dG1/dq = g M_tot e.J_com (MuJoCo's subtree centre-of-mass Jacobian of link 1)
  v.dG1 = g_ * mass_ * horizontal_jacobian_row();

  v.sigma = v.M.row(0).dot(qd);
  v.sigma_d = -v.G[0];
  v.sigma_dd = -v.dG1.dot(qd);

  // -qd^T (d2 G1/dq2) qd = sum_k G_k (Omega_k^2 - Omega_{k-1}^2)
  double omega_prev = 0, omega = 0;
  v.quadratic = 0;
  for (int k = 0; k < n; ++k) {
    omega += qd[k];
    v.quadratic += v.G[k] * (omega * omega - omega_prev * omega_prev);
    omega_prev = omega;
  }

  // sigma''' = alpha tau + beta, from qdd = M^-1 (B tau - bias)
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(v.M);
  const Eigen::VectorXd Minv_dG1 = ldlt.solve(v.dG1.transpose());  // M symmetric
  v.alpha.resize(m_->nu);
  for (int a = 0; a < m_->nu; ++a) {
    const int joint = m_->actuator_trnid[2 * a];
    v.alpha[a] = -Minv_dG1[m_->jnt_dofadr[joint]] * m_->actuator_gear[6 * a];
  }
  v.beta = v.quadratic + Minv_dG1.dot(v.bias);

  // collocated form (eq. 6, 51): qdd_1 = -(sum_k d1k v_k + bias1)/d11
  v.h.resize(n);
  v.h[0] = v.quadratic + v.dG1[0] * v.bias[0] / v.M(0, 0);
  for (int k = 1; k < n; ++k) v.h[k] = v.dG1[0] * v.M(0, k) / v.M(0, 0) - v.dG1[k];
  return v;
}

const std::vector<mjtNum>& CompositeCoordinates::mass_matrix(const Eigen::VectorXd& q, int center,
                                                             double angle) {
  for (int i = 0; i < chain_.n; ++i) d_->qpos[i] = i == center ? angle : q[i];
  mj_kinematics(m_.get(), d_.get());
  mj_comPos(m_.get(), d_.get());
  mj_crb(m_.get(), d_.get());
  mj_fullM(m_.get(), dense_.data(), d_->qM);
  return dense_;  // row-major: row 0 is d11, d12, ..., d1n
}

double CompositeCoordinates::integrand(const Eigen::VectorXd& q, int center, double angle) {
  const std::vector<mjtNum>& M = mass_matrix(q, center, angle);
  return M[center] / M[0];
}

double CompositeCoordinates::integral(const Eigen::VectorXd& q, int center) {
  // the integrand is 2 pi-periodic in q_c: whole turns count as multiples of one turn's
  // integral, so the cost stays bounded however far q_c has wound up
  auto gauss = [&](double from, double to) {
    const int panels = std::max(1, static_cast<int>(std::ceil(std::abs(to - from) / kPanel)));
    const double width = (to - from) / panels, half = 0.5 * width;
    double sum = 0;
    for (int p = 0; p < panels; ++p) {
      const double mid = from + (p + 0.5) * width;
      for (size_t i = 0; i < kNodes.size(); ++i) {
        sum += kWeights[i] * half *
               (integrand(q, center, mid - half * kNodes[i]) +
                integrand(q, center, mid + half * kNodes[i]));
      }
    }
    return sum;
  };
  const double end = q[center];
  if (!std::isfinite(end)) return end;
  if (std::abs(end) <= 2 * M_PI) return gauss(0, end);
  const double turns = std::trunc(end / (2 * M_PI));
  return turns * gauss(0, 2 * M_PI) + gauss(0, end - turns * 2 * M_PI);
}

double CompositeCoordinates::p(const Eigen::VectorXd& q, int center) {
  if (center < 1 || center >= chain_.n)
    throw std::invalid_argument("composite: the centre joint must be in [1, n-1]");
  set_position(q);
  return q[0] + integral(q, center);
}

Eigen::VectorXd CompositeCoordinates::p_rate_coefficients(const Eigen::VectorXd& q, int center) {
  const int n = chain_.n;
  if (center < 1 || center >= n)
    throw std::invalid_argument("composite: the centre joint must be in [1, n-1]");
  set_position(q);
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(n);
  for (int k = 1; k < n; ++k) {
    if (k == center) continue;
    Eigen::VectorXd a = q, b = q;
    a[k] += kBetaStep;
    b[k] -= kBetaStep;
    const double derivative = (integral(a, center) - integral(b, center)) / (2 * kBetaStep);
    const std::vector<mjtNum>& M = mass_matrix(q, center, q[center]);
    beta[k] = derivative - M[k] / M[0];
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
  return horizontal_jacobian_row();
}

Eigen::RowVectorXd CompositeCoordinates::horizontal_jacobian_row() {
  const int n = chain_.n;
  mj_jacSubtreeCom(m_.get(), d_.get(), jac_.data(), m_->jnt_bodyid[0]);  // 3 x n, row-major
  Eigen::RowVectorXd row(n);
  for (int k = 0; k < n; ++k)
    row[k] = e_[0] * jac_[k] + e_[1] * jac_[n + k] + e_[2] * jac_[2 * n + k];
  return row;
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
  // polish by Newton on the offset (d offset/d q1 = -up.r, about -|r| at the balance)
  for (int it = 0; it < 3; ++it) {
    const double x = com_offset(q);
    const double dx = com_offset_jacobian(q)[0];
    if (dx != 0) q[0] -= x / dx;
  }
  q[0] = chain_.top_angle + std::remainder(q[0] - chain_.top_angle, 2 * M_PI);
  set_position(q);
  mj_kinematics(m_.get(), d_.get());
  mj_comPos(m_.get(), d_.get());
  const Eigen::Vector3d r2 = Eigen::Map<const Eigen::Vector3d>(d_->subtree_com + 3 * b) -
                             Eigen::Map<const Eigen::Vector3d>(d_->xanchor);
  if (!(up_.dot(r2) > 0) || std::abs(e_.dot(r2)) > 1e-9 * chain_.reach) {
    throw std::invalid_argument(
        "composite: no inverted posture with the centre of mass over the pivot for these joint "
        "angles (the centre of mass coincides with the pivot)");
  }
  return q;
}

}  // namespace gymsim
