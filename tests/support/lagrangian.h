// Equations of motion of planar link chains, derived independently of MuJoCo
// from the kinetic and potential energy, as a reference for dynamics_test.cc.
//
// Coordinates: q1 is the absolute angle of link 1, q2..qn are relative angles,
// all about the world axis (0, -1, 0) of the MJCF hinges; link i's absolute
// angle is phi_i = q1 + ... + qi. Positions are (x, z) in the x-z plane.
// Equations: M(q) qdd + C(q, qd) qd + G(q) = tau. SI units throughout
// (kg, m, s, rad; M in kg m^2, C qd, G and bias in N m, energy in J).
#pragma once

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <utility>
#include <vector>

namespace gymsim::testing {

// One link: mass m [kg], inertia I about its centre of mass and the hinge
// axis [kg m^2], length l [m], centre of mass at distance a [m] from joint i
// along the link.
struct Link {
  double m, I, l, a;
};

// gymnast: q = 0 hangs straight down (links along -z);
// chain:   q = 0 stands upright (links along +z).
enum class Convention { kGymnast, kChain };

inline constexpr double kGravity = 9.81;  // [m/s^2], along -z

// Generic n-link chain from the Lagrangian L = T - V with
//   T = 1/2 sum_i (m_i |dp_i/dt|^2 + I_i w_i^2),  V = sum_i m_i g z_i,
// where p_i is link i's centre of mass and w_i = qd_1 + ... + qd_i.
class PlanarChain {
 public:
  PlanarChain(std::vector<Link> links, Convention convention, double g = kGravity)
      : links_(std::move(links)), sign_(convention == Convention::kGymnast ? 1.0 : -1.0), g_(g) {}

  int dof() const { return static_cast<int>(links_.size()); }

  // Unit vector along a link at absolute angle phi: rotating (0, 0, -1) by phi
  // about (0, -1, 0) gives (sin phi, -cos phi); rotating (0, 0, 1) gives
  // (-sin phi, cos phi). Returns (x, z), dimensionless.
  Eigen::Vector2d direction(double phi) const {
    return sign_ * Eigen::Vector2d(std::sin(phi), -std::cos(phi));
  }
  // d direction / d phi; its own derivative is -direction(phi).
  Eigen::Vector2d direction_derivative(double phi) const {
    return sign_ * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  }

  // Absolute angles phi_i = q_1 + ... + q_i [rad].
  Eigen::VectorXd absolute_angles(const Eigen::VectorXd& q) const {
    Eigen::VectorXd phi(dof());
    double sum = 0.0;
    for (int i = 0; i < dof(); ++i) phi(i) = sum += q(i);
    return phi;
  }

  // Centre of mass of link i (0-based), p_i = sum_{j<i} l_j u_j + a_i u_i [m].
  Eigen::Vector2d com_position(const Eigen::VectorXd& q, int i) const {
    const Eigen::VectorXd phi = absolute_angles(q);
    Eigen::Vector2d p = links_[i].a * direction(phi(i));
    for (int j = 0; j < i; ++j) p += links_[j].l * direction(phi(j));
    return p;
  }

  // J_i = dp_i/dq, 2 x n [m/rad]: column k = sum_{k<=j<i} l_j v_j + a_i v_i
  // (zero for k > i), since phi_j depends on q_k iff k <= j.
  Eigen::MatrixXd com_jacobian(const Eigen::VectorXd& q, int i) const {
    const Eigen::VectorXd phi = absolute_angles(q);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, dof());
    for (int c = 0; c <= i; ++c) {
      Eigen::Vector2d col = links_[i].a * direction_derivative(phi(i));
      for (int j = c; j < i; ++j) col += links_[j].l * direction_derivative(phi(j));
      J.col(c) = col;
    }
    return J;
  }

  // dJ_i/dq_k, 2 x n [m/rad^2]: column c = -(sum_{max(c,k)<=j<i} l_j u_j + a_i u_i),
  // zero when max(c, k) > i (dv/dphi = -u).
  Eigen::MatrixXd com_jacobian_derivative(const Eigen::VectorXd& q, int i, int k) const {
    const Eigen::VectorXd phi = absolute_angles(q);
    Eigen::MatrixXd dJ = Eigen::MatrixXd::Zero(2, dof());
    for (int c = 0; c <= i; ++c) {
      const int from = c > k ? c : k;
      if (from > i) continue;
      Eigen::Vector2d col = -links_[i].a * direction(phi(i));
      for (int j = from; j < i; ++j) col -= links_[j].l * direction(phi(j));
      dJ.col(c) = col;
    }
    return dJ;
  }

