// DDFC on the closed loop it promises: every shipped scenario's linear closed
// loop is Schur, and the nonlinear runs converge.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <complex>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>

#include "controllers/pole_placement.h"
#include "plugins/analysis/periodic_orbit.h"
#include "plugins/base/field_error.h"
#include "plugins/control/ddfc/ddfc_auto_design.h"
#include "plugins/control/ddfc/ddfc_design.h"
#include "plugins/control/ddfc/ddfc_module.h"
#include "plugins/mujoco/model_builder.h"
#include "plugins/scenario/parameter_table.h"
#include "plugins/scenario/scenario_run.h"
#include "tests/support/pins.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;

// the orbit of eq. (38) I (qd1 = 7.483) at the section, off by `offset` in every component but q1
Eigen::VectorXd case1_orbit_off_by(double offset) {
  const Scenario plain = load_scenario(model_path("scenarios/ddfc-grm1-case1.xml"));
  ShootOptions shoot;
  shoot.guess = testing::vec({-0.278, 4.383});
  Eigen::VectorXd x = find_symmetric_orbit(plain.model.get(), plain.chain, 7.483, shoot).x0;
  x.tail(5).array() += offset;
  return x;
}

const char* kScenarios[] = {"scenarios/ddfc-grm1-case1.xml",
                            "scenarios/ddfc-grm1-case2.xml",
                            "scenarios/ddfc-grm2.xml",
                            "scenarios/ddfc-grm1-case1-fast.xml",
                            "scenarios/ddfc-grm1-case2-fast.xml",
                            "scenarios/ddfc-grm2-fast.xml"};

// records the input seen at every step, to check where pulses start and end
class InputLog final : public RunObserver {
 public:
  void sample(double t, const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd& u,
              const Eigen::VectorXd&, long) override {
    samples.emplace_back(t, u.cwiseAbs().maxCoeff());
  }
  void section(const SectionRecord& r) override { sections.push_back(r); }
  std::vector<std::pair<double, double>> samples;
  std::vector<SectionRecord> sections;
};

TEST(DdfcRun, EveryShippedScenarioIsSchur) {
  for (const char* file : kScenarios) {
    const Scenario sc = load_scenario(model_path(file));
    const DdfcDesign d =
        design_ddfc(sc.model.get(), sc.chain, sc.section(),
                    read_ddfc_settings(sc.params, sc.initial_qvel()[0], sc.model->opt.timestep));
    std::printf("%s: spectral radius of A_c %.6f\n", file, d.spectral_radius);
    EXPECT_TRUE(d.schur) << file;
    EXPECT_LT(d.spectral_radius, 1.0) << file;
    // eig(A_c) = eig(Ar + Br K) U {0 (2 dim times)}: nothing else crept in
    const Eigen::VectorXcd placed =
        Eigen::EigenSolver<Eigen::MatrixXd>(d.A + d.B * d.K, false).eigenvalues();
    Eigen::VectorXcd expected = Eigen::VectorXcd::Zero(d.spectrum.size());
    expected.head(placed.size()) = placed;
    // the zero eigenvalue is defective (Jordan blocks of size 2), so its computed
    // copies scatter by ~sqrt(eps |A_c|) ~ 1e-6
    EXPECT_LT(spectrum_distance(d.spectrum, expected), 1e-5) << file;
    // on all section coordinates the family eigenvalue 1 stays: the run settles on a
    // nearby member of the family (docs/ddfc.md); to the finite differences' accuracy (measured
    // within 3.7e-10 of 1, as Linearize.FamilyEigenvalueOneAndQ1EigenvalueZero)
    EXPECT_NEAR(d.spectrum_section.cwiseAbs().maxCoeff(), 1.0, 1e-8) << file;
  }
}

