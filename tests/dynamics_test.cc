// MuJoCo's mass matrix, bias forces and energy against the independent
// derivations in tests/support/lagrangian.h (energy method, paper 1 eq. (1), paper 2
// Example 1), at random states.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "plugins/mujoco/mujoco_handles.h"
#include "tests/support/lagrangian.h"

namespace gymsim {
namespace {

using testing::Convention;
using testing::Link;
using testing::PlanarChain;

constexpr int kStates = 200;  // random states per comparison (>= 100)

// The link tables, typed in from the papers (not read from the MJCF).
const std::array<Link, 3> kGrm1{{{6.06, 0.193, 0.593, 0.299},  // paper 1, Table 1
                                 {33.4, 1.80, 0.602, 0.245},
                                 {20.7, 1.56, 0.879, 0.377}}};
const std::array<Link, 3> kGrm2{{{5.4, 0.15, 0.58, 0.31},  // paper 1, Table 3
                                 {29.5, 1.93, 0.50, 0.20},
                                 {18.5, 1.03, 0.79, 0.33}}};
const std::vector<Link> kAcrobot{{1, 0, 1, 1}, {1, 0, 1, 1}};  // paper 2, Example 1
const Link kRod{1, 1.0 / 48, 0.5, 0.25};                       // m l^2 / 12
const std::vector<Link> kChain4{kRod, kRod, kRod, kRod};

std::string model_file(const char* name) { return std::string(GYMSIM_MODELS_DIR) + "/" + name; }

// Angles uniform in [-pi, pi] rad, velocities uniform in [-10, 10] rad/s.
class RandomStates {
 public:
  explicit RandomStates(unsigned seed) : rng_(seed) {}
  Eigen::VectorXd angles(int n) { return draw(n, M_PI); }
  Eigen::VectorXd velocities(int n) { return draw(n, 10.0); }

 private:
  Eigen::VectorXd draw(int n, double bound) {
    std::uniform_real_distribution<double> u(-bound, bound);
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x(i) = u(rng_);
    return x;
  }
  std::mt19937 rng_;
};

// What MuJoCo computes at one state.
struct MujocoTerms {
  Eigen::MatrixXd M;     // dense mass matrix [kg m^2]
  Eigen::VectorXd bias;  // qfrc_bias = C qd + G [N m]
  double energy;         // potential + kinetic [J]
  Eigen::MatrixXd com;   // 2 x nbody-1: (x, z) of each link's centre of mass [m]
};

class Mujoco {
 public:
  explicit Mujoco(const char* name) : m_(load_model(model_file(name))), d_(make_data(m_.get())) {
    // In MuJoCo 2.2.2 mj_energyPos/mj_energyVel leave energy[] at 0 unless
    // this flag is set; it changes nothing else. (Our own model copy only.)
    m_->opt.enableflags |= mjENBL_ENERGY;
  }
  int nv() const { return m_->nv; }

  MujocoTerms at(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    const int n = m_->nv;
    for (int i = 0; i < n; ++i) {
      d_->qpos[i] = q(i);
      d_->qvel[i] = qd(i);
    }
    for (int i = 0; i < m_->nu; ++i) d_->ctrl[i] = 0;
    mj_forward(m_.get(), d_.get());
    mj_energyPos(m_.get(), d_.get());
    mj_energyVel(m_.get(), d_.get());

    MujocoTerms t;
    std::vector<mjtNum> dense(static_cast<size_t>(n * n));
    mj_fullM(m_.get(), dense.data(), d_->qM);
    t.M = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        dense.data(), n, n);
    t.bias = Eigen::Map<Eigen::VectorXd>(d_->qfrc_bias, n);
    t.energy = d_->energy[0] + d_->energy[1];
    t.com.resize(2, m_->nbody - 1);
    for (int b = 1; b < m_->nbody; ++b) {
      t.com(0, b - 1) = d_->xipos[3 * b + 0];
      t.com(1, b - 1) = d_->xipos[3 * b + 2];
      EXPECT_EQ(d_->xipos[3 * b + 1], 0.0);  // planar: nothing leaves the x-z plane
    }
    return t;
  }

 private:
  ModelPtr m_;
  DataPtr d_;
};

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double scale) {
  return (a - b).norm() / scale;
}

// Records and prints the worst error of one comparison (relative unless marked [m]).
void report(const char* what, double worst) {
  std::printf("  max error %-58s %.3e\n", what, worst);
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", worst);
  ::testing::Test::RecordProperty(what, text);
}

