// Composite control (paper 2): the transformed coordinates against MuJoCo, against the
// independent energy derivation (tests/support/lagrangian.h) and against numerical time derivatives
// along simulated trajectories; p against Example 2's closed form (derived anew); the gain
// checks; the closed loop linearised at the target against the predicted spectrum, and the
// printed signs against it.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "controllers/composite_law.h"
#include "plugins/control/composite/composite_coordinates.h"
#include "plugins/control/composite/composite_design.h"
#include "plugins/control/composite/composite_internal.h"
#include "plugins/control/composite/composite_module.h"
#include "plugins/scenario/parameter_table.h"
#include "plugins/scenario/scenario_run.h"
#include "plugins/sim/simulator.h"
#include "tests/support/lagrangian.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;
using testing::vec;

const char* kModels[] = {"acrobot.xml", "chain4.xml", "gymnast-grm1.xml"};

Eigen::VectorXd uniform(std::mt19937& rng, int n, double bound) {
  std::uniform_real_distribution<double> u(-bound, bound);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = u(rng);
  return x;
}

// the link tables of the chain-convention robots, typed in from the MJCF header comments
testing::PlanarChain reference_chain(const std::string& model) {
  using testing::Link;
  if (model == "acrobot.xml") {
    return testing::PlanarChain({{1, 1e-12, 1, 1}, {1, 1e-12, 1, 1}}, testing::Convention::kChain);
  }
  const Link rod{1, 1.0 / 48, 0.5, 0.25};
  return testing::PlanarChain({rod, rod, rod, rod}, testing::Convention::kChain);
}

// |spectrum a - spectrum b| after matching each value of a to the nearest unused one of b
double spectrum_gap(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  std::vector<std::complex<double>> rest(b.data(), b.data() + b.size());
  double worst = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    auto it = std::min_element(rest.begin(), rest.end(), [&](auto x, auto y) {
      return std::abs(x - a[i]) < std::abs(y - a[i]);
    });
    worst = std::max(worst, std::abs(*it - a[i]));
    rest.erase(it);
  }
  return worst;
}

