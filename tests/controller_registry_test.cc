// The controllers as gymsim knows them (plugins/control/registry.h): each module's name, its
// parameters and signals, the scenario parameter `controller` made from them, errors renamed to
// the parameter that filled the field, and the joint PD baseline run through the same path as
// every other controller.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "plugins/base/field_error.h"
#include "plugins/control/registry.h"
#include "plugins/scenario/parameter_table.h"
#include "plugins/scenario/scenario_run.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;

TEST(ControllerRegistry, EachModuleNamesItsOwnParametersAndSignals) {
  std::set<std::string> names;
  for (const ControllerModule* m : controller_modules()) {
    SCOPED_TRACE(m->name);
    EXPECT_TRUE(names.insert(m->name).second) << "registered twice";
    EXPECT_NE(m->name, "none");
    EXPECT_FALSE(m->title.empty());
    EXPECT_FALSE(m->doc.empty());
    EXPECT_TRUE(m->make);
    for (const ParameterSpec& p : m->parameters) {
      EXPECT_EQ(p.name.rfind(m->name + ".", 0), 0u) << p.name;
      EXPECT_FALSE(p.doc.empty()) << p.name;
      EXPECT_NO_THROW(parameter_table().find(p.name)) << p.name;
    }
    for (const SignalSpec& s : m->signals) EXPECT_FALSE(s.title.empty()) << s.name;
  }
  // the parameter `controller` takes exactly none and the registered names
  const ParameterSpec& controller = parameter_table().find("controller");
  std::set<std::string> choices(controller.choices.begin(), controller.choices.end());
  names.insert("none");
  EXPECT_EQ(choices, names);
  EXPECT_EQ(controller_module("none"), nullptr);
  try {
    controller_module("magic");
    ADD_FAILURE() << "an unknown controller was found";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "controller");
  }
}

// a made controller shows the signals its module declares, in order, and is named as it is
TEST(ControllerRegistry, MadeControllersAreTheirModules) {
  const struct {
    const char* scenario;
    const char* controller;
  } cases[] = {{"scenarios/ddfc-grm2.xml", "ddfc"},
               {"scenarios/composite-acrobot.xml", "composite"},
               {"scenarios/free-grm1-case1.xml", "joint_pd"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.controller);
    const Scenario sc =
        load_scenario(model_path(c.scenario), {std::string("controller=") + c.controller});
    const Controller made = make_controller(sc);
    const ControllerModule* module = controller_module(c.controller);
    ASSERT_NE(module, nullptr);
    EXPECT_EQ(made.name(), module->name);
    EXPECT_EQ(made.title(), module->title);
    EXPECT_TRUE(made.has_law());
    ASSERT_EQ(made.signals().size(), module->signals.size());
    for (size_t i = 0; i < module->signals.size(); ++i)
      EXPECT_EQ(made.signals()[i].spec.name, module->signals[i].name);
  }
  const Controller none =
      make_controller(load_scenario(model_path("scenarios/free-grm1-case1.xml")));
  EXPECT_FALSE(none.has_law());
  EXPECT_EQ(none.name(), "none");
}

// A library error about a field comes out about the parameter that filled it: the design's
// `fast_below`, DdfcLaw's `epsilon`, CompositeParams' `center` (composite.center_joint), the
// joint PD law's `target`.
TEST(ControllerRegistry, ErrorsNameTheParameter) {
  const auto field_of = [](const std::string& scenario, const std::vector<std::string>& sets) {
    try {
      make_controller(load_scenario(model_path(scenario), sets));
    } catch (const FieldError& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(field_of("scenarios/ddfc-grm1-case1-fast.xml", {"ddfc.fast_below=0"}),
            "ddfc.fast_below");
  EXPECT_EQ(field_of("scenarios/ddfc-grm2.xml", {"ddfc.epsilon=0"}), "ddfc.epsilon");
  EXPECT_EQ(field_of("scenarios/composite-chain4.xml", {"composite.center_joint=4"}),
            "composite.center_joint");
  EXPECT_EQ(field_of("scenarios/composite-acrobot.xml", {"composite.theta=0.1"}),
            "composite.theta");
  // the length of joint_pd.target is the model's: checked when it is set
  try {
    load_scenario(model_path("scenarios/free-grm1-case1.xml"), {"joint_pd.target=0.1"});
    ADD_FAILURE() << "a target of one angle for a 3-link chain was accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "joint_pd.target");
  }
}

// Whatever the scenario's own controller, controller=joint_pd commands, at the start of every
// step, u = -kp (q_j - target_j) - kd qd_j on the actuated joints, with the parameters' values.
class PdCheck final : public RunObserver {
 public:
  void law_output(const StepState& s, const StepCommand& c) override {
    const Eigen::Vector2d target(0.3, -0.2);
    const Eigen::Vector2d want = -250 * (s.qpos.tail(2) - target) - 20 * s.qvel.tail(2);
    worst = std::max(worst, (c.u - want).cwiseAbs().maxCoeff());
    ++steps;
  }
  double worst = 0;
  long steps = 0;
};

TEST(JointPd, IsAControllerLikeAnyOther) {
  const Scenario sc = load_scenario(model_path("scenarios/ddfc-grm2.xml"),
                                    {"controller=joint_pd", "joint_pd.kp=250", "joint_pd.kd=20",
                                     "joint_pd.target=0.3,-0.2", "run.duration=2"});
  PdCheck check;
  const RunResult r = run_scenario(sc, {&check});
  EXPECT_EQ(r.status, RunStatus::ok);
  EXPECT_EQ(r.controller_name, "joint_pd");
  EXPECT_EQ(check.steps, r.steps);
  EXPECT_EQ(check.worst, 0.0);  // the same arithmetic, bit for bit
  EXPECT_GT(r.max_abs_u, 0);
}

}  // namespace
}  // namespace gymsim