TEST(DdfcRun, Grm2ConvergesWithinTwoMinutes) {
  // paper 1, Table 4 with the paper's poles, mu, epsilon and tau
  const Scenario sc = load_scenario(model_path("scenarios/ddfc-grm2.xml"), {"run.duration=120"});
  InputLog log;
  const RunResult r = run_scenario(sc, {&log});
  std::printf(
      "GRM-II: step_norm %.3g at t = %.1f s, first below 1e-6 at %.1f s, fixed point qd = (%.4f, "
      "%.4f, %.4f), "
      "max |u| %.0f N m\n",
      r.step_norm, r.t_end, r.t_converged, r.fixed_point[3], r.fixed_point[4], r.fixed_point[5],
      r.max_abs_u);
  EXPECT_EQ(r.status, RunStatus::ok);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.step_norm, 1e-6);
  // it settles on a member of the design orbit's family (the paper's is (4.530, 8.811, -6.827));
  // which member, and when, are the documented figures (docs/figures.md), to their digits
  testing::expect_figure("grm2.time", {r.t_converged});
  testing::expect_figure("grm2.fixed_point",
                         {r.fixed_point[3], r.fixed_point[4], r.fixed_point[5]});
  testing::expect_figure("grm2.max_u", {r.max_abs_u});
  // the step_norm the comparison video shows at its crossing at 50.05 s
  const auto at_50 = std::min_element(log.sections.begin(), log.sections.end(),
                                      [](const SectionRecord& a, const SectionRecord& b) {
                                        return std::abs(a.t - 50.05) < std::abs(b.t - 50.05);
                                      });
  ASSERT_NE(at_50, log.sections.end());
  EXPECT_NEAR(at_50->t, 50.05, 0.01);
  testing::expect_figure("grm2.step_norm_50", {at_50->step_norm});
}

TEST(DdfcRun, CaseIFromNearTheOrbitConverges) {
  const Eigen::VectorXd x = case1_orbit_off_by(0.01);
  const Scenario sc =
      load_scenario(model_path("scenarios/ddfc-grm1-case1.xml"),
                    {fmt::format("initial.qpos={},{},{}", x[0], x[1], x[2]),
                     fmt::format("initial.qvel={},{},{}", x[3], x[4], x[5]), "run.duration=100"});
  InputLog log;
  const RunResult r = run_scenario(sc, {&log});
  std::printf("case I from 0.01 off: step_norm %.3g, below 1e-6 from %.1f s, max |u| %.1f N m\n",
              r.step_norm, r.t_converged, r.max_abs_u);
  EXPECT_TRUE(r.converged);
  testing::expect_figure("case1.off.time", {r.t_converged});
  testing::expect_figure("case1.off.max_u", {r.max_abs_u});
  // the law acted at every crossing after the first (the start is inside epsilon)
  ASSERT_GT(log.sections.size(), 10u);
  EXPECT_FALSE(log.sections[0].active);
  for (size_t k = 1; k < log.sections.size(); ++k) EXPECT_TRUE(log.sections[k].active) << k;
}

TEST(DdfcRun, PaperCasesFromTheirOwnInitialConditionsConverge) {
  // Table 2 cases I and II from their own starts; the scenarios document what differs
  // the time, the settled state and the peak torque the docs state (docs/figures.md's ids)
  struct Case {
    const char *file, *time, *fixed_point, *max_u;
  };
  for (const Case& c :
       {Case{"scenarios/ddfc-grm1-case1.xml", "case1.time", "case1.fixed_point", "case1.max_u"},
        Case{"scenarios/ddfc-grm1-case2.xml", "case2.time", "case2.fixed_point", "case2.max_u"}}) {
    const char* file = c.file;
    const Scenario sc = load_scenario(model_path(file));
    const RunResult r = run_scenario(sc);
    std::printf(
        "%s: step_norm %.3g, below 1e-6 from %.1f s, fixed point qd = (%.4f, %.4f, %.4f), max |u| "
        "%.0f N m\n",
        file, r.step_norm, r.t_converged, r.fixed_point[3], r.fixed_point[4], r.fixed_point[5],
        r.max_abs_u);
    EXPECT_TRUE(r.converged) << file;
    testing::expect_figure(c.time, {r.t_converged});
    testing::expect_figure(c.fixed_point, {r.fixed_point[3], r.fixed_point[4], r.fixed_point[5]});
    testing::expect_figure(c.max_u, {r.max_abs_u});
  }
}