// GCC 12 reports a false -Wstringop-overread inside Eigen when lagrangian.h's com_jacobian
// (a Vector2d stored into a column block) is inlined here
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-overread"
TEST(CompositeCoordinates, GravityTermsAgreeWithMujocoAndTheEnergyDerivation) {
  std::mt19937 rng(51);
  for (const char* file : kModels) {
    const Scenario robot = load_robot(model_path(file));
    CompositeCoordinates c(robot.model.get());
    const int n = c.n();
    const testing::PlanarChain chain = reference_chain(file);  // chain convention only
    double worst_bias = 0, worst_ref = 0, worst_jac = 0, worst_dg = 0, worst_quad = 0;
    DataPtr data = make_data(robot.model.get());
    for (int s = 0; s < 100; ++s) {
      const Eigen::VectorXd q = uniform(rng, n, M_PI), qd = uniform(rng, n, 5);
      const CompositeValues v = c.evaluate(q, qd);
      const CompositeValues v0 = c.evaluate(q, Eigen::VectorXd::Zero(n));
      const double scale = c.h_scale();
      // G_k from the subtree centres of mass = MuJoCo's bias force at zero velocity
      worst_bias = std::max(worst_bias, (v.G - v0.bias).cwiseAbs().maxCoeff() / scale);
      if (robot.chain.convention == Convention::chain) {
        const Eigen::VectorXd reference = chain.gravity(q);
        for (int k = 0; k < n; ++k)
          worst_ref = std::max(worst_ref, std::abs(v.G[k] - reference[k]) / scale);
      }
      // dG1/dq against MuJoCo's subtree COM Jacobian, g M_tot e.J_com
      {
        mjData* d = data.get();
        for (int k = 0; k < n; ++k) d->qpos[k] = q[k];
        mj_forward(robot.model.get(), d);
        std::vector<mjtNum> jac(3 * static_cast<size_t>(n));
        mj_jacSubtreeCom(robot.model.get(), d, jac.data(), robot.model->jnt_bodyid[0]);
        const Eigen::Vector3d up =
            -Eigen::Map<const Eigen::Vector3d>(robot.model->opt.gravity) / robot.chain.gravity;
        const Eigen::Vector3d e = up.cross(robot.chain.axis.normalized());
        for (int k = 0; k < n; ++k) {
          const double row = e[0] * jac[k] + e[1] * jac[n + k] + e[2] * jac[2 * n + k];
          worst_jac = std::max(
              worst_jac,
              std::abs(v.dG1[k] - robot.chain.gravity * robot.chain.total_mass * row) / scale);
        }
      }
      // dG1/dq against central differences of G1 (step 1e-6: truncation ~1e-12 relative,
      // rounding ~1e-10)
      Eigen::RowVectorXd fd(n);
      for (int k = 0; k < n; ++k) {
        Eigen::VectorXd a = q, b = q;
        a[k] += 1e-6;
        b[k] -= 1e-6;
        fd[k] = (c.evaluate(a, qd).G[0] - c.evaluate(b, qd).G[0]) / 2e-6;
      }
      worst_dg = std::max(worst_dg, (v.dG1 - fd).cwiseAbs().maxCoeff() / scale);
      // the derived -qd^T (d2G1/dq2) qd against central differences of dG1/dq along qd:
      // -(dG1(q + h qd) - dG1(q - h qd)) qd / 2h, h = 1e-6 / |qd|
      const double h = 1e-6 / qd.norm();
      const double quad_fd =
          -(c.evaluate(q + h * qd, qd).dG1.dot(qd) - c.evaluate(q - h * qd, qd).dG1.dot(qd)) /
          (2 * h);
      worst_quad =
          std::max(worst_quad, std::abs(v.quadratic - quad_fd) / (scale * qd.squaredNorm()));
    }
    std::printf(
        "%s: G vs qfrc_bias %.2g, vs energy derivation %.2g (chains only), dG1 vs COM "
        "Jacobian %.2g, vs differences %.2g, qd'H qd %.2g\n",
        file, worst_bias, worst_ref, worst_jac, worst_dg, worst_quad);
    EXPECT_LT(worst_bias, 1e-13) << file;  // the same sums, rounding only
    EXPECT_LT(worst_ref, 1e-13) << file;
    EXPECT_LT(worst_jac, 1e-13) << file;
    // central differences, step 1e-6: truncation ~1e-12 and rounding eps / 1e-6 ~ 2e-10
    // (measured 1.1e-10 and 1.3e-10)
    EXPECT_LT(worst_dg, 1e-8) << file;
    EXPECT_LT(worst_quad, 1e-8) << file;
  }
}
#pragma GCC diagnostic pop

// Read from a Simulator's stages at the start of a step (what the run loop does) or computed
// on the coordinates' own mjData: the same values, p with whole turns of q1 included.
TEST(CompositeCoordinates, StagesOfTheStepGiveTheSameValues) {
  std::mt19937 rng(53);
  for (const char* file : kModels) {
    const Scenario robot = load_robot(model_path(file));
    CompositeCoordinates c(robot.model.get());
    const int n = c.n();
    Section off;
    off.enabled = false;
    Simulator sim(robot.model.get(), off);
    double worst = 0;
    for (int s = 0; s < 50; ++s) {
      const Eigen::VectorXd q = uniform(rng, n, 3 * M_PI), qd = uniform(rng, n, 5);
      sim.set_state(0, q, qd);
      const mjData* stages = sim.begin_step();
      ASSERT_NE(stages, nullptr);
      const CompositeValues a = c.evaluate(*stages, q, n - 1);
      const CompositeValues b = c.evaluate(q, qd, n - 1);
      const double gap = std::max(
          {(a.M - b.M).cwiseAbs().maxCoeff(), (a.bias - b.bias).cwiseAbs().maxCoeff(),
           (a.G - b.G).cwiseAbs().maxCoeff(), (a.dG1 - b.dG1).cwiseAbs().maxCoeff(),
           (a.h - b.h).cwiseAbs().maxCoeff(), std::abs(a.beta - b.beta), std::abs(a.p - b.p)});
      worst = std::max(worst, gap);
      ASSERT_TRUE(std::isfinite(a.p));
    }
    std::printf("%s: stages of the step vs own evaluation: %.3g\n", file, worst);
    EXPECT_EQ(worst, 0) << file;  // the same MuJoCo stages on the same state
  }
}