// Tolerances. M and G are closed-form sums of a few dozen products of O(1)
// numbers, computed in double by different formulas (MuJoCo's composite rigid
// body / RNE vs. ours), so they differ by O(10) eps ~ 1e-15; 1e-10 leaves room
// for that and for the MJCF's 15-16 digit literals (1/48 is written
// 0.0208333333333333, 1.6e-15 relative). The condition of M does not enter:
// nothing is solved, we only compare M and bias forward.
constexpr double kTolMujoco = 1e-10;
// Two derivations of our own in double, same inputs: only rounding, O(10) eps.
constexpr double kTolDerivations = 1e-12;

// Bias error is divided by ||bias_ref|| + ||G_ref||: C qd and G can cancel to
// ~0 while each is O(100) N m, and the rounding scales with the terms, not the sum.
double bias_scale(const Eigen::VectorXd& bias_ref, const Eigen::VectorXd& G_ref) {
  return bias_ref.norm() + G_ref.norm();
}

// Sign convention check: our p_i(q) against MuJoCo's xipos. Positions are
// O(1) m computed by a few rotations, so 1e-12 m is rounding only.
void check_com(const char* name, const PlanarChain& chain, unsigned seed) {
  Mujoco mj(name);
  RandomStates rs(seed);
  double worst = 0;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.angles(mj.nv()), qd = rs.velocities(mj.nv());
    const MujocoTerms t = mj.at(q, qd);
    for (int i = 0; i < chain.dof(); ++i) {
      const double e = (t.com.col(i) - chain.com_position(q, i)).norm();
      worst = std::max(worst, e);
      ASSERT_LT(e, 1e-12) << name << " link " << i + 1 << " state " << s;
    }
  }
  report((std::string(name) + " COM position, absolute [m]").c_str(), worst);
}

TEST(Dynamics, ConventionMatchesMjcf) {
  check_com("gymnast-grm1.xml", PlanarChain({kGrm1.begin(), kGrm1.end()}, Convention::kGymnast), 1);
  check_com("gymnast-grm2.xml", PlanarChain({kGrm2.begin(), kGrm2.end()}, Convention::kGymnast), 2);
  check_com("acrobot.xml", PlanarChain(kAcrobot, Convention::kChain), 3);
  check_com("chain4.xml", PlanarChain(kChain4, Convention::kChain), 4);
}

// The analytic dM/dq_k against central differences (a check of the
// derivation only; the Christoffel symbols use the analytic form). With
// h = 1e-5 the truncation error is ~h^2 ~ 1e-10 and rounding ~eps/h ~ 1e-11.
TEST(Dynamics, AnalyticMassDerivativeMatchesFiniteDifferences) {
  const PlanarChain chains[] = {PlanarChain({kGrm1.begin(), kGrm1.end()}, Convention::kGymnast),
                                PlanarChain(kChain4, Convention::kChain)};
  RandomStates rs(5);
  double worst = 0;
  for (const PlanarChain& chain : chains) {
    for (int s = 0; s < kStates; ++s) {
      const Eigen::VectorXd q = rs.angles(chain.dof());
      const double scale = chain.mass_matrix(q).norm();
      for (int k = 0; k < chain.dof(); ++k) {
        const double h = 1e-5;
        Eigen::VectorXd qp = q, qm = q;
        qp(k) += h;
        qm(k) -= h;
        const Eigen::MatrixXd fd = (chain.mass_matrix(qp) - chain.mass_matrix(qm)) / (2 * h);
        const double e = rel(chain.mass_matrix_derivative(q, k), fd, scale);
        worst = std::max(worst, e);
        ASSERT_LT(e, 1e-8) << "k " << k << " state " << s;
      }
    }
  }
  report("dM/dq analytic vs finite differences", worst);
}