TEST(DdfcRun, PulsesLastExactlyTau) {
  const Scenario sc =
      load_scenario(model_path("scenarios/ddfc-grm2.xml"), {"run.duration=20", "run.log_dt=0"});
  InputLog log;
  run_scenario(sc, {&log});
  const double tau = sc.params.number("ddfc.tau");
  int pulses = 0;
  for (const SectionRecord& s : log.sections) {
    if (!s.active || s.u.cwiseAbs().maxCoeff() == 0) continue;
    ++pulses;
    // a sample lands exactly on t_k + tau (the pulse ends on a fractional step) ...
    bool end_found = false;
    for (const auto& [t, u] : log.samples) {
      if (t > s.t && t < s.t + tau - 1e-12) {
        EXPECT_GT(u, 0) << "pulse off early at " << t;
      }
      if (std::abs(t - (s.t + tau)) < 1e-12) end_found = true;
      // ... and after it the input is zero until the next crossing
      if (t > s.t + tau + 1e-12 && t < s.t + 0.5) {
        EXPECT_EQ(u, 0) << "pulse still on at " << t;
      }
    }
    EXPECT_TRUE(end_found) << "no step ends at t_k + tau for the crossing at " << s.t;
  }
  EXPECT_GT(pulses, 5);
}

TEST(DdfcRun, ThePapersDesignIsRefusedWithAReason) {
  const Scenario sc = load_scenario(model_path("scenarios/ddfc-grm2.xml"), {"ddfc.design=paper"});
  try {
    make_controller(sc);
    FAIL() << "the literal paper design should not be accepted";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    std::printf("paper design: %s\n", what.c_str());
    EXPECT_NE(what.find("uncontrollable"), std::string::npos) << what;
  }
}

TEST(DdfcRun, MuDoesNotChangeTheCorrectedLaw) {
  // controllers/ddfc.h: in ddfc_general mu*Dhat and mu*Bhat do not depend on mu
  const Scenario a =
      load_scenario(model_path("scenarios/ddfc-grm2.xml"), {"run.duration=10", "ddfc.mu=1"});
  const Scenario b =
      load_scenario(model_path("scenarios/ddfc-grm2.xml"), {"run.duration=10", "ddfc.mu=-1"});
  InputLog la, lb;
  run_scenario(a, {&la});
  run_scenario(b, {&lb});
  ASSERT_EQ(la.sections.size(), lb.sections.size());
  for (size_t k = 0; k < la.sections.size(); ++k) {
    EXPECT_LT((la.sections[k].u - lb.sections[k].u).norm(), 1e-9 * (1 + la.sections[k].u.norm()));
  }
}

// the closed loop's own stop conditions, which the auto design's trials use
TEST(DdfcRun, ARunStopsOnceCapturedOrEscaped) {
  const Scenario plain = load_scenario(model_path("scenarios/ddfc-grm1-case1.xml"));
  const Eigen::VectorXd x = case1_orbit_off_by(0.01);
  RunSpec spec = plain.run_spec();
  spec.qpos0 = x.head(3);
  spec.qvel0 = x.tail(3);
  spec.settings.duration = 100;
  spec.settings.converge_tol = 1e-4;
  spec.settings.stop_when_converged = true;
  spec.settings.converge_sections = 5;
  Controller controller = make_controller(plain);
  InputLog log;
  const RunResult r = run_controller(spec, controller, {&log});
  // it ends at the fifth crossing in a row below the tolerance, and counts from the first
  ASSERT_EQ(r.status, RunStatus::ok);
  const size_t n = log.sections.size();
  ASSERT_GT(n, 6u);
  for (size_t k = n - 5; k < n; ++k) EXPECT_LT(log.sections[k].step_norm, 1e-4) << k;
  EXPECT_GE(log.sections[n - 6].step_norm, 1e-4);
  EXPECT_EQ(r.t_converged, log.sections[n - 5].t);
  EXPECT_EQ(r.t_end, log.sections[n - 1].t);

  // free motion from the scenario's start: the difference stays above 0.1 and the run escapes
  RunSpec free = plain.run_spec();
  free.settings.escape_norm = 0.1;
  free.settings.escape_sections = 3;
  InputLog free_log;
  const RunResult e = run_closed_loop(free, ControlLaw{}, {&free_log});
  EXPECT_EQ(e.status, RunStatus::escaped) << e.message;
  const size_t m = free_log.sections.size();
  ASSERT_GE(m, 4u);
  for (size_t k = m - 3; k < m; ++k) EXPECT_GE(free_log.sections[k].step_norm, 0.1) << k;
  EXPECT_LT(e.t_end, free.settings.duration);
  std::printf("captured at %.2f s (stopped at %.2f s); escaped: %s\n", r.t_converged, r.t_end,
              e.message.c_str());
}