// The collocated form (eq. 6, 51) and the torque form give the same sigma''' for the q''
// and tau that belong together, and the law's torques produce the accelerations it commands.
TEST(CompositeCoordinates, CollocatedAndTorqueFormsAgree) {
  std::mt19937 rng(52);
  for (const char* file : kModels) {
    const Scenario robot = load_robot(model_path(file));
    CompositeCoordinates c(robot.model.get());
    const int n = c.n();
    double worst = 0;
    for (int s = 0; s < 100; ++s) {
      const Eigen::VectorXd q = uniform(rng, n, M_PI), qd = uniform(rng, n, 5);
      const Eigen::VectorXd tau = uniform(rng, n - 1, 20);
      const CompositeValues v = c.evaluate(q, qd);
      const Eigen::VectorXd qdd = composite_qdd(v, tau);
      const double s_tau = v.sigma_ddd(tau);
      const double s_col = v.h[0] + v.h.tail(n - 1).dot(qdd.tail(n - 1));
      const double s_direct = v.quadratic - v.dG1.dot(qdd);
      worst = std::max({worst, std::abs(s_tau - s_col), std::abs(s_tau - s_direct)}) /
              (c.h_scale() * (1 + qd.squaredNorm() + qdd.norm()));
    }
    EXPECT_LT(worst, 1e-12) << file;
  }
}

// Along trajectories with random piecewise-constant torques, central differences of sigma,
// sigma', sigma'' and p match the computed sigma', sigma'', sigma''' = alpha tau + beta and
// p' = sigma/d11 + beta.qd (eq. 11). The tolerance is the central difference's own truncation
// error h^2/6 |f'''|, with |f'''| estimated from the five-point stencil, times 3, plus
// rounding (1e-11 of the scale over h).
TEST(CompositeCoordinates, TimeDerivativesAlongSimulatedTrajectories) {
  std::mt19937 rng(53);
  for (const char* file : {"acrobot.xml", "chain4.xml"}) {
    const Scenario robot = load_robot(model_path(file));
    const mjModel* m = robot.model.get();
    CompositeCoordinates c(m);
    const int n = c.n();
    const double h = m->opt.timestep;
    int checks = 0;
    double worst = 0;  // error / tolerance
    for (int run = 0; run < 6; ++run) {
      Section off;
      off.enabled = false;
      Simulator sim(m, off);
      sim.set_state(0, uniform(rng, n, 0.5), uniform(rng, n, 1.0));
      // 0.6 s: torques held for 40 steps each; the checks sit at the window centres
      std::vector<Eigen::VectorXd> qs, qds;
      std::vector<Eigen::VectorXd> taus;
      Eigen::VectorXd tau;
      for (int k = 0; k < 600; ++k) {
        if (k % 40 == 0) tau = uniform(rng, n - 1, 3.0 * c.h_scale() / 40);
        qs.push_back(sim.qpos());
        qds.push_back(sim.qvel());
        taus.push_back(tau);
        sim.set_torque(tau);
        ASSERT_NE(sim.step(), StepStatus::diverged);
      }
      for (int k = 20; k + 20 < 600; k += 40) {
        const int center = 1 + (k / 40) % (n - 1);  // every centre joint in turn
        std::vector<CompositeValues> v;
        std::vector<double> p;
        for (int j = -2; j <= 2; ++j) {
          v.push_back(c.evaluate(qs[k + j], qds[k + j]));
          p.push_back(c.p(qs[k + j], center));
        }
        const CompositeValues& now = v[2];
        auto check = [&](auto f, double computed, const char* what) {
          const double d1 = (f(3) - f(1)) / (2 * h);
          const double d3 = (f(4) - 2 * f(3) + 2 * f(1) - f(0)) / (2 * h * h * h);
          const double tol = 3 * h * h / 6 * std::abs(d3) + 1e-11 * c.h_scale() / h + 1e-12;
          worst = std::max(worst, std::abs(d1 - computed) / tol);
          EXPECT_NEAR(d1, computed, tol) << file << " " << what << " at step " << k;
          ++checks;
        };
        check([&](int i) { return v[i].sigma; }, now.sigma_d, "d sigma/dt");
        check([&](int i) { return v[i].sigma_d; }, now.sigma_dd, "d sigma'/dt");
        check([&](int i) { return v[i].sigma_dd; }, now.sigma_ddd(taus[k]), "d sigma''/dt");
        const Eigen::VectorXd beta = c.p_rate_coefficients(qs[k], center);
        check([&](int i) { return p[i]; }, now.sigma / now.M(0, 0) + beta.dot(qds[k]), "dp/dt");
      }
    }
    std::printf("%s: %d derivative checks, worst error / tolerance %.3f\n", file, checks, worst);
  }
}