// MuJoCo against the generic energy derivation and, for three links, paper 1 eq. (1).
void check_gymnast(const char* name, const std::array<Link, 3>& links, unsigned seed) {
  Mujoco mj(name);
  ASSERT_EQ(mj.nv(), 3);
  const PlanarChain chain({links.begin(), links.end()}, Convention::kGymnast);
  RandomStates rs(seed);
  double wM_eq1 = 0, wb_eq1 = 0, wM_gen = 0, wb_gen = 0;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.angles(3), qd = rs.velocities(3);
    const MujocoTerms t = mj.at(q, qd);

    const testing::Paper1Terms p = testing::paper1_eq1(links, q, qd);
    const Eigen::VectorXd p_bias = p.C + p.G;
    const double eM1 = rel(t.M, p.M, p.M.norm());
    const double eb1 = rel(t.bias, p_bias, bias_scale(p_bias, p.G));

    const Eigen::MatrixXd M = chain.mass_matrix(q);
    const Eigen::VectorXd G = chain.gravity(q), bias = chain.bias(q, qd);
    const double eM2 = rel(t.M, M, M.norm());
    const double eb2 = rel(t.bias, bias, bias_scale(bias, G));

    wM_eq1 = std::max(wM_eq1, eM1);
    wb_eq1 = std::max(wb_eq1, eb1);
    wM_gen = std::max(wM_gen, eM2);
    wb_gen = std::max(wb_gen, eb2);
    ASSERT_LT(eM1, kTolMujoco) << "M vs eq. (1), state " << s;
    ASSERT_LT(eb1, kTolMujoco) << "bias vs eq. (1), state " << s;
    ASSERT_LT(eM2, kTolMujoco) << "M vs energy derivation, state " << s;
    ASSERT_LT(eb2, kTolMujoco) << "bias vs energy derivation, state " << s;
  }
  const std::string n(name);
  report((n + " M, MuJoCo vs paper 1 eq. (1)").c_str(), wM_eq1);
  report((n + " bias, MuJoCo vs paper 1 eq. (1)").c_str(), wb_eq1);
  report((n + " M, MuJoCo vs energy derivation").c_str(), wM_gen);
  report((n + " bias, MuJoCo vs energy derivation").c_str(), wb_gen);
}

TEST(Dynamics, GrmIMatchesPaperAndDerivation) { check_gymnast("gymnast-grm1.xml", kGrm1, 11); }
TEST(Dynamics, GrmIIMatchesPaperAndDerivation) { check_gymnast("gymnast-grm2.xml", kGrm2, 12); }

// The file gives both links I = 1e-12 kg m^2 (MuJoCo needs I > 0), which
// Example 1 lacks: it adds at most ||(2,1;1,1)|| 1e-12 = 2.6e-12 to M while
// ||D|| >= sqrt(2), i.e. <= 2e-12 relative, and nothing to the bias (the I
// terms of M are constant). Well inside kTolMujoco.
TEST(Dynamics, AcrobotMatchesExample1) {
  Mujoco mj("acrobot.xml");
  ASSERT_EQ(mj.nv(), 2);
  RandomStates rs(13);
  double wM = 0, wb = 0;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.angles(2), qd = rs.velocities(2);
    const MujocoTerms t = mj.at(q, qd);
    const testing::Paper2Example1Terms p = testing::paper2_example1(1, 1, 1, 1, q, qd);
    const Eigen::Vector2d p_bias = p.C * qd + p.G;
    const double eM = rel(t.M, p.D, p.D.norm());
    const double eb = rel(t.bias, p_bias, bias_scale(p_bias, p.G));
    wM = std::max(wM, eM);
    wb = std::max(wb, eb);
    ASSERT_LT(eM, kTolMujoco) << "state " << s;
    ASSERT_LT(eb, kTolMujoco) << "state " << s;
  }
  report("acrobot.xml D, MuJoCo vs paper 2 Example 1", wM);
  report("acrobot.xml bias, MuJoCo vs paper 2 Example 1", wb);
}

TEST(Dynamics, Chain4MatchesDerivation) {
  Mujoco mj("chain4.xml");
  ASSERT_EQ(mj.nv(), 4);
  const PlanarChain chain(kChain4, Convention::kChain);
  RandomStates rs(14);
  double wM = 0, wb = 0;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.angles(4), qd = rs.velocities(4);
    const MujocoTerms t = mj.at(q, qd);
    const Eigen::MatrixXd M = chain.mass_matrix(q);
    const Eigen::VectorXd G = chain.gravity(q), bias = chain.bias(q, qd);
    const double eM = rel(t.M, M, M.norm());
    const double eb = rel(t.bias, bias, bias_scale(bias, G));
    wM = std::max(wM, eM);
    wb = std::max(wb, eb);
    ASSERT_LT(eM, kTolMujoco) << "state " << s;
    ASSERT_LT(eb, kTolMujoco) << "state " << s;
  }
  report("chain4.xml M, MuJoCo vs energy derivation", wM);
  report("chain4.xml bias, MuJoCo vs energy derivation", wb);
}