// the choice is a function of the trials, never of the threads that ran them
// An interrupt stops the automatic design on every thread, in its shooting, its linearization or
// its trials, and comes out as itself: no candidate's failure takes it for a failed design
TEST(DdfcRun, AnInterruptStopsTheAutomaticDesign) {
  const std::string path = model_path("scenarios/ddfc-grm1-case1.xml");
  // the polls of the design the candidates start from (the orbit, A and B, the capture stage)
  testing::InterruptAfter count(std::numeric_limits<long>::max());
  make_controller(load_scenario(path, {"ddfc.capture=orbit"}), {}, count.interrupt());
  const long first = count.polls();
  const Scenario sc = load_scenario(path, {"ddfc.design=auto", "ddfc.auto_threads=2"});
  for (const long allowed : {first / 10, first / 2, 3 * first}) {  // the last in the trials
    testing::InterruptAfter stop(allowed);
    EXPECT_THROW(make_controller(sc, {}, stop.interrupt()), Interrupted) << allowed;
    // at most 7 threads poll: the trials' 2, one more for each handover's linearization, and
    // the 3 callers that wait for the others
    EXPECT_LE(stop.polls(), allowed + 7);
  }
}

TEST(DdfcRun, AutoDesignIsTheSameOnAnyNumberOfThreads) {
  const Scenario sc =
      load_scenario(model_path("scenarios/ddfc-grm1-case1.xml"), {"ddfc.design=auto"});
  DdfcSettings s = read_ddfc_settings(sc.params, sc.initial_qvel()[0], sc.model->opt.timestep);
  const DdfcTrial trial{sc.initial_qpos(), sc.initial_qvel()};
  std::vector<DdfcDesign> designs;
  for (int threads : {1, 2, 4}) {
    s.auto_threads = threads;
    designs.push_back(design_ddfc_auto(sc.model.get(), sc.chain, sc.section(), s, trial));
    std::printf("%d threads: %.2f s, %s\n", threads, designs.back().design_seconds,
                designs.back().notes[2].c_str());
  }
  const DdfcDesign& one = designs[0];
  for (size_t i = 1; i < designs.size(); ++i) {
    const DdfcDesign& d = designs[i];
    ASSERT_EQ(d.K.rows(), one.K.rows());
    ASSERT_EQ(d.K.cols(), one.K.cols());
    EXPECT_EQ(0, std::memcmp(d.K.data(), one.K.data(), sizeof(double) * one.K.size()));
    EXPECT_TRUE(d.compensator.Ahat == one.compensator.Ahat);
    EXPECT_TRUE(d.compensator.Bhat == one.compensator.Bhat);
    EXPECT_TRUE(d.compensator.Chat == one.compensator.Chat);
    EXPECT_TRUE(d.compensator.Dhat == one.compensator.Dhat);
    EXPECT_EQ(d.settings.epsilon, one.settings.epsilon);
    EXPECT_EQ(to_string(d.settings.gains), std::string(to_string(one.settings.gains)));
    EXPECT_EQ(d.notes, one.notes);  // every candidate's outcome, in order
  }
  // a run reused for a larger epsilon is the run that epsilon would have had, bit for bit
  DdfcTrial every_run = trial;
  every_run.reuse_runs = false;
  s.auto_threads = 2;
  const DdfcDesign all = design_ddfc_auto(sc.model.get(), sc.chain, sc.section(), s, every_run);
  EXPECT_EQ(0, std::memcmp(all.K.data(), one.K.data(), sizeof(double) * one.K.size()));
  ASSERT_EQ(all.notes.size(), one.notes.size());
  const std::regex reused(R"( \(the run of eps [0-9.]+\))");
  for (size_t i = 0; i < one.notes.size(); ++i)
    EXPECT_EQ(all.notes[i], std::regex_replace(one.notes[i], reused, "")) << i;
  std::printf("every run made: %.2f s\n", all.design_seconds);
}

