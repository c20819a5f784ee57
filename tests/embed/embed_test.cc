// The installed interface, <gymsim/embed.h> (plugins/embed/include/gymsim/), as a program of its
// own uses it: linked to libgymsim alone (not to the static libraries the other tests use), its own
// mj_step loop, the command line's runs as the reference.
#include <gtest/gtest.h>
#include <gymsim/embed.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "doc_figures.h"  // tests/support/

namespace {

namespace fs = std::filesystem;
using ModelPtr = std::unique_ptr<mjModel, decltype(&mj_deleteModel)>;
using DataPtr = std::unique_ptr<mjData, decltype(&mj_deleteData)>;

std::string scenario(const std::string& name) {
  return std::string(GYMSIM_MODELS_DIR) + "/scenarios/" + name;
}

ModelPtr load(const std::string& path) {
  char error[1000] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error), mj_deleteModel);
  EXPECT_TRUE(m) << error;
  return m;
}

// `gymsim run` of the scenario for `seconds`: its summary.json
nlohmann::json gymsim_run(const std::string& path, double seconds) {
  const fs::path out = fs::temp_directory_path() / ("embed-test-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string command = std::string(GYMSIM_EXE) + " run " + path + " --duration " +
                              std::to_string(seconds) + " --out " + out.string() + " > /dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream f(out / "summary.json");
  nlohmann::json j = nlohmann::json::parse(f);
  fs::remove_all(out);
  return j;
}

// the program's loop: control() then mj_step, until `seconds` (whole steps)
void step_until(gymsim::EmbeddedController& c, const mjModel* m, mjData* d, double seconds) {
  const long steps = std::lround(seconds / m->opt.timestep);
  for (long i = 0; i < steps; ++i) {
    c.control(m, d);
    mj_step(m, d);
  }
}

std::vector<double> state(const mjModel* m, const mjData* d) {
  std::vector<double> x(d->qpos, d->qpos + m->nq);
  x.insert(x.end(), d->qvel, d->qvel + m->nv);
  return x;
}

// A step law (composite control) in the program's loop is the run's law: the same motion. The
// run's section is never crossed here (the acrobot does not turn over), so no step of the run
// is split. Measured: equal to the bit; 1e-9 leaves room for the JSON's 17 digits.
TEST(Embed, CompositeControlEndsWhereTheRunEnds) {
  const std::string path = scenario("composite-acrobot.xml");
  const ModelPtr m = load(path);
  const DataPtr d(mj_makeData(m.get()), mj_deleteData);
  auto c = gymsim::EmbeddedController::from_scenario(path, m.get());
  c.set_initial_state(m.get(), d.get());
  step_until(c, m.get(), d.get(), 20);
  const nlohmann::json run = gymsim_run(path, 20);
  ASSERT_EQ(run["sections"], 0);
  const std::vector<double> expected = run["final_state"];
  const std::vector<double> x = state(m.get(), d.get());
  ASSERT_EQ(x.size(), expected.size());
  for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], expected[i], 1e-9) << i;
  EXPECT_EQ(c.converged(), run["converged"].get<bool>());
  const nlohmann::json summary = nlohmann::json::parse(c.summary_json());
  EXPECT_EQ(summary["controller"], "composite");
  EXPECT_EQ(summary["steps"], run["steps"]);
  EXPECT_DOUBLE_EQ(summary["max_abs_u"].get<double>(), run["max_abs_u"].get<double>());
}