  // Angular-velocity row of link i: w_i = omega_row(i) * qd (ones up to i).
  Eigen::RowVectorXd omega_row(int i) const {
    Eigen::RowVectorXd w = Eigen::RowVectorXd::Zero(dof());
    w.head(i + 1).setOnes();
    return w;
  }

  // M(q) = sum_i m_i J_i^T J_i + I_i w_i^T w_i, n x n [kg m^2].
  Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& q) const {
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(dof(), dof());
    for (int i = 0; i < dof(); ++i) {
      const Eigen::MatrixXd J = com_jacobian(q, i);
      const Eigen::RowVectorXd w = omega_row(i);
      M += links_[i].m * J.transpose() * J + links_[i].I * w.transpose() * w;
    }
    return M;
  }

  // Analytic dM/dq_k = sum_i m_i (dJ_i^T J_i + J_i^T dJ_i), n x n [kg m^2/rad]
  // (the w_i rows are constant).
  Eigen::MatrixXd mass_matrix_derivative(const Eigen::VectorXd& q, int k) const {
    Eigen::MatrixXd dM = Eigen::MatrixXd::Zero(dof(), dof());
    for (int i = 0; i < dof(); ++i) {
      const Eigen::MatrixXd J = com_jacobian(q, i);
      const Eigen::MatrixXd dJ = com_jacobian_derivative(q, i, k);
      const Eigen::MatrixXd JtdJ = J.transpose() * dJ;
      dM += links_[i].m * (JtdJ + JtdJ.transpose());
    }
    return dM;
  }

  // Coriolis/centrifugal matrix from the Christoffel symbols of the first kind,
  // C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k, n x n [kg m^2/s].
  Eigen::MatrixXd coriolis_matrix(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
    std::vector<Eigen::MatrixXd> dM;
    for (int k = 0; k < dof(); ++k) dM.push_back(mass_matrix_derivative(q, k));
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(dof(), dof());
    for (int i = 0; i < dof(); ++i)
      for (int j = 0; j < dof(); ++j)
        for (int k = 0; k < dof(); ++k)
          C(i, j) += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd(k);
    return C;
  }

  // G(q) = dV/dq = sum_i m_i g (dz_i/dq) [N m].
  Eigen::VectorXd gravity(const Eigen::VectorXd& q) const {
    Eigen::VectorXd G = Eigen::VectorXd::Zero(dof());
    for (int i = 0; i < dof(); ++i) G += links_[i].m * g_ * com_jacobian(q, i).row(1).transpose();
    return G;
  }

  // bias = C(q, qd) qd + G(q) [N m]: what MuJoCo calls qfrc_bias.
  Eigen::VectorXd bias(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
    return coriolis_matrix(q, qd) * qd + gravity(q);
  }

  // T = 1/2 qd^T M qd [J].
  double kinetic_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
    return 0.5 * qd.dot(mass_matrix(q) * qd);
  }
  // V = sum_i m_i g z_i [J], zero at the height of joint 1 (the world origin).
  double potential_energy(const Eigen::VectorXd& q) const {
    double V = 0.0;
    for (int i = 0; i < dof(); ++i) V += links_[i].m * g_ * com_position(q, i)(1);
    return V;
  }
  // T + V [J].
  double energy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
    return kinetic_energy(q, qd) + potential_energy(q);
  }

 private:
  std::vector<Link> links_;
  double sign_;  // +1 gymnast, -1 chain: direction() = sign_ (sin phi, -cos phi)
  double g_;
};

// Paper 1 (Liu, Yan, Yamaura 2014), eq. (1), three-link gymnast (gymnast
// convention): M(q) qdd + C(q, qd) + G(q) = tau, with C already the vector
// of Coriolis/centrifugal torques. M [kg m^2], C and G [N m].
struct Paper1Terms {
  Eigen::Matrix3d M;
  Eigen::Vector3d C;
  Eigen::Vector3d G;
};