// p in closed form (the sinusoidal structure of row 0 of M in q_c) against composite
// Gauss-Legendre quadrature (16 nodes on panels of at most 0.25 rad) of MuJoCo's own d1c/d11,
// the other joints held, for every centre joint, with q_c up to 3 pi (wound past whole turns).
TEST(CompositeCoordinates, PMatchesQuadratureOfTheMassMatrix) {
  // 8 of the 16 Gauss-Legendre nodes and weights on [-1, 1] (the rule is symmetric)
  const double nodes[] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                          0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                          0.9445750230732326, 0.9894009349916499};
  const double weights[] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                            0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                            0.0622535239386479, 0.0271524594117541};
  std::mt19937 rng(61);
  for (const char* file : kModels) {
    const Scenario robot = load_robot(model_path(file));
    const mjModel* m = robot.model.get();
    CompositeCoordinates c(m);
    const int n = c.n();
    DataPtr data = make_data(m);
    std::vector<mjtNum> dense(static_cast<size_t>(n) * n);
    auto integrand = [&](Eigen::VectorXd q, int center, double angle) {
      q[center] = angle;
      for (int k = 0; k < n; ++k) data->qpos[k] = q[k];
      mj_forward(m, data.get());
      mj_fullM(m, dense.data(), data->qM);
      return dense[center] / dense[0];
    };
    double worst = 0;
    for (int s = 0; s < 20; ++s) {
      for (int center = 1; center < n; ++center) {
        Eigen::VectorXd q = uniform(rng, n, M_PI);
        q[center] = 3 * M_PI * (2 * std::uniform_real_distribution<double>(0, 1)(rng) - 1);
        const int panels = static_cast<int>(std::ceil(std::abs(q[center]) / 0.25));
        const double half = 0.5 * q[center] / panels;
        double integral = 0;
        for (int p = 0; p < panels; ++p) {
          const double mid = (2 * p + 1) * half;
          for (int i = 0; i < 8; ++i) {
            integral += weights[i] * half *
                        (integrand(q, center, mid - half * nodes[i]) +
                         integrand(q, center, mid + half * nodes[i]));
          }
        }
        worst = std::max(worst, std::abs(c.p(q, center) - (q[0] + integral)));
      }
    }
    std::printf("%s: p in closed form vs quadrature of MuJoCo's d1c/d11, |q_c| < 3 pi: %.3g\n",
                file, worst);
    EXPECT_LT(worst, 1e-12) << file;  // the quadrature's own error ~1e-15 per panel
  }
}

// Example 2, derived anew: with d11 = A + B cos q2 (A = t1 + t2, B = 2 t3), d12 = t2 + t3 cos q2,
//   d12/d11 = 1/2 + (t2 - t1)/2 / (A + B cos q2), and int_0^x dq/(A + B cos q) =
//   2/sqrt(A^2 - B^2) atan(sqrt((A - B)/(A + B)) tan(x/2)) (+ pi per turn, continued), so
//   p = q1 + q2/2 + (t2 - t1)/sqrt((t1 + t2)^2 - 4 t3^2) atan(sqrt((t1+t2-2t3)/(t1+t2+2t3))
//   tan(q2/2)).
// The printed line has -q2/2, "- (2 t2 - t1 - t2)" and 4 t3 under the root: q1 minus the
// integral, with the square on t3 lost.
double example2_p(double q1, double q2, double t1, double t2, double t3) {
  const double A = t1 + t2, B = 2 * t3;
  const double turns = std::round(q2 / (2 * M_PI));
  const double angle = std::atan(std::sqrt((A - B) / (A + B)) * std::tan(q2 / 2)) + M_PI * turns;
  return q1 + q2 / 2 + (t2 - t1) / std::sqrt(A * A - B * B) * angle;
}