// A scenario made to capture within 100 N m (docs/ddfc.md, "Fast capture within 100 N m"),
// from its own start: it converges before t_max with no pulse beyond 100 N m, and the capture
// stage's and the schedule's fast stage's closed loops have the spectral radii designed.
void expect_capture_within_100(const char* file, const char* figure, double t_max, double capture,
                               double fast) {
  const RunResult r = run_scenario(load_scenario(model_path(file)));
  testing::expect_figure(figure, {r.t_converged});  // the time docs/figures.md states
  std::printf("%s: below 1e-6 at %.2f s, max |u| %.1f N m\n", file, r.t_converged, r.max_abs_u);
  ASSERT_EQ(r.status, RunStatus::ok) << r.message;
  EXPECT_TRUE(r.converged) << file;
  EXPECT_LT(r.t_converged, t_max) << file;
  EXPECT_LE(r.max_abs_u, 100) << file;
  // the radii placed, to place_poles()'s 1e-8 (measured within 8e-11)
  EXPECT_NEAR(r.controller["spectral_radius"].get<double>(), capture, 1e-8) << file;
  EXPECT_NEAR(r.controller["fast_stage"]["spectral_radius"].get<double>(), fast, 1e-8) << file;
}

// Case I: multipliers at 0.6, the fast stage's 0.1; from Table 2 case I's start in well under
// half the time of ddfc-grm1-case1.xml (86.6 s from this start without a torque limit).
// The time limits of these three are pins (tests/support/pins.h).
TEST(DdfcRun, FastCaptureWithinAHundredNewtonMetres) {
  expect_capture_within_100("scenarios/ddfc-grm1-case1-fast.xml", "fast.case1.own",
                            testing::pins::kFastCase1Limit, 0.6, 0.1);
}

// GRM-II: Table 4's small rotation per revolution with a faster decay (poles 0.7 +- 0.1i,
// 0.72 +- 0.1i: spectral radius |0.72 + 0.1i|), the fast stage's 0.6; from Table 4's start well
// before the shipped ddfc-grm2.xml with the same torque limit (81.6 s from this start).
TEST(DdfcRun, Grm2FastCapturesWithinAHundredNewtonMetres) {
  expect_capture_within_100("scenarios/ddfc-grm2-fast.xml", "fast.grm2.own",
                            testing::pins::kFastGrm2Limit, std::abs(std::complex(0.72, 0.1)), 0.6);
}

// Case II: 10 ms pulses, epsilon 2 and the schedule to 0.8 below 0.003 converge from Table 2
// case II's start (the shipped ddfc-grm1-case2.xml with u_max = 100: 163.0 s).
TEST(DdfcRun, Case2FastConvergesWithinAHundredNewtonMetres) {
  expect_capture_within_100("scenarios/ddfc-grm1-case2-fast.xml", "fast.case2.own",
                            testing::pins::kFastCase2Limit, 0.9, 0.8);
}

// A start that settles on another member of the family (qd1 6.23 against the design's 6.7): the
// fast stage is designed again on the orbit through the state where it takes over, and that
// design places its loop's multipliers at 0.1 on that orbit.
TEST(DdfcRun, TheFastStageIsDesignedAgainWhereItTakesOver) {
  const Scenario sc = load_scenario(model_path("scenarios/ddfc-grm1-case1-fast.xml"),
                                    {"initial.qvel=6.683,-0.9736640168902517,3.75620362314469"});
  const RunResult r = run_scenario(sc);
  ASSERT_EQ(r.status, RunStatus::ok) << r.message;
  EXPECT_TRUE(r.converged);  // measured 34.01 s
  EXPECT_LE(r.max_abs_u, 100);
  const auto at = r.controller["fast_redesigned_at_qd1"].get<std::vector<double>>();
  ASSERT_EQ(at.size(), 1u);
  EXPECT_NEAR(at[0], r.fixed_point[3], 0.02);  // taken over close to where it settles
  EXPECT_TRUE(r.controller["fast_redesign_failures"].empty());

  const DdfcDesign base =
      design_ddfc(sc.model.get(), sc.chain, sc.section(),
                  read_ddfc_settings(sc.params, sc.initial_qvel()[0], sc.model->opt.timestep));
  Eigen::VectorXd x(6);
  x << r.fixed_point[0], r.fixed_point[1], r.fixed_point[2], r.fixed_point[3], r.fixed_point[4],
      r.fixed_point[5];
  const DdfcDesign::Fast f = fast_stage_at(base, sc.model.get(), sc.chain, sc.section(), x);
  EXPECT_EQ(f.orbit_qd1, x[3]);
  EXPECT_NEAR(f.spectral_radius, 0.1, 1e-8);  // place_poles()'s 1e-8 (measured 1e-10)
  EXPECT_GT((f.K - base.fast->K).norm(), 1e-3 * base.fast->K.norm());  // not the design orbit's
}