// Every scenario of docs/embedding.md's table converges in the program's loop at the time the
// table gives: DDFC's the first crossing with step_norm < 1e-6 (its pulses start up to one step
// after their crossings, which moves the transients of Table 4's gains and of case I), composite
// control's the time converged() first holds. Each runs to its time (300 s at most; beyond
// ddfc-grm2.xml's own 120 s run.duration).
TEST(Embed, EachScenarioConvergesInTheProgramsLoopAtItsDocumentedTime) {
  struct Case {
    const char* name;
    const char* row;  // of docs/embedding.md's table
  };
  for (const auto& [name, row] :
       {Case{"composite-acrobot.xml", "composite-acrobot.xml"},
        Case{"composite-chain4.xml", "composite-chain4.xml"},
        Case{"ddfc-grm2.xml", "ddfc-grm2.xml (Table 4's start and gains)"},
        Case{"ddfc-grm2-fast.xml", "ddfc-grm2-fast.xml (Table 4's start)"},
        Case{"ddfc-grm1-case1.xml", "ddfc-grm1-case1.xml"},
        Case{"ddfc-grm1-case1-fast.xml", "ddfc-grm1-case1-fast.xml"},
        Case{"ddfc-grm1-case2-fast.xml", "ddfc-grm1-case2-fast.xml"}}) {
    const std::string path = scenario(name);
    const ModelPtr m = load(path);
    const DataPtr d(mj_makeData(m.get()), mj_deleteData);
    auto c = gymsim::EmbeddedController::from_scenario(path, m.get());
    c.set_initial_state(m.get(), d.get());
    while (d->time < 300 && !c.converged()) {
      c.control(m.get(), d.get());
      mj_step(m.get(), d.get());
    }
    EXPECT_TRUE(c.converged()) << name << " at " << d->time;
    const nlohmann::json summary = nlohmann::json::parse(c.summary_json());
    EXPECT_EQ(summary["status"], "ok") << name;
    const bool ddfc = std::string(name).rfind("ddfc", 0) == 0;
    if (ddfc) {
      EXPECT_LT(c.step_norm(), 1e-6) << name;
      EXPECT_GT(summary["controller_summary"]["active_sections"].get<long>(), 0) << name;
    }
    const double t = ddfc ? summary["time_to_converge"].get<double>() : d->time;
    std::printf("%s in the program's loop: converged from %.3f s\n", name, t);
    gymsim::testing::expect_table_cell("docs/embedding.md", row, "your loop", {t});
  }
}

// A pulse starts with the first step after its crossing and lasts round(tau / h) steps
// (ddfc.tau = 5 ms, h = 1 ms: 5 steps), then the input is zero until the next crossing.
TEST(Embed, APulseStartsAtTheFirstStepAfterItsCrossingInWholeSteps) {
  const std::string path = scenario("ddfc-grm2.xml");
  const ModelPtr m = load(path);
  const DataPtr d(mj_makeData(m.get()), mj_deleteData);
  auto c = gymsim::EmbeddedController::from_scenario(path, m.get());
  c.set_initial_state(m.get(), d.get());
  const long steps_per_pulse = std::lround(0.005 / m->opt.timestep);
  long held = 0, pulses = 0;
  double q1_before = d->qpos[0];
  for (long i = 0; i < 20000; ++i) {
    c.control(m.get(), d.get());
    const bool crossed =
        std::floor((d->qpos[0] + M_PI) / (2 * M_PI)) > std::floor((q1_before + M_PI) / (2 * M_PI));
    const bool acts = std::abs(d->ctrl[0]) + std::abs(d->ctrl[1]) > 0;
    if (crossed && acts) {
      EXPECT_EQ(held, 0) << "a pulse still held at the crossing before step " << i;
      held = steps_per_pulse;
      ++pulses;
    }
    if (acts) {
      ASSERT_GT(held, 0) << "an input at step " << i << " that no crossing started";
      --held;
    } else {
      EXPECT_EQ(held, 0) << "a pulse ended early at step " << i;
      held = 0;
    }
    q1_before = d->qpos[0];
    mj_step(m.get(), d.get());
  }
  EXPECT_GT(pulses, 10);
}