// Our two derivations of the gymnast, and of the Acrobot, against each other,
// without MuJoCo (and without its 1e-12 inertias).
TEST(Dynamics, PaperFormsMatchEnergyDerivation) {
  RandomStates rs(15);
  for (const auto* links : {&kGrm1, &kGrm2}) {
    const PlanarChain chain({links->begin(), links->end()}, Convention::kGymnast);
    double wM = 0, wb = 0;
    for (int s = 0; s < kStates; ++s) {
      const Eigen::VectorXd q = rs.angles(3), qd = rs.velocities(3);
      const testing::Paper1Terms p = testing::paper1_eq1(*links, q, qd);
      const Eigen::MatrixXd M = chain.mass_matrix(q);
      const Eigen::VectorXd G = chain.gravity(q);
      const Eigen::VectorXd Cqd = chain.coriolis_matrix(q, qd) * qd;
      const double eM = rel(p.M, M, M.norm());
      const double eb = rel(p.C + p.G, Cqd + G, bias_scale(Cqd + G, G));
      wM = std::max(wM, eM);
      wb = std::max(wb, eb);
      ASSERT_LT(eM, kTolDerivations) << "state " << s;
      ASSERT_LT(eb, kTolDerivations) << "state " << s;
      // C and G separately, so that an error in one cannot hide in the other.
      ASSERT_LT(rel(p.C, Cqd, Cqd.norm() + M.norm()), kTolDerivations) << "state " << s;
      ASSERT_LT(rel(p.G, G, G.norm()), kTolDerivations) << "state " << s;
    }
    const char* n = links == &kGrm1 ? "GRM-I" : "GRM-II";
    report((std::string(n) + " M, eq. (1) vs energy derivation").c_str(), wM);
    report((std::string(n) + " bias, eq. (1) vs energy derivation").c_str(), wb);
  }
  const PlanarChain acrobot(kAcrobot, Convention::kChain);
  double wM = 0, wb = 0;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.angles(2), qd = rs.velocities(2);
    const testing::Paper2Example1Terms p = testing::paper2_example1(1, 1, 1, 1, q, qd);
    const Eigen::MatrixXd M = acrobot.mass_matrix(q);
    const Eigen::VectorXd G = acrobot.gravity(q), bias = acrobot.bias(q, qd);
    const double eM = rel(p.D, M, M.norm());
    const double eb = rel(p.C * qd + p.G, bias, bias_scale(bias, G));
    wM = std::max(wM, eM);
    wb = std::max(wb, eb);
    ASSERT_LT(eM, kTolDerivations) << "state " << s;
    ASSERT_LT(eb, kTolDerivations) << "state " << s;
  }
  report("acrobot D, Example 1 vs energy derivation", wM);
  report("acrobot bias, Example 1 vs energy derivation", wb);
}

// Energy: MuJoCo's potential is -sum m_i gravity . xipos, ours sum m_i g z_i;
// both are zero at the world origin, which is joint 1 in every model, so the
// totals compare directly (no constant offset). The error is divided by
// |T| + |V|, since the total can cancel to ~0; 1e-10 as for M. (The
// Acrobot's 1e-12 inertias add 1/2 I w^2 <= 2e-10 J to MuJoCo's T, ~1e-12
// relative.)
void check_energy(const char* name, const PlanarChain& chain, unsigned seed) {
  Mujoco mj(name);
  RandomStates rs(seed);
  double worst = 0;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.angles(mj.nv()), qd = rs.velocities(mj.nv());
    const MujocoTerms t = mj.at(q, qd);
    const double T = chain.kinetic_energy(q, qd), V = chain.potential_energy(q);
    const double e = std::abs(t.energy - (T + V)) / (std::abs(T) + std::abs(V));
    worst = std::max(worst, e);
    ASSERT_LT(e, kTolMujoco) << name << " state " << s;
  }
  report((std::string(name) + " energy, MuJoCo vs derivation").c_str(), worst);
}

TEST(Dynamics, EnergyMatchesDerivation) {
  check_energy("gymnast-grm1.xml", PlanarChain({kGrm1.begin(), kGrm1.end()}, Convention::kGymnast),
               21);
  check_energy("gymnast-grm2.xml", PlanarChain({kGrm2.begin(), kGrm2.end()}, Convention::kGymnast),
               22);
  check_energy("acrobot.xml", PlanarChain(kAcrobot, Convention::kChain), 23);
  check_energy("chain4.xml", PlanarChain(kChain4, Convention::kChain), 24);
}

}  // namespace
}  // namespace gymsim