TEST(CompositeCoordinates, PMatchesExample2ClosedForm) {
  const Scenario robot = load_robot(model_path("acrobot.xml"));
  CompositeCoordinates c(robot.model.get());
  // MuJoCo's Acrobot: m = l = 1 and the 1e-12 inertia of each point mass, which adds
  // I1 + I2 to d11 and I2 to d12 and d22: t1 = m1 l1^2 + m2 l1^2 + I1, t2 = m2 l2^2 + I2
  const double I = 1e-12, t1 = 2 + I, t2 = 1 + I, t3 = 1;
  double worst = 0;
  for (double q2 = -3 * M_PI + 0.05; q2 < 3 * M_PI; q2 += 0.173) {
    const double q1 = 0.3 * std::sin(q2);
    worst = std::max(worst, std::abs(c.p(vec({q1, q2}), 1) - example2_p(q1, q2, t1, t2, t3)));
  }
  std::printf("p in closed form vs Example 2's closed form, |q2| < 3 pi: %.3g\n", worst);
  EXPECT_LT(worst, 1e-12);  // two closed forms of one integral: rounding
  // the printed line, q1 - (integral), is a different function: its rate is not sigma/d11
  const Eigen::VectorXd q = vec({0.4, 2.0});
  const double printed = 2 * q[0] - example2_p(q[0], q[1], t1, t2, t3);
  EXPECT_GT(std::abs(printed - c.p(q, 1)), 0.5);
}

TEST(CompositeLaw, GainChecks) {
  EXPECT_TRUE(composite_hurwitz(6, 12, 8));     // the paper's K2..K4
  EXPECT_FALSE(composite_hurwitz(100, 12, 8));  // K2 > K3 K4
  EXPECT_FALSE(composite_hurwitz(6, 12, -8));
  EXPECT_FALSE(composite_hurwitz(0, 12, 8));
  // roots of the cubic s^3 + 8 s^2 + 12 s + 6 all in the left half-plane
  EXPECT_LT(monic_roots(Eigen::Vector3d(6, 12, 8)).real().maxCoeff(), 0);
  CompositeParams p;
  EXPECT_NO_THROW(p.validate(2));
  EXPECT_NO_THROW(p.validate(4));
  auto rejects = [](CompositeParams q, int n) {
    EXPECT_THROW(q.validate(n), std::invalid_argument);
  };
  CompositeParams bad = p;
  bad.k[0] = 0;  // K1 > 0
  rejects(bad, 2);
  bad = p;
  bad.k[1] = 200;  // not Hurwitz
  rejects(bad, 2);
  bad = p;
  bad.theta = 0;
  rejects(bad, 2);
  bad = p;
  bad.center = 2;  // the Acrobot has one actuated joint
  rejects(bad, 2);
  bad = p;
  bad.k_slow = Eigen::Vector3d(1, 2, 3);
  rejects(bad, 4);
  bad = p;
  bad.k_slow = Eigen::Vector2d(1, -2);
  rejects(bad, 4);
  // parameters reach the law through the table
  const std::string acrobot = model_path("scenarios/composite-acrobot.xml");
  EXPECT_THROW(load_scenario(acrobot, {"composite.k=200,6,12"}), std::invalid_argument);
  EXPECT_THROW(make_controller(load_scenario(acrobot, {"composite.k=200,600,12,8"})),
               std::invalid_argument);
  EXPECT_THROW(make_controller(load_scenario(acrobot, {"composite.center_joint=2"})),
               std::invalid_argument);
  EXPECT_THROW(load_scenario(acrobot, {"composite.on_singular=ignore"}), std::invalid_argument);
  const std::string chain4 = model_path("scenarios/composite-chain4.xml");
  EXPECT_THROW(make_controller(load_scenario(chain4, {"composite.targets=0.1,0.2"})),
               std::invalid_argument);  // q2..q4 of each target: a multiple of 3
  EXPECT_THROW(make_controller(load_scenario(chain4, {"composite.k_slow=1,2,3"})),
               std::invalid_argument);
  EXPECT_NO_THROW(make_controller(load_scenario(chain4, {"composite.k_slow=1,2,3,4"})));
}