inline Paper1Terms paper1_eq1(const std::array<Link, 3>& L, const Eigen::Vector3d& q,
                              const Eigen::Vector3d& qd, double g = kGravity) {
  const double m1 = L[0].m, m2 = L[1].m, m3 = L[2].m;
  const double l1 = L[0].l, l2 = L[1].l;
  const double a1 = L[0].a, a2 = L[1].a, a3 = L[2].a;
  const double r1 = L[0].I + m1 * a1 * a1 + (m2 + m3) * l1 * l1;
  const double r2 = L[1].I + m2 * a2 * a2 + m3 * l2 * l2;
  const double r3 = L[2].I + m3 * a3 * a3;
  const double s1 = m2 * l1 * a2, s2 = m3 * l1 * l2, s3 = m3 * l2 * a3, s4 = m3 * l1 * a3;
  const double g1 = g * (m1 * a1 + (m2 + m3) * l1), g2 = g * (m2 * a2 + m3 * l2), g3 = g * m3 * a3;

  const double c2 = std::cos(q(1)), c3 = std::cos(q(2)), c23 = std::cos(q(1) + q(2));
  const double S2 = std::sin(q(1)), S3 = std::sin(q(2)), S23 = std::sin(q(1) + q(2));
  const double d1 = qd(0), d2 = qd(1), d3 = qd(2);

  Paper1Terms t;
  t.M(0, 0) = r1 + r2 + r3 + 2 * (s1 + s2) * c2 + 2 * s3 * c3 + 2 * s4 * c23;
  t.M(0, 1) = r2 + r3 + (s1 + s2) * c2 + 2 * s3 * c3 + s4 * c23;
  t.M(0, 2) = r3 + s3 * c3 + s4 * c23;
  t.M(1, 1) = r2 + r3 + 2 * s3 * c3;
  t.M(1, 2) = r3 + s3 * c3;
  t.M(2, 2) = r3;
  t.M(1, 0) = t.M(0, 1);
  t.M(2, 0) = t.M(0, 2);
  t.M(2, 1) = t.M(1, 2);

  // C_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) qd_j qd_k, worked out by hand
  // from the M above (only dM/dq2 and dM/dq3 are non-zero). The result agrees
  // term by term with C1, C2, C3 as printed (in the transcription we were
  // given): no printed term disagrees in sign, factor or argument.
  t.C(0) = -(2 * d1 * d2 + d2 * d2) * (s1 + s2) * S2 -
           (2 * d1 * d3 + 2 * d2 * d3 + d3 * d3) * s3 * S3 -
           (d2 * d2 + d3 * d3 + 2 * d1 * d2 + 2 * d2 * d3 + 2 * d1 * d3) * s4 * S23;
  t.C(1) = d1 * d1 * ((s1 + s2) * S2 + s4 * S23) - (2 * d1 * d3 + 2 * d2 * d3 + d3 * d3) * s3 * S3;
  t.C(2) = d1 * d1 * (s4 * S23 + s3 * S3) + (2 * d1 * d2 + d2 * d2) * s3 * S3;

  const double S1 = std::sin(q(0)), S12 = std::sin(q(0) + q(1)),
               S123 = std::sin(q(0) + q(1) + q(2));
  t.G(0) = g1 * S1 + g2 * S12 + g3 * S123;
  t.G(1) = g2 * S12 + g3 * S123;
  t.G(2) = g3 * S123;
  return t;
}

// Paper 2 (Zikmund), Example 1: the Acrobot with point masses at the link
// ends (chain convention, a = l, I = 0): D(q) qdd + C(q, qd) qd + G(q) = tau.
// D [kg m^2], C [kg m^2/s] (a matrix, multiply by qd), G [N m].
struct Paper2Example1Terms {
  Eigen::Matrix2d D;
  Eigen::Matrix2d C;
  Eigen::Vector2d G;
};

inline Paper2Example1Terms paper2_example1(double m1, double m2, double l1, double l2,
                                           const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                                           double g = kGravity) {
  const double t1 = (m1 + m2) * l1 * l1, t2 = m2 * l2 * l2, t3 = m2 * l1 * l2;
  const double t4 = (m1 + m2) * l1, t5 = m2 * l2;
  const double c2 = std::cos(q(1)), S2 = std::sin(q(1));
  Paper2Example1Terms t;
  t.D << t1 + t2 + 2 * t3 * c2, t2 + t3 * c2,  //
      t2 + t3 * c2, t2;
  t.C << -t3 * S2 * qd(1), -t3 * S2 * (qd(0) + qd(1)),  //
      t3 * S2 * qd(0), 0.0;
  t.G << -t4 * g * std::sin(q(0)) - t5 * g * std::sin(q(0) + q(1)),  //
      -t5 * g * std::sin(q(0) + q(1));
  return t;
}

}  // namespace gymsim::testing