// install(): through mjcb_control, once per step whatever the integrator's stages, the same
// motion as control() called before each step (to the bit).
TEST(Embed, TheInstalledCallbackIsControlOncePerStep) {
  for (const char* name : {"composite-acrobot.xml", "ddfc-grm2-fast.xml"}) {
    const std::string path = scenario(name);
    const ModelPtr m = load(path);
    const DataPtr called(mj_makeData(m.get()), mj_deleteData);
    const DataPtr installed(mj_makeData(m.get()), mj_deleteData);
    auto a = gymsim::EmbeddedController::from_scenario(path, m.get());
    auto b = gymsim::EmbeddedController::from_scenario(path, m.get());
    a.set_initial_state(m.get(), called.get());
    b.set_initial_state(m.get(), installed.get());
    step_until(a, m.get(), called.get(), 8);
    b.install(installed.get());
    for (long i = 0; i < 8000; ++i) {
      if (i % 100 == 0) mj_forward(m.get(), installed.get());  // a viewer's redraw between steps
      mj_step(m.get(), installed.get());
    }
    b.uninstall();
    EXPECT_EQ(state(m.get(), called.get()), state(m.get(), installed.get())) << name;
    EXPECT_EQ(a.sections(), b.sections()) << name;
    // uninstalled: the input stays as it was left, no law writes it
    installed->ctrl[0] = 123;
    mj_step(m.get(), installed.get());
    EXPECT_EQ(installed->ctrl[0], 123) << name;
  }
}

// The program's data is read and its ctrl written, nothing else: every byte of its buffer
// outside ctrl is as it was, crossing located or not.
TEST(Embed, OnlyTheProgramsCtrlIsWritten) {
  const std::string path = scenario("ddfc-grm2-fast.xml");
  const ModelPtr m = load(path);
  const DataPtr d(mj_makeData(m.get()), mj_deleteData);
  const DataPtr before(mj_makeData(m.get()), mj_deleteData);
  auto c = gymsim::EmbeddedController::from_scenario(path, m.get());
  c.set_initial_state(m.get(), d.get());
  const auto* ctrl = reinterpret_cast<const unsigned char*>(d->ctrl);
  const auto* buffer = static_cast<const unsigned char*>(d->buffer);
  const size_t ctrl_begin = static_cast<size_t>(ctrl - buffer);
  const size_t ctrl_end = ctrl_begin + sizeof(mjtNum) * static_cast<size_t>(m->nu);
  long crossings = 0;
  for (long i = 0; i < 3000; ++i) {
    mj_copyData(before.get(), m.get(), d.get());
    const long k = c.sections();
    c.control(m.get(), d.get());
    crossings += c.sections() - k;
    const auto* now = static_cast<const unsigned char*>(d->buffer);
    const auto* was = static_cast<const unsigned char*>(before->buffer);
    ASSERT_EQ(std::memcmp(now, was, ctrl_begin), 0) << "step " << i;
    ASSERT_EQ(
        std::memcmp(now + ctrl_end, was + ctrl_end, static_cast<size_t>(d->nbuffer) - ctrl_end), 0)
        << "step " << i;
    ASSERT_EQ(d->time, before->time);
    mj_step(m.get(), d.get());
  }
  EXPECT_GT(crossings, 0);
}

TEST(Embed, AnotherRobotsModelIsRefusedWithOneLine) {
  const ModelPtr acrobot = load(std::string(GYMSIM_MODELS_DIR) + "/acrobot.xml");
  try {
    gymsim::EmbeddedController::from_scenario(scenario("ddfc-grm2.xml"), acrobot.get());
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nq=2"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  const std::string path = scenario("composite-acrobot.xml");
  const ModelPtr m = load(path);
  const ModelPtr grm2 = load(scenario("ddfc-grm2.xml"));
  const DataPtr d(mj_makeData(grm2.get()), mj_deleteData);
  auto c = gymsim::EmbeddedController::from_scenario(path, m.get());
  EXPECT_THROW(c.control(grm2.get(), d.get()), std::invalid_argument);
  EXPECT_THROW(gymsim::EmbeddedController::from_scenario(path, m.get(), {"composite.nope=1"}),
               std::invalid_argument);
  EXPECT_THROW(gymsim::EmbeddedController::from_scenario("/nonexistent.xml", m.get()),
               std::exception);
}

TEST(Embed, TheVersionIsTheProjects) { EXPECT_STREQ(gymsim::version(), GYMSIM_VERSION); }

}  // namespace