TEST(CompositeLaw, NeverReturnsNaN) {
  CompositeParams p;
  CompositeInputs in;
  in.xi = Eigen::Vector4d(1, 0, 29.43, 0);
  in.q_err = vec({M_PI / 2, 0});
  in.qd = vec({0, 0});
  in.M = (Eigen::Matrix2d() << 3, 1, 1, 1).finished();
  in.bias = vec({0, 0});
  in.h = vec({0, 0});  // alpha = 0
  in.h_scale = 39.24;
  CompositeOutput out = composite_step(p, in);
  EXPECT_TRUE(out.singular);
  EXPECT_TRUE(out.tau.allFinite());
  EXPECT_EQ(out.tau[0], 0);
  p.on_singular = CompositeParams::OnSingular::saturate;
  p.u_max = 20;
  out = composite_step(p, in);
  EXPECT_TRUE(out.singular);
  EXPECT_TRUE(out.saturated);
  EXPECT_LE(std::abs(out.tau[0]), 20);
  in.xi[0] = std::numeric_limits<double>::quiet_NaN();
  out = composite_step(p, in);
  EXPECT_TRUE(out.singular);
  EXPECT_TRUE(out.tau.allFinite());
  // a zero tolerance and no torque limit: a tiny h_c still counts as singular, and the
  // torque stays within what MuJoCo accepts
  p.singular_tol = 0;
  p.u_max = 0;
  in.xi[0] = 1;
  in.h = vec({0, 1e-17});
  for (auto mode : {CompositeParams::OnSingular::stop, CompositeParams::OnSingular::saturate}) {
    p.on_singular = mode;
    out = composite_step(p, in);
    EXPECT_TRUE(out.singular);
    EXPECT_LE(out.tau.cwiseAbs().maxCoeff(), CompositeParams::kMaxTorque);
  }
}

// The law's torques realise the accelerations it asks for (q1'' from the passive constraint)
// and its first row of M q'' + bias is zero: u1 = 0 is never needed.
TEST(CompositeLaw, InverseDynamicsKeepsThePivotPassive) {
  std::mt19937 rng(54);
  for (const char* file : {"acrobot.xml", "chain4.xml"}) {
    const Scenario robot = load_robot(model_path(file));
    CompositeCoordinates c(robot.model.get());
    const int n = c.n();
    CompositeParams p;
    const CompositeTarget t =
        make_composite_target(c, CompositeParams{}, Eigen::VectorXd::Zero(n - 1));
    double worst = 0, worst_row = 0;
    for (int s = 0; s < 50; ++s) {
      CompositeValues v;
      const CompositeInputs in =
          composite_inputs(c, 1, t, uniform(rng, n, 0.3), uniform(rng, n, 0.5), &v);
      const CompositeOutput out = composite_step(p, in);
      if (out.singular) continue;
      const Eigen::VectorXd qdd = composite_qdd(v, out.tau);
      worst = std::max(worst, (qdd - out.qdd).cwiseAbs().maxCoeff() / (1 + out.qdd.norm()));
      worst_row = std::max(
          worst_row, std::abs((v.M * out.qdd + v.bias)[0]) / (1 + out.tau.cwiseAbs().maxCoeff()));
    }
    EXPECT_LT(worst, 1e-10) << file;
    EXPECT_LT(worst_row, 1e-12) << file;
  }
}

TEST(CompositeLaw, BalancedPosturePutsTheCentreOfMassOverThePivot) {
  for (const char* file : kModels) {
    const Scenario robot = load_robot(model_path(file));
    CompositeCoordinates c(robot.model.get());
    const int n = c.n();
    Eigen::VectorXd joints = Eigen::VectorXd::LinSpaced(n - 1, 0.4, -0.3);
    const Eigen::VectorXd q = c.balanced_posture(joints);
    EXPECT_LT(std::abs(c.com_offset(q)), 1e-12) << file;
    EXPECT_LT(std::abs(std::remainder(q[0] - robot.chain.top_angle, 2 * M_PI)), 1.0) << file;
    EXPECT_EQ(q.tail(n - 1), joints);
    // the straight posture is the model's top angle itself
    const Eigen::VectorXd top = c.balanced_posture(Eigen::VectorXd::Zero(n - 1));
    EXPECT_NEAR(std::remainder(top[0] - robot.chain.top_angle, 2 * M_PI), 0, 1e-12) << file;
  }
}

