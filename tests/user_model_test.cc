// Models users bring: hinge chains written the way MuJoCo users write them (gear, actuator
// limits, damping, armature, springs, any step and integrator, any hinge axis, includes from
// another folder, contacts). Each either works, with numbers checked against an independent
// expectation (MuJoCo's own actuator forces, the undamped chain, the decay measured from the
// trajectory), or is refused in one line.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "controllers/field_error.h"
#include "plugins/analysis/linearize.h"
#include "plugins/analysis/periodic_orbit.h"
#include "plugins/mujoco/chain.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/scenario/scenario.h"
#include "plugins/scenario/scenario_run.h"
#include "plugins/sim/simulator.h"
#include "tests/support/cli_support.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::CliTest;
using testing::model_path;
using testing::slurp;
using testing::vec;

std::string tests_model(const std::string& relative) {
  return (testing::fs::path(__FILE__).parent_path() / "models" / relative).string();
}

// replaces `from` (which must occur) by `to` in `text`
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// (q, qd) where a plain mj_step loop from spec's start ends after `steps` steps, the last one
// ending on spec's duration exactly, as the closed loop's does (t accumulated over 20000 steps
// of 1 ms falls 1.5e-12 s short of 20 s)
Eigen::VectorXd plain_mj_step_end(mjModel* m, const RunSpec& spec, long steps) {
  const DataPtr data = make_data(m);
  mjData* d = data.get();
  Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq) = spec.qpos0;
  Eigen::Map<Eigen::VectorXd>(d->qvel, m->nv) = spec.qvel0;
  for (long i = 0; i + 1 < steps; ++i) mj_step(m, d);
  const double timestep = m->opt.timestep;
  m->opt.timestep = spec.settings.duration - d->time;
  mj_step(m, d);
  m->opt.timestep = timestep;
  Eigen::VectorXd x(m->nq + m->nv);
  x << Eigen::Map<const Eigen::VectorXd>(d->qpos, m->nq),
      Eigen::Map<const Eigen::VectorXd>(d->qvel, m->nv);
  return x;
}

// The slope of log max_i |q_i - q_i*| (q* = 0, every joint modulo 2 pi) over [t0, t1]: the
// measured slow decay [1/s].
class DecayMeter final : public RunObserver {
 public:
  DecayMeter(double t0, double t1, Eigen::VectorXd target = {})
      : t0_(t0), t1_(t1), target_(std::move(target)) {}
  void sample(double t, const Eigen::VectorXd& q, const Eigen::VectorXd&, const Eigen::VectorXd&,
              const Eigen::VectorXd&, long) override {
    if (t < t0_ || t > t1_) return;
    double e = 0;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const double at = target_.size() ? target_[i] : 0.0;
      e = std::max(e, std::abs(std::remainder(q[i] - at, 2 * M_PI)));
    }
    if (e > 0) t_.push_back(t), y_.push_back(std::log(e));
  }
  double slope() const {
    const double n = static_cast<double>(t_.size());
    double mt = 0, my = 0;
    for (size_t i = 0; i < t_.size(); ++i) mt += t_[i] / n, my += y_[i] / n;
    double sxy = 0, sxx = 0;
    for (size_t i = 0; i < t_.size(); ++i) {
      sxy += (t_[i] - mt) * (y_[i] - my);
      sxx += (t_[i] - mt) * (t_[i] - mt);
    }
    return sxy / sxx;
  }

 private:
  double t0_, t1_;
  Eigen::VectorXd target_;  // q* (empty: 0)
  std::vector<double> t_, y_;
};

// the slowest pole (largest real part) of a summary's spectrum
double slowest(const nlohmann::json& poles) {
  double s = -INFINITY;
  for (const auto& p : poles) s = std::max(s, p[0].get<double>());
  return s;
}

struct Decay {
  RunResult r;
  double measured = 0, sampled = 0, predicted = 0;
};

// The decay rate measured between 30 and 55 s against the sampled loop's slow pole: they agree to
// 1.2e-9-5.3e-7 relative over the scenarios and model variants below (the faster modes have
// decayed by 30 s; what is left is their remainder). The bound is 19x the largest. The nearest
// other pole among the variants is the damped Acrobot's, 6e-5 off (DampingKeepsTheUndamped...):
// six times the bound.
constexpr double kDecayTol = 1e-5;  // relative

Decay composite_decay(const std::string& scenario, const std::vector<std::string>& set = {},
                      const Eigen::VectorXd& q_target = {}) {
  const Scenario sc = load_scenario(scenario, set);
  DecayMeter meter(30, 55, q_target);
  Decay d;
  d.r = run_scenario(sc, {&meter});
  d.measured = meter.slope();
  const auto& target = d.r.controller["targets"].back();
  d.sampled = slowest(target["sampled_poles"]);
  d.predicted = slowest(target["predicted_poles"]);
  return d;
}

class ModelVariants : public CliTest {
 protected:
  // models/acrobot.xml edited by `change`, and the composite Acrobot scenario on it
  std::string acrobot(const std::string& name,
                      const std::function<std::string(std::string)>& change) {
    write(name + ".xml", change(slurp(model_path("acrobot.xml"))));
    const std::string scenario = slurp(model_path("scenarios/composite-acrobot.xml"));
    return write(name + "-scenario.xml", edit(scenario, "../acrobot.xml", name + ".xml")).string();
  }
  std::string gymnast(const std::string& name, const std::string& from, const std::string& to) {
    return write(name + ".xml", edit(slurp(model_path("gymnast-grm1.xml")), from, to)).string();
  }
};