// The schedule's settings are checked at design time, in one line each.
TEST(DdfcRun, ABadScheduleIsRefused) {
  const std::string fast = model_path("scenarios/ddfc-grm1-case1-fast.xml");
  const auto refusal = [&](std::vector<std::string> sets) {
    try {
      make_controller(load_scenario(fast, sets));
    } catch (const FieldError& e) {
      return with_field_names(e.what(), nullptr);
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal({"ddfc.fast_radius=0.7"}),
            "parameter ddfc.fast_radius = 0.7 gives a closed loop no faster than the capture "
            "stage's (spectral radius 0.7000 against 0.6000)");
  EXPECT_EQ(refusal({"ddfc.fast_below=0.3"}),
            "parameter ddfc.fast_below = 0.3 must not exceed ddfc.fast_leave = 0.2");
  EXPECT_EQ(refusal({"ddfc.fast_below=0"}), "parameter ddfc.fast_below = 0 is outside (0, inf]");
  EXPECT_EQ(refusal({"ddfc.design=paper"}),
            "parameter ddfc.fast_radius needs ddfc.design = projected or auto");
}

// The auto design's trials have their own horizon (ddfc.auto_horizon): a run of 1 s and one of
// 300 s get the same design (before, every candidate "did not converge" within a 1 s run).
TEST(DdfcRun, AutoDesignIsTheSameWhateverTheRunsDuration) {
  std::vector<nlohmann::json> designs;
  for (const char* duration : {"run.duration=1", "run.duration=300"}) {
    const Scenario sc =
        load_scenario(model_path("scenarios/ddfc-grm1-case1.xml"), {"ddfc.design=auto", duration});
    const RunResult r = run_scenario(sc);
    ASSERT_EQ(r.status, RunStatus::ok) << duration;
    designs.push_back(r.controller);
  }
  EXPECT_EQ(designs[0]["K"], designs[1]["K"]);
  EXPECT_EQ(designs[0]["epsilon"], designs[1]["epsilon"]);
  EXPECT_EQ(designs[0]["gains"], designs[1]["gains"]);
  EXPECT_EQ(designs[0]["notes"], designs[1]["notes"]);
}

TEST(DdfcRun, AutoDesignsForARobotThePaperNeverSaw) {
  // a heavier, longer gymnast made by genmodel, and nothing else given (its
  // symmetric giant swings exist at qd1 = 6 and 9 rad/s but not at 7.5 or 8)
  ChainSpec spec;
  spec.name = "other-gymnast";
  spec.links = {{7.0, 0.25, 0.65, 0.32}, {38.0, 2.2, 0.65, 0.27}, {24.0, 1.9, 0.95, 0.41}};
  const testing::TempDir dir;
  const std::string robot = (dir / "robot.xml").string();
  std::ofstream(robot) << chain_mjcf(spec);
  const Scenario bare = load_robot(robot);
  const PeriodicOrbit orbit = find_symmetric_orbit(bare.model.get(), bare.chain, 6.0);
  Eigen::VectorXd x = orbit.x0;
  x.tail(5).array() += 0.02;
  const Scenario sc = load_scenario(
      robot, {"controller=ddfc", "ddfc.design=auto", "ddfc.orbit_qd1=6", "run.duration=150",
              fmt::format("initial.qpos={},{},{}", x[0], x[1], x[2]),
              fmt::format("initial.qvel={},{},{}", x[3], x[4], x[5])});
  const RunResult r = run_scenario(sc);
  std::printf("auto design: %s\n", r.controller["notes"].dump().c_str());
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.controller["design"], "auto");
  EXPECT_TRUE(r.controller["schur"].get<bool>());
}

}  // namespace
}  // namespace gymsim