// Linearised at upright the closed loop (without the hold) has exactly the predicted
// spectrum: the quartic s^4 + T K4 s^3 + T^2 K3 s^2 + T^3 K2 s + K1/d11 and the slow pairs.
TEST(CompositeLaw, LinearisedClosedLoopIsStableForEveryShippedScenario) {
  const char* scenarios[] = {
      "scenarios/composite-acrobot.xml",           "scenarios/composite-chain4.xml",
      "scenarios/composite-chain4-hip.xml",        "scenarios/composite-chain4-steps.xml",
      "scenarios/composite-gymnast-handstand.xml", "scenarios/composite-acrobot-singular.xml"};
  for (const char* file : scenarios) {
    for (const char* theta : {"", "composite.theta=2.8", "composite.theta=3.2"}) {
      std::vector<std::string> set;
      if (*theta) set.push_back(theta);
      const Scenario sc = load_scenario(model_path(file), set);
      const CompositeSettings s = read_composite_settings(sc.params);
      CompositeCoordinates c(sc.model.get());
      const int n = c.n();
      std::vector<Eigen::VectorXd> joints = s.joint_targets(n);
      if (joints.empty()) joints.push_back(Eigen::VectorXd::Zero(n - 1));
      for (const Eigen::VectorXd& j : joints) {
        const CompositeTarget t = make_composite_target(c, s.law, j);
        const Eigen::VectorXcd eig =
            Eigen::EigenSolver<Eigen::MatrixXd>(composite_closed_loop_jacobian(c, s.law, t), false)
                .eigenvalues();
        const double d11 = c.evaluate(t.q, Eigen::VectorXd::Zero(n)).M(0, 0);
        const Eigen::VectorXcd predicted = composite_predicted_poles(s.law, n, d11);
        const double gap = spectrum_gap(eig, predicted);
        std::printf("%s %s: slowest pole %.4f, largest |predicted - linearised| %.2g\n", file,
                    theta, eig.real().maxCoeff(), gap);
        EXPECT_LT(eig.real().maxCoeff(), 0) << file << " " << theta;
        // central differences with step h = 1e-6 of a field of size |f| ~ 1e3: rounding
        // eps |f| / h ~ 2e-7 bounds the Jacobian's error, and so the poles' (measured: 1.9e-10
        // to 2.3e-8 over these scenarios); docs/composite.md says "to 1e-7"
        EXPECT_LT(gap, 2e-7) << file;
      }
    }
  }
}

// The printed signs: eq. (48)'s xi1' = -xi2/d11 (equivalently xi1 -> -xi1) and Example 2's
// printed p (= q1 minus the integral) each give an unstable linearised loop with K1 > 0.
TEST(CompositeLaw, PrintedSignsOfXi1GiveAnUnstableLoop) {
  const Scenario sc = load_scenario(model_path("scenarios/composite-acrobot.xml"));
  const CompositeSettings s = read_composite_settings(sc.params);
  CompositeCoordinates c(sc.model.get());
  const CompositeTarget t = make_composite_target(c, CompositeParams{}, Eigen::VectorXd::Zero(1));
  auto largest_real = [&](const std::function<void(CompositeInputs&)>& map) {
    return Eigen::EigenSolver<Eigen::MatrixXd>(
               internal::composite_closed_loop_jacobian(c, s.law, t, map), false)
        .eigenvalues()
        .real()
        .maxCoeff();
  };
  const double ours = largest_real({});
  const double eq48 = largest_real([](CompositeInputs& in) { in.xi[0] = -in.xi[0]; });
  // printed p - p* = (q1 - q1*) - (I - I*) = 2 (q1 - q1*) - (p - p*)
  const double example2 =
      largest_real([](CompositeInputs& in) { in.xi[0] = 2 * in.q_err[0] - in.xi[0]; });
  std::printf("largest real part: eq. (10) p %.4f, eq. (48) sign %.4f, Example 2 as printed %.4f\n",
              ours, eq48, example2);
  EXPECT_LT(ours, 0);
  EXPECT_GT(eq48, 0);
  EXPECT_GT(example2, 0);
}

}  // namespace
}  // namespace gymsim