TEST(UserModel, AcrobotFromAnotherFolderLoadsWithItsOwnIncludes) {
  const Scenario sc = load_scenario(tests_model("user-scenarios/composite-user-acrobot.xml"));
  const mjModel* m = sc.model.get();
  EXPECT_EQ(sc.chain.n, 2);
  EXPECT_EQ(sc.chain.convention, Convention::chain);
  EXPECT_NEAR((sc.chain.axis - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-15);
  EXPECT_EQ(m->opt.timestep, 0.01);
  EXPECT_GE(m->nmat, 2);                    // from common/materials.xml
  EXPECT_GE(m->ntex, 2);                    // the skybox and the floor's grid
  EXPECT_EQ(m->vis.global.offwidth, 1280);  // common/visual.xml
  // gear 2, ctrlrange +-1: +-2 N m at the elbow
  EXPECT_EQ(sc.chain.u_lower[0], -2);
  EXPECT_EQ(sc.chain.u_upper[0], 2);
  EXPECT_TRUE(sc.chain.u_limited);
  // the floor is there, but the constraint solver is off: nothing non-smooth
  EXPECT_TRUE(nonsmooth_constraints(m).empty());
  EXPECT_EQ(m->dof_damping[0], 0.05);
}

// joint torque = gear x gain x ctrl within ctrlrange and forcerange, several motors adding up;
// Simulator::torque() against MuJoCo's own qfrc_actuator after a step
TEST(UserModel, TheAppliedTorqueIsMujocosActuatorForce) {
  const Scenario sc = load_scenario(tests_model("user-scenarios/composite-user-acrobot.xml"));
  Section none;
  none.enabled = false;
  Simulator sim(sc.model.get(), none);
  for (double tau : {1.5, 5.0, -7.0, 0.0, -0.3}) {
    sim.set_state(0, vec({0.1, 0.2}), vec({0, 0}));
    sim.set_torque(vec({tau}));
    EXPECT_EQ(sim.torque()[0], std::clamp(tau, -2.0, 2.0));
    sim.step();
    EXPECT_EQ(sim.ctrl()[0], std::clamp(tau, -2.0, 2.0) / 2);
    EXPECT_EQ(sim.data()->qfrc_actuator[1], sim.torque()[0]) << tau;
  }
  // gear 3 with forcerange +-0.5 beside a gear -1 motor with ctrlrange [0, 2] on one joint
  std::string xml = slurp(model_path("acrobot.xml"));
  xml = edit(xml, R"(<motor name="u2" joint="q2"/>)",
             R"(<motor joint="q2" gear="3" forcelimited="true" forcerange="-0.5 0.5"/>
                <motor joint="q2" gear="-1" ctrllimited="true" ctrlrange="0 2"/>)");
  const ModelPtr m = load_model_from_string(xml, "two motors");
  const ChainInfo chain = inspect_chain(m.get());
  EXPECT_EQ(chain.u_lower[0], -3.5);
  EXPECT_EQ(chain.u_upper[0], 1.5);
  Simulator two(m.get(), none);
  for (double tau : {1.0, -3.0, -9.0, 4.0}) {
    two.set_state(0, vec({0.1, 0.2}), vec({0, 0}));
    two.set_torque(vec({tau}));
    EXPECT_NEAR(two.torque()[0], std::clamp(tau, -3.5, 1.5), 1e-15) << tau;
    two.step();
    EXPECT_EQ(two.data()->qfrc_actuator[1], two.torque()[0]) << tau;
  }
}

// A law commanding a torque that never leaves +-29.34 N m.
class SwayLaw final : public StepLaw {
 public:
  void at_step(const StepState& state, StepCommand& out) override {
    out.u = vec({29.34 * std::sin(3 * state.t)});
    out.stop.clear();
  }
};

// issue 25: a motor of gear 50 and ctrlrange +-3 (+-150 N m) commanded within its range is not
// saturated, though tau / 50 * 50 need not give tau back to the last bit
TEST(UserModel, SaturationIsCountedOnlyWhereTheRangeBinds) {
  std::string xml = slurp(model_path("acrobot.xml"));
  xml = edit(xml, R"(<motor name="u2" joint="q2"/>)",
             R"(<motor name="u2" joint="q2" gear="50" ctrllimited="true" ctrlrange="-3 3"/>)");
  const ModelPtr m = load_model_from_string(xml, "gear 50");
  Section none;
  none.enabled = false;
  Simulator sim(m.get(), none);
  for (double tau : {29.34, -149.9, 0.1234567, 150.0, -150.0}) {
    sim.set_torque(vec({tau}));
    EXPECT_FALSE(sim.saturates()) << tau;
  }
  for (double tau : {150.0001, -200.0}) {
    sim.set_torque(vec({tau}));
    EXPECT_TRUE(sim.saturates()) << tau;
    EXPECT_EQ(sim.torque()[0], std::clamp(tau, -150.0, 150.0));
  }
  RunSpec spec{m.get(), none, vec({0.05, 0.1}), vec({0, 0}), {}, {}};
  spec.settings.duration = 5;
  SwayLaw law;
  const RunResult r = run_closed_loop(spec, &law);
  EXPECT_EQ(r.saturated_steps, 0);
  EXPECT_EQ(r.steps, 5000);
}

// issue 25: a range that excludes zero (gear 100, ctrlrange [0.5, 3]: 50..300 N m) applies 50 N m
// from the first step of a free run, as MuJoCo's clamp of ctrl = 0 does, and every step of it
// counts as saturated
TEST(UserModel, ARangeThatExcludesZeroAppliesItsNearestFromTheFirstStep) {
  std::string xml = slurp(model_path("acrobot.xml"));
  xml = edit(xml, R"(<motor name="u2" joint="q2"/>)",
             R"(<motor name="u2" joint="q2" gear="100" ctrllimited="true" ctrlrange="0.5 3"/>)");
  const ModelPtr m = load_model_from_string(xml, "range without zero");
  Section none;
  none.enabled = false;
  {
    Simulator sim(m.get(), none);
    EXPECT_EQ(sim.torque()[0], 50.0);
    EXPECT_TRUE(sim.saturates());
  }
  // the free run against a plain mj_step loop (ctrl = 0, clamped by MuJoCo), bit for bit
  RunSpec spec{m.get(), none, vec({0.05, 0.1}), vec({0, 0}), {}, {}};
  spec.settings.duration = 1;
  const RunResult r = run_closed_loop(spec, std::monostate{});
  EXPECT_EQ(r.saturated_steps, r.steps);
  EXPECT_EQ(r.max_abs_u, 50.0);
  const DataPtr data = make_data(m.get());
  mjData* d = data.get();
  d->qpos[0] = 0.05, d->qpos[1] = 0.1;
  for (long i = 0; i < r.steps; ++i) mj_step(m.get(), d);
  // (the loop's last step ends on the duration exactly, a step shorter by rounding: measured
  // 6e-14 apart after the chain's 7 revolutions; the tolerance, 1e-11 relative, is 10^4 above)
  EXPECT_NEAR(r.final_state[0], d->qpos[0], 1e-11 * std::abs(d->qpos[0]));
  EXPECT_NEAR(r.final_state[1], d->qpos[1], 1e-11 * std::abs(d->qpos[1]));
  EXPECT_NEAR(r.final_state[3], d->qvel[1], 1e-11 * std::abs(d->qvel[1]));
  std::printf("range without zero: |dq1| = %.3g, |dq2| = %.3g, |dqd2| = %.3g\n",
              std::abs(r.final_state[0] - d->qpos[0]), std::abs(r.final_state[1] - d->qpos[1]),
              std::abs(r.final_state[3] - d->qvel[1]));
}

// the shipped acrobot with `extra` before </mujoco>, written as `name` in `dir`
std::string acrobot_with(const testing::TempDir& dir, const std::string& name,
                         const std::string& extra) {
  const std::string path = (dir / name).string();
  std::ofstream(path) << edit(slurp(model_path("acrobot.xml")), "</mujoco>", extra + "</mujoco>");
  return path;
}

bool has_note(const Scenario& s, const std::string& part) {
  for (const std::string& n : s.notes) {
    if (n.find(part) != std::string::npos) return true;
  }
  return false;
}

// issue 25: the only keyframe is the start whatever its name (and says so); several without
// one named `initial` are refused in one line
TEST(UserModel, TheOnlyKeyframeIsTheStartAndSeveralNeedOneNamedInitial) {
  const testing::TempDir dir;
  for (const std::string& key :
       {std::string(R"(<key qpos="0.3 -0.2" qvel="0.1 0"/>)"),
        std::string(R"(<key name="start" qpos="0.3 -0.2" qvel="0.1 0"/>)")}) {
    const Scenario s =
        load_scenario(acrobot_with(dir, "one.xml", "<keyframe>" + key + "</keyframe>"));
    EXPECT_EQ(s.initial_qpos(), vec({0.3, -0.2}));
    EXPECT_EQ(s.initial_qvel(), vec({0.1, 0}));
    EXPECT_TRUE(has_note(s, "the start is the model's only keyframe")) << key;
  }
  const std::string two = acrobot_with(dir, "two.xml", R"(<keyframe><key name="a" qpos="0.3 0"/>
      <key name="b" qpos="0.1 0"/></keyframe>)");
  try {
    load_scenario(two);
    FAIL() << "two keyframes, none named initial";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("2 keyframes and none named `initial`"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
  const Scenario named = load_scenario(acrobot_with(
      dir, "named.xml",
      R"(<keyframe><key name="a" qpos="0.3 0"/><key name="initial" qpos="0.1 0.05"/></keyframe>)"));
  EXPECT_EQ(named.initial_qpos(), vec({0.1, 0.05}));
  EXPECT_TRUE(named.notes.empty());
}

// issue 25: a joint limit that the motion hits is counted (steps per joint) and its work
// measured. GRM-I's free case-I motion swings q2 to +-0.125 rad; a range of +-0.1 rad is hit on
// every swing. Free and undamped, the whole energy change is the limit's work, which the ledger
// sums over the limit's steps only: the two agree to the RK4 drift of the other steps (the
// unlimited run drifts 2.4e-7 J in 20 s; measured 2.2e-6 J apart of 145 J). Observing does not
// change the motion: the run ends where a plain mj_step loop does.
TEST(UserModel, AJointLimitThatActsIsCountedWithItsWork) {
  const std::string grm1 = slurp(model_path("gymnast-grm1.xml"));
  for (const double range : {0.1, 0.2}) {
    const ModelPtr m = load_model_from_string(
        edit(grm1, R"(<joint name="q2"/>)",
             fmt::format(R"(<joint name="q2" limited="true" range="{} {}"/>)", -range, range)),
        "limited q2");
    Section none;
    none.enabled = false;
    RunSpec spec{m.get(), none, vec({-M_PI, 0, 0}), vec({7.483, -0.278, 4.383}), {}, {}};
    spec.settings.duration = 20;
    const RunResult r = run_closed_loop(spec, std::monostate{});
    ASSERT_EQ(r.status, RunStatus::ok) << r.message;
    const std::vector<long> steps = r.constraints.at("limit_steps").get<std::vector<long>>();
    const double work = r.constraints.at("work").get<double>();
    const double change = r.energy_end - r.energy_start;
    std::printf("q2 within +-%.1f: limit steps %ld of %ld, work %.9g J, energy change %.9g J\n",
                range, steps[1], r.steps, work, change);
    EXPECT_EQ(steps[0], 0);
    EXPECT_EQ(steps[2], 0);
    bool noted = false;
    for (const std::string& n : r.notes)
      noted = noted || n.find("joint 2's range limit on") != std::string::npos;
    if (range < 0.125) {
      EXPECT_GT(steps[1], 0);
      EXPECT_LT(change, -1.0);  // the soft limit takes energy out
      EXPECT_NEAR(work, change, 1e-7 * std::abs(change));
      EXPECT_TRUE(noted);
    } else {
      EXPECT_EQ(steps[1], 0);
      EXPECT_EQ(work, 0.0);
      EXPECT_FALSE(noted);
    }
    EXPECT_EQ(r.final_state, plain_mj_step_end(m.get(), spec, r.steps));
  }
}

// the section joint's located value at each crossing
struct SectionStates final : RunObserver {
  std::vector<double> q1;
  void section(const SectionRecord& r) override { q1.push_back(r.qpos[0]); }
};

// issue 25: the section observes, it does not change the motion. A 60 s free run of GRM-I at 5 ms
// under each integrator, its section at the handstand crossed on every revolution, ends where a
// plain mj_step loop does, bit for bit; the crossings are still located (sections.csv's states
// lie on the section to the root finder's tolerance, 1e-14 rad past it, though MuJoCo's q1 has
// grown to 400-700 rad, whose last bit is 1e-13: the crossing is located in reduced turns).
TEST(UserModel, TheSectionDoesNotChangeTheMotionUnderAnyIntegrator) {
  const std::string grm1 = slurp(model_path("gymnast-grm1.xml"));
  for (const std::string integrator : {"Euler", "implicit", "RK4"}) {
    const ModelPtr m =
        load_model_from_string(edit(grm1, R"(timestep="0.001" integrator="RK4")",
                                    R"(timestep="0.005" integrator=")" + integrator + R"(")"),
                               integrator);
    const Section handstand{0, -M_PI, +1};
    RunSpec spec{m.get(), handstand, vec({-M_PI, 0, 0}), vec({7.483, -0.278, 4.383}), {}, {}};
    spec.settings.duration = 60;  // 65-109 revolutions: MuJoCo's q1 grows to 400-700 rad
    SectionStates located;
    const RunResult r = run_closed_loop(spec, std::monostate{}, {&located});
    ASSERT_EQ(r.status, RunStatus::ok) << integrator << ": " << r.message;
    EXPECT_GT(r.sections, 5) << integrator;
    ASSERT_EQ(located.q1.size(), static_cast<size_t>(r.sections));
    for (const double q1 : located.q1) EXPECT_NEAR(q1, -M_PI, 1e-14) << integrator;
    std::printf(
        "%s: largest |q1 + pi| at a crossing %.2g\n", integrator.c_str(),
        std::abs(*std::max_element(located.q1.begin(), located.q1.end(), [](double a, double b) {
          return std::abs(a + M_PI) < std::abs(b + M_PI);
        }) + M_PI));
    EXPECT_EQ(r.split_steps, 0);
    const Eigen::VectorXd plain = plain_mj_step_end(m.get(), spec, r.steps);
    Eigen::VectorXd unwrapped = r.final_state;  // the section joint's turns put back
    unwrapped[0] += 2 * M_PI * static_cast<double>(r.revolutions);
    std::printf("%s: %ld sections, q1 %.6f (mj_step %.6f)\n", integrator.c_str(), r.sections,
                unwrapped[0], plain[0]);
    EXPECT_EQ(unwrapped, plain) << integrator;
  }
}

// issue 25: MuJoCo's implicit integrator cannot step a 4-link chain at 5 ms through the fast
// motions of shoot's grid (its LU factorisation of M - h df/dqvel fails: "diagonal element too
// small"). That trajectory ends as diverged, saying why and what to change, the simulator stays
// usable, and shoot answers as on any integrator that loses energy.
TEST_F(ModelVariants, AnImplicitStepMujocoCannotTakeEndsThatTrajectoryOnly) {
  std::string xml = slurp(model_path("chain4.xml"));
  xml = edit(xml, R"(timestep="0.001" integrator="RK4")",
             R"(timestep="0.005" integrator="implicit")");
  const std::string path = write("chain4-implicit.xml", xml).string();
  const ModelPtr m = load_model(path);
  Section none;
  none.enabled = false;
  Simulator sim(m.get(), none);
  // a state and fractional step of shoot's grid, where a seed's motion has blown up (recorded
  // from `gymsim shoot` on this model): MuJoCo's step fails
  const Eigen::VectorXd q =
      vec({-9.5220478850586723, -0.34936093232884025, 3.4408395636950608, -4.3757632082286557});
  const Eigen::VectorXd v =
      vec({-53.76972312158663, 118.37605692856204, -40.099385045648496, -70.915129947503473});
  sim.set_state(0, q, v);
  ASSERT_EQ(sim.step(0.0047995817337413713), StepStatus::diverged);
  std::printf("%s\n", sim.divergence().c_str());
  EXPECT_NE(sim.divergence().find("diagonal element too small"), std::string::npos);
  EXPECT_NE(sim.divergence().find("shorten the timestep or use RK4"), std::string::npos);
  EXPECT_EQ(sim.qpos(), q);  // the state before the step
  EXPECT_EQ(sim.qvel(), v);
  // the same simulator goes on from a slow start (MuJoCo's stack given back)
  sim.set_state(0, vec({0.1, 0, 0, 0}), vec({0, 0, 0, 0}));
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(sim.step(), StepStatus::ok);
  expect_one_line_error("shoot " + path + " --qd1 7.483",
                        "the implicit integration changes the energy");
}

// the shipped model `file` with its first body turned by `degrees` about the hinge axis (0 -1 0)
std::string turned_first_link(const std::string& file, double degrees) {
  const double half = degrees * M_PI / 360;
  return edit(slurp(model_path(file)), R"(<body name="link1")",
              fmt::format(R"(<body name="link1" quat="{:.17g} 0 {:.17g} 0")", std::cos(half),
                          -std::sin(half)));
}

// issue 25: a first link placed turned about its hinge axis moves q1's origin, nothing else.
// The handstand comes from the geometry (the straight chain's centre of mass above the pivot):
// for GRM-I turned by 30, 90 and -45 degrees it is q1 = -pi - turn, the default section lies
// there, and `shoot` finds eq. (38)'s orbit from it as on the shipped model; DDFC (the fast
// case I) and composite control (Fig. 7's start) do what they do on the shipped models, from
// the same physical starts. The shipped models keep -pi and 0 exactly.
TEST_F(ModelVariants, AFirstLinkTurnedAboutItsAxisMovesOnlyTheOriginOfQ1) {
  EXPECT_EQ(load_robot(model_path("gymnast-grm1.xml")).chain.top_angle, -M_PI);
  EXPECT_EQ(load_robot(model_path("gymnast-grm2.xml")).chain.top_angle, -M_PI);
  EXPECT_EQ(load_robot(model_path("acrobot.xml")).chain.top_angle, 0.0);
  EXPECT_EQ(load_robot(model_path("chain4.xml")).chain.top_angle, 0.0);
  const Scenario shipped = load_robot(model_path("gymnast-grm1.xml"));
  const PeriodicOrbit plain = find_symmetric_orbit(shipped.model.get(), shipped.chain, 7.483);
  for (const double turn : {30.0, 90.0, -45.0}) {
    const std::string path =
        write("turned.xml", turned_first_link("gymnast-grm1.xml", turn)).string();
    const Scenario sc = load_robot(path);
    const double top = std::remainder(-M_PI - turn * M_PI / 180, 2 * M_PI);
    EXPECT_NEAR(sc.chain.top_angle, top, 1e-12) << turn;
    EXPECT_EQ(sc.chain.convention, Convention::gymnast) << turn;
    EXPECT_NEAR(sc.section().level, top, 1e-12) << turn;
    const PeriodicOrbit orbit = find_symmetric_orbit(sc.model.get(), sc.chain, 7.483);
    EXPECT_NEAR(orbit.x0[0], top, 1e-12) << turn;
    EXPECT_NEAR(orbit.period, plain.period, 1e-9) << turn;  // measured 2.4e-15 (rounding)
    EXPECT_LT((orbit.x0.tail(5) - plain.x0.tail(5)).norm(), 1e-9) << turn;
  }
  // DDFC from the fast case I's start, turned by 30 degrees
  const std::string ddfc = slurp(model_path("scenarios/ddfc-grm1-case1-fast.xml"));
  write("turned30.xml", turned_first_link("gymnast-grm1.xml", 30));
  const std::string top30 = fmt::format("{:.17g}", -M_PI - M_PI / 6 + 2 * M_PI);
  const RunResult paper =
      run_scenario(load_scenario(model_path("scenarios/ddfc-grm1-case1-fast.xml")));
  const RunResult turned = run_scenario(
      load_scenario(write("ddfc-turned.xml", edit(edit(ddfc, "../gymnast-grm1.xml", "turned30.xml"),
                                                  R"(qpos="-3.141592653589793 0.1 0.2")",
                                                  "qpos=\"" + top30 + R"( 0.1 0.2")"))
                        .string()));
  ASSERT_TRUE(paper.converged && turned.converged);
  std::printf("DDFC case I fast: converged at %.9f s, turned by 30 degrees %.9f s\n",
              paper.t_converged, turned.t_converged);
  EXPECT_NEAR(turned.t_converged, paper.t_converged, 1e-6);
  // composite control of the Acrobot turned by -30 degrees, from Fig. 7's (0.4, 2.0)
  write("acrobot-turned.xml", turned_first_link("acrobot.xml", -30));
  const std::string composite = slurp(model_path("scenarios/composite-acrobot.xml"));
  const RunResult upright =
      run_scenario(load_scenario(model_path("scenarios/composite-acrobot.xml")));
  const RunResult tilted = run_scenario(load_scenario(
      write("composite-turned.xml",
            edit(edit(composite, "../acrobot.xml", "acrobot-turned.xml"), R"(qpos="0.4 2.0")",
                 fmt::format(R"(qpos="{:.17g} 2.0")", 0.4 + M_PI / 6)))
          .string()));
  ASSERT_TRUE(upright.converged && tilted.converged);
  EXPECT_NEAR(tilted.t_converged, upright.t_converged, 1e-6);
  EXPECT_NEAR(tilted.final_state[0], M_PI / 6, 1e-6);
}

// issue 25: another program's <custom> entries (Gymnasium's frame_skip) are ignored with a note;
// a misspelt gymsim name is still refused
TEST(UserModel, OtherProgramsCustomEntriesAreIgnoredAndMisspeltOnesRefused) {
  const testing::TempDir dir;
  const Scenario s = load_scenario(acrobot_with(
      dir, "gym.xml",
      R"(<custom><numeric name="frame_skip" data="5"/><text name="render_mode" data="rgb"/>
         <text name="controller" data="composite"/></custom>)"));
  EXPECT_EQ(s.controller(), "composite");
  EXPECT_TRUE(has_note(s, "frame_skip, render_mode"));
  for (const std::string& wrong : {std::string(R"(<numeric name="ddfc.epslion" data="1"/>)"),
                                   std::string(R"(<text name="controler" data="ddfc"/>)"),
                                   std::string(R"(<numeric name="run.duraton" data="3"/>)")}) {
    EXPECT_THROW(load_scenario(acrobot_with(dir, "typo.xml", "<custom>" + wrong + "</custom>")),
                 FieldError)
        << wrong;
  }
  // an override names gymsim's parameters only
  EXPECT_THROW(load_scenario(model_path("acrobot.xml"), {"frame_skip=5"}), FieldError);
}

// issue 25: a default that is a time follows the model's step: the pulse of `linearize` is five
// of dm_control-like acrobot's 10 ms steps, not the 5 ms the paper's 1 ms step gives
TEST(UserModel, TheDefaultPulseIsFiveModelSteps) {
  const Scenario sc = load_scenario(tests_model("user-acrobot/acrobot.xml"));
  ASSERT_EQ(sc.model->opt.timestep, 0.01);
  const PoincareLinearization lin =
      linearize_poincare_map(sc.model.get(), sc.section(), vec({0, 0.5, 3, 0}));
  EXPECT_EQ(lin.tau, 0.05);
  EXPECT_TRUE(lin.B.allFinite());
  EXPECT_GT(lin.B.norm(), 0);
  const Scenario grm1 = load_robot(model_path("gymnast-grm1.xml"));
  EXPECT_EQ(pulse_length({}, grm1.model->opt.timestep), 0.005);
}

// the issue's 10 ms figure: the law held over 10 ms decays at the sampled loop's slow pole
// (-0.824 /s), not at the continuous one (-0.866 /s)
TEST(UserModel, CompositeDecaysAtTheSampledLoopsPoleAtTenMilliseconds) {
  const Decay d = composite_decay(tests_model("user-scenarios/composite-user-acrobot.xml"));
  std::printf("user acrobot: measured %.4f /s, sampled %.4f /s, continuous %.4f /s\n", d.measured,
              d.sampled, d.predicted);
  EXPECT_EQ(d.r.status, RunStatus::ok);
  EXPECT_TRUE(d.r.converged);
  EXPECT_LE(d.r.max_abs_u, 2.0);
  EXPECT_NEAR(d.measured, d.sampled, kDecayTol * std::abs(d.sampled));
  EXPECT_GT(std::abs(d.measured - d.predicted), 0.03 * std::abs(d.predicted));
}

// damping 0.1 and 1.0 on both joints, the passive pivot included: the same slow decay as the
// undamped Acrobot (the law compensates), and each decay the one its sampled poles predict
TEST_F(ModelVariants, DampingKeepsTheUndampedSlowDecay) {
  const std::vector<std::string> start = {"initial.qpos=0.1,0.2"};
  const Decay plain = composite_decay(acrobot("plain", [](std::string s) { return s; }), start);
  for (const char* b : {"0.1", "1.0"}) {
    const Decay d = composite_decay(acrobot(fmt::format("damped{}", b),
                                            [&](std::string s) {
                                              return edit(s, R"(damping="0")",
                                                          fmt::format(R"(damping="{}")", b));
                                            }),
                                    start);
    std::printf("damping %s: measured %.4f /s (undamped %.4f), sampled %.4f /s\n", b, d.measured,
                plain.measured, d.sampled);
    EXPECT_EQ(d.r.status, RunStatus::ok) << d.r.message;
    // the damped decay is the undamped one to 6e-5 relative (measured, both dampings); 1e-3
    EXPECT_NEAR(d.measured, plain.measured, 1e-3 * std::abs(plain.measured)) << b;
    EXPECT_NEAR(d.measured, d.sampled, kDecayTol * std::abs(d.sampled)) << b;
  }
}

// steps of 2 and 10 ms, Euler, armature, a spring on the elbow, gear 2: each converges, decays at
// its sampled slow pole; gear 2 is the same motion as gear 1 to the bit (ctrl = tau/2 is exact)
TEST_F(ModelVariants, AnyStepIntegratorArmatureSpringOrGear) {
  using Change = std::function<std::string(std::string)>;
  const std::vector<std::pair<std::string, Change>> variants = {
      {"h2", [](std::string s) { return edit(s, R"(timestep="0.001")", R"(timestep="0.002")"); }},
      {"h10", [](std::string s) { return edit(s, R"(timestep="0.001")", R"(timestep="0.01")"); }},
      {"euler",
       [](std::string s) { return edit(s, R"(integrator="RK4")", R"(integrator="Euler")"); }},
      {"armature", [](std::string s) { return edit(s, R"(armature="0")", R"(armature="0.1")"); }},
      {"spring",
       [](std::string s) {
         return edit(s, R"(<joint name="q2"/>)", R"(<joint name="q2" stiffness="5"/>)");
       }},
      {"gear2", [](std::string s) { return edit(s, R"(<motor gear="1")", R"(<motor gear="2")"); }},
  };
  const Decay plain = composite_decay(acrobot("plain", [](std::string s) { return s; }));
  for (const auto& [name, change] : variants) {
    const Decay d = composite_decay(acrobot(name, change));
    std::printf("%s: measured %.4f /s, sampled %.4f /s, max |u| %.1f N m\n", name.c_str(),
                d.measured, d.sampled, d.r.max_abs_u);
    EXPECT_EQ(d.r.status, RunStatus::ok) << name << ": " << d.r.message;
    EXPECT_TRUE(d.r.converged) << name;
    EXPECT_NEAR(d.measured, d.sampled, kDecayTol * std::abs(d.sampled)) << name;
    if (name == "gear2") {
      EXPECT_EQ(d.r.final_state, plain.r.final_state);
    }
  }
}

// hinges about x instead of -y (the model turned 90 degrees about z): the same motion in q
TEST_F(ModelVariants, AnyHingeAxisGivesTheSameMotion) {
  const Decay plain = composite_decay(acrobot("plain", [](std::string s) { return s; }));
  const Decay turned = composite_decay(acrobot("axis-x", [](std::string s) {
    s = edit(s, R"(axis="0 -1 0")", R"(axis="1 0 0")");
    return edit(s, R"(fromto="0 -0.08 0 0 0.08 0")", R"(fromto="-0.08 0 0 0.08 0 0")");
  }));
  EXPECT_EQ(turned.r.status, RunStatus::ok);
  // measured 2.7e-21: the same sums in other axes; 1e-9 is the regression pins' room for
  // another libm (tests/support/pins.h), far below any change of the motion
  EXPECT_LT((turned.r.final_state - plain.r.final_state).cwiseAbs().maxCoeff(), 1e-9);
}

// a +-50 N m motor cannot do the Fig. 7 transient: the run says the actuators are too weak, the
// applied torque stays within the range, the commanded one is logged beside it
TEST_F(ModelVariants, TooWeakActuatorsAreNamedNotSingular) {
  const std::string scenario = acrobot("weak", [](std::string s) {
    return edit(s, R"(<motor gear="1" ctrllimited="false"/>)",
                R"(<motor gear="1" ctrllimited="true" ctrlrange="-50 50"/>)");
  });
  const Decay d = composite_decay(scenario);
  EXPECT_NE(d.r.status, RunStatus::ok);
  EXPECT_NE(d.r.message.find("too weak"), std::string::npos) << d.r.message;
  EXPECT_EQ(d.r.controller["failure"], "actuator_limit");
  EXPECT_LE(d.r.max_abs_u, 50);
  EXPECT_GT(d.r.max_abs_u_commanded, 50);
  EXPECT_GT(d.r.saturated_steps, 0);
  const auto out = dir_ / "weak-run";
  const testing::Result r = gymsim("run " + scenario + " --out " + out.string());
  EXPECT_EQ(r.code, 3);
  const std::string csv = slurp(out / "trajectory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,q1,q2,qd1,qd2,u2,revolutions,u2_cmd");
  // a law limit above the model's is refused
  expect_one_line_error("run " + scenario + " --set composite.u_max=80", "beyond the torque range");
}

TEST_F(ModelVariants, ShootFailsWhereThereIsNoOrbitAndSaysWhy) {
  expect_one_line_error(
      "shoot " + gymnast("damped", R"(damping="0")", R"(damping="0.1")") + " --qd1 7.483",
      "joint damping");
  expect_one_line_error("shoot " +
                            gymnast("euler", R"(integrator="RK4")", R"(integrator="Euler")") +
                            " --qd1 7.483 --guess=-0.278,4.383",
                        "Euler");
  expect_one_line_error("shoot " + model_path("gymnast-grm1.xml") + " --qd1 7.483 --tol 1e-15",
                        "--tol");
  const testing::Result ok = gymsim("shoot " + model_path("gymnast-grm1.xml") + " --qd1 7.483");
  EXPECT_EQ(ok.code, 0) << ok.err;
  // a 2 ms step keeps the orbit
  EXPECT_EQ(gymsim("shoot " + gymnast("h2", R"(timestep="0.001")", R"(timestep="0.002")") +
                   " --qd1 7.483")
                .code,
            0);
}

TEST_F(ModelVariants, ContactsAreReportedAndRefusedWhereTheMapMustBeSmooth) {
  const std::string model =
      write("contacts.xml", edit(slurp(tests_model("user-acrobot/acrobot.xml")),
                                 R"(<flag constraint="disable"/>)", ""))
          .string();
  // the file moved, so its includes must be found: copy common/ beside it
  testing::fs::copy(tests_model("user-acrobot/common"), dir_ / "common");
  const std::vector<std::string> found = nonsmooth_constraints(load_model(model).get());
  ASSERT_FALSE(found.empty());
  EXPECT_NE(found.front().find("contacts can act between geoms"), std::string::npos)
      << found.front();
  expect_one_line_error("shoot " + model + " --qd1 6", "needs a smooth model");
  const testing::Result r = gymsim("run " + model + " --duration 1 --out " + (dir_ / "r").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("note: MuJoCo simulates it"), std::string::npos) << r.err;
  EXPECT_NE(slurp(dir_ / "r" / "summary.json").find("contacts can act"), std::string::npos);
}

// the input difference stays inside a +-0.05 N m range: B is the unlimited model's B
TEST_F(ModelVariants, LinearizeDifferencesInsideTheActuatorRange) {
  const ModelPtr plain = load_model(model_path("gymnast-grm1.xml"));
  const ChainInfo chain = inspect_chain(plain.get());
  const PeriodicOrbit orbit = find_symmetric_orbit(plain.get(), chain, 7.483);
  const ModelPtr limited =
      load_model(gymnast("limited", R"(<motor gear="1" ctrllimited="false"/>)",
                         R"(<motor gear="1" ctrllimited="true" ctrlrange="-0.05 0.05"/>)"));
  const Section section{0, chain.top_angle, 1};
  LinearizeOptions o;
  o.tau = 0.005;
  const PoincareLinearization a = linearize_poincare_map(plain.get(), section, orbit.x0, o);
  const PoincareLinearization b = linearize_poincare_map(limited.get(), section, orbit.x0, o);
  EXPECT_EQ(b.input_steps.maxCoeff(), 0.025);
  // the same finite differences on both: measured 8.5e-9 relative in B, 0 in A
  EXPECT_LT((a.B - b.B).norm(), 1e-6 * a.B.norm()) << a.B << "\n" << b.B;
  EXPECT_LT((a.A - b.A).norm(), 1e-9 * a.A.norm());
}

// DDFC's pulses are joint torques: on gear 2 the run is the gear-1 run to the bit
TEST_F(ModelVariants, DdfcCommandsJointTorquesWhateverTheGear) {
  const std::string model = gymnast("gear2", R"(<motor gear="1" ctrllimited="false"/>)",
                                    R"(<motor gear="2" ctrllimited="false"/>)");
  const std::string scenario =
      write("ddfc-gear2.xml",
            edit(slurp(model_path("scenarios/ddfc-grm1-case1.xml")), "../gymnast-grm1.xml", model))
          .string();
  const RunResult one =
      run_scenario(load_scenario(model_path("scenarios/ddfc-grm1-case1.xml"), {"run.duration=20"}));
  const RunResult two = run_scenario(load_scenario(scenario, {"run.duration=20"}));
  EXPECT_GT(one.max_abs_u, 0);
  EXPECT_EQ(one.final_state, two.final_state);
  EXPECT_EQ(one.max_abs_u, two.max_abs_u);
  // a law limit beyond the model's +-10 N m is refused
  const std::string weak = gymnast("gear2-limited", R"(<motor gear="1" ctrllimited="false"/>)",
                                   R"(<motor gear="2" ctrllimited="true" ctrlrange="-5 5"/>)");
  const std::string limited =
      write("ddfc-limited.xml", edit(slurp(scenario), model, weak)).string();
  expect_one_line_error("run " + limited + " --set ddfc.u_max=50", "ddfc.u_max");
}

TEST_F(ModelVariants, ActuatorsThatAreNotMotorsAreRefusedInOneLine) {
  const std::string xml = slurp(model_path("acrobot.xml"));
  const auto servo = write("servo.xml", edit(xml, R"(<motor name="u2" joint="q2"/>)",
                                             R"(<position name="u2" joint="q2" kp="10"/>)"));
  expect_one_line_error("shoot " + servo.string() + " --qd1 6", "is not a motor");
  const auto pivot =
      write("pivot.xml", edit(xml, R"(<motor name="u2" joint="q2"/>)",
                              R"(<motor name="u2" joint="q2"/><motor joint="q1"/>)"));
  expect_one_line_error("shoot " + pivot.string() + " --qd1 6", "first joint must be passive");
  const auto none = write("none.xml", edit(xml, R"(<motor name="u2" joint="q2"/>)", ""));
  expect_one_line_error("shoot " + none.string() + " --qd1 6", "joint 2 has no actuator");
}

}  // namespace
}  // namespace gymsim

namespace gymsim {
namespace {

// The free Acrobot's symmetric orbit through the top (qd1 = 6) and its A, B on each variant:
// gear, limits and the axis change nothing (the same x0, A and B); armature and a spring change
// the orbit; damping and Euler have none; a 10 ms RK4 step closes it only to 4e-6.
TEST_F(ModelVariants, ShootAndLinearizeOnEveryAcrobotVariant) {
  const std::string xml = slurp(model_path("acrobot.xml"));
  auto model = [&](const std::string& from, const std::string& to) {
    return load_model_from_string(from.empty() ? xml : edit(xml, from, to), "variant");
  };
  ShootOptions shoot;
  shoot.guess = vec({-0.915});
  LinearizeOptions lin;
  lin.tau = 0.005;
  const ModelPtr plain = model("", "");
  const ChainInfo chain = inspect_chain(plain.get());
  const Section top{0, chain.top_angle, 1};
  const PeriodicOrbit reference = find_symmetric_orbit(plain.get(), chain, 6, shoot);
  const PoincareLinearization at = linearize_poincare_map(plain.get(), top, reference.x0, lin);
  const std::vector<std::pair<std::string, std::string>> same = {
      {R"(<motor gear="1")", R"(<motor gear="2")"},
      {R"(<motor gear="1" ctrllimited="false"/>)",
       R"(<motor gear="1" ctrllimited="true" ctrlrange="-50 50"/>)"},
      {R"(axis="0 -1 0")", R"(axis="1 0 0")"}};
  for (const auto& [from, to] : same) {
    const ModelPtr m = model(from, to);
    const PeriodicOrbit o = find_symmetric_orbit(m.get(), inspect_chain(m.get()), 6, shoot);
    // measured 2.3e-15 (rounding); 1e-9 as above, 1e3 below the shooting's 1e-6 return
    EXPECT_LT((o.x0 - reference.x0).cwiseAbs().maxCoeff(), 1e-9) << to;
    const PoincareLinearization l = linearize_poincare_map(m.get(), top, o.x0, lin);
    // the same orbit to 2e-15: A and B agree to 3.8e-11 relative (measured); the finite
    // differences' rounding eps |P| / delta is ~1e-9 of them, the bound 1e-7
    EXPECT_LT((l.B - at.B).norm(), 1e-7 * at.B.norm()) << to;
    EXPECT_LT((l.A - at.A).norm(), 1e-7 * at.A.norm()) << to;
  }
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {R"(armature="0")", R"(armature="0.1")"},
           {R"(<joint name="q2"/>)", R"(<joint name="q2" stiffness="5"/>)"},
           {R"(timestep="0.001")", R"(timestep="0.002")"}}) {
    const ModelPtr m = model(from, to);
    const PeriodicOrbit o = find_symmetric_orbit(m.get(), inspect_chain(m.get()), 6, shoot);
    EXPECT_LT(o.residual, 1e-6) << to;
    if (to.find("timestep") == std::string::npos) {
      EXPECT_GT(std::abs(o.x0[3] - reference.x0[3]), 0.1) << to;  // another chain, another orbit
    } else {
      // the same orbit, a coarser step: RK4's O(h^4) moves it 5.0e-8 (measured); 1e-6
      EXPECT_LT(std::abs(o.x0[3] - reference.x0[3]), 1e-6);
    }
  }
  for (const auto& [from, to, says] : std::vector<std::array<std::string, 3>>{
           {R"(damping="0")", R"(damping="0.1")", "joint damping"},
           {R"(integrator="RK4")", R"(integrator="Euler")", "Euler"},
           {R"(timestep="0.001")", R"(timestep="0.01")", "shorten the step"}}) {
    const ModelPtr m = model(from, to);
    try {
      find_symmetric_orbit(m.get(), inspect_chain(m.get()), 6, shoot);
      ADD_FAILURE() << to << " has no orbit, but shooting found one";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
}

// a spring on the pivot (k1 = 2 N m/rad about 0.1 rad): the upright target leans so gravity
// holds the spring, 3 g sin q1 = k1 (q1 - 0.1) for the point-mass Acrobot (V = 3 g cos q1), and
// the law still converges there at its sampled slow pole
TEST_F(ModelVariants, APivotSpringMovesTheBalanceWhereGravityHoldsIt) {
  const std::string scenario = acrobot("pivot-spring", [](std::string s) {
    return edit(s, R"(<joint name="q1"/>)", R"(<joint name="q1" stiffness="2" springref="0.1"/>)");
  });
  double q1 = 0;  // Newton on 3 g sin q1 - 2 (q1 - 0.1) = 0
  for (int i = 0; i < 20; ++i)
    q1 -= (3 * 9.81 * std::sin(q1) - 2 * (q1 - 0.1)) / (3 * 9.81 * std::cos(q1) - 2);
  const Decay d = composite_decay(scenario, {"initial.qpos=0.1,0.2"}, vec({q1, 0}));
  EXPECT_EQ(d.r.status, RunStatus::ok);
  const auto& target = d.r.controller["targets"][0]["q"];
  EXPECT_NEAR(target[0].get<double>(), q1, 1e-9);
  EXPECT_NEAR(target[1].get<double>(), 0, 1e-15);
  EXPECT_NEAR(d.r.final_state[0], q1, 1e-6);
  EXPECT_NEAR(d.measured, d.sampled, kDecayTol * std::abs(d.sampled));
}

}  // namespace
}  // namespace gymsim
