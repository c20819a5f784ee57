#include "plugins/control/composite/composite_module.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "plugins/base/parameter_binding.h"
#include "plugins/control/composite/composite_runtime.h"

namespace gymsim {
namespace {

using namespace binding;
using Length = ParameterSpec::Length;
using OnSingular = CompositeParams::OnSingular;
constexpr double kInf = std::numeric_limits<double>::infinity();

// paper 2, eq. (33) and Theorem 2 (controllers/composite_law.h, composite_design.h)
// clang-format off
const Bindings<CompositeSettings>& composite_bindings() {
  using S = CompositeSettings;
  static const Bindings<S> b = {
      derived<S>("composite.theta", [](S& s) -> double& { return s.law.theta; }, "", 1e-6, 1e6, "scaled to the robot", "Theta of eq. (33): time-scale factor of the fast sigma loop (the paper's Acrobot: 3, scaled by the chain's own falling rate, composite_design.h)"),
      vector<S>("composite.k", [](S& s) -> Eigen::Vector4d& { return s.law.k; }, "N m/s^2, 1/s^3, 1/s^2, 1/s", Length::fixed, 4, "scaled to the robot", "K1..K4 of eq. (33): K1 > 0, s^3 + K4 s^2 + K3 s + K2 Hurwitz (the paper's Acrobot: 200, 6, 12, 8; K1 scaled with the chain's inertia and falling rate)"),
      whole<S>("composite.center_joint", &S::center_joint, 1, kInf, "index of the joint carrying w, 1..n-1 (1: q2); auto: the one whose |h_c| stays furthest from zero over a trial from the start, and on the way a change to another where the one in use nears a singular point").with_word("auto", 0).as("center"),
      vector<S>("composite.k_slow", [](S& s) -> Eigen::VectorXd& { return s.law.k_slow; }, "1/s^2, 1/s", Length::any, 0, "scaled to the robot", "K_i1, K_i2 of v_i = -K_i1 (q_i - q_i*) - K_i2 qd_i for the other joints, 2 values or 2 per joint (1, 2 scaled by the falling rate)"),
      number<S>("composite.u_max", [](S& s) -> double& { return s.law.u_max; }, "N m", 0, kInf, "torque limit per joint (0: none)"),
      number<S>("composite.singular_tol", [](S& s) -> double& { return s.law.singular_tol; }, "", 0, 0.999, "|h_c| / (g M reach) below which the state counts as singular"),
      choice<S>("composite.on_singular", [](S& s) -> OnSingular& { return s.law.on_singular; }, std::vector<OnSingular>{OnSingular::stop, OnSingular::saturate}, "at a singular point: `stop` the run, or `saturate` (bound h_c and the torques and go on)"),
      vector<S>("composite.targets", &S::targets, "rad", Length::any, 0, "straight up", "target postures q2..qn, flattened (q1 of each: centre of mass over the pivot)"),
      number<S>("composite.hold", &S::hold, "s", 1e-3, kInf, "seconds each target is held before the next (composite.targets)"),
  };
  return b;
}
// clang-format on

const SignalSpec& distance_signal() {
  static const SignalSpec s{"distance", "distance to target", "distance",
                            "composite control's distance to its target, max(|q - q*|inf, |qd|inf)",
                            true};
  return s;
}

// How a trial of one centre joint went: the smallest |h_c| / h_scale met and whether it stopped.
struct CenterTrial {
  int center = 0;
  double min_h_ratio = 0;
  bool stopped = false;
  std::string failure;  // the design refused (an unstable target with this centre)
};

class HRatioWatch final : public RunObserver {
 public:
  explicit HRatioWatch(const CompositeStepLaw& law) : law_(law) {}
  void law_output(const StepState&, const StepCommand&) override {
    least = std::min(least, law_.last().h_ratio);
  }
  double least = std::numeric_limits<double>::infinity();

 private:
  const CompositeStepLaw& law_;
};

// each centre joint's trial from the start, kTrial seconds of the closed loop (or the run's
// duration, if shorter)
constexpr double kTrial = 5;
std::vector<CenterTrial> center_trials(const ControllerSetup& setup, const CompositeSettings& s) {
  std::vector<CenterTrial> trials;
  for (int c = 1; c < setup.chain.n; ++c) {
    CenterTrial t{c, 0, false, ""};
    CompositeSettings one = s;
    one.law.center = c;
    try {
      CompositeStepLaw law(setup.model, one);
      HRatioWatch watch(law);
      RunSpec spec{setup.model, setup.section, setup.qpos0, setup.qvel0, {}, setup.interrupt};
      spec.settings.duration = kTrial;
      spec.settings.log_dt = kTrial;
      const RunResult r = run_closed_loop(spec, &law, {&watch});
      t.min_h_ratio = watch.least;
      t.stopped = r.status != RunStatus::ok;
    } catch (const std::exception& e) {
      t.failure = e.what();
    }
    trials.push_back(t);
  }
  // the best first: designed, not stopped, the largest smallest |h_c|
  std::stable_sort(trials.begin(), trials.end(), [](const CenterTrial& a, const CenterTrial& b) {
    return std::make_tuple(a.failure.empty(), !a.stopped, a.min_h_ratio) >
           std::make_tuple(b.failure.empty(), !b.stopped, b.min_h_ratio);
  });
  return trials;
}

// the settings the law runs with: the gains not given scaled to the robot, and the centre
// joints to use, the first at the start (its trials in `trials`)
std::vector<int> resolve(const ControllerSetup& setup, CompositeSettings& s,
                         std::vector<CenterTrial>& trials) {
  CompositeCoordinates coords(setup.model);
  const Parameters& p = setup.params;
  scale_composite_gains(composite_scale(coords), !p.is_set("composite.theta"),
                        !p.is_set("composite.k"), !p.is_set("composite.k_slow"), s.law);
  if (s.center_joint > 0) {
    s.law.center = s.center_joint;
    return {s.center_joint};
  }
  trials = center_trials(setup, s);
  std::vector<int> centers;
  for (const CenterTrial& t : trials) {
    if (t.failure.empty()) centers.push_back(t.center);
  }
  if (centers.empty()) throw std::invalid_argument(trials.front().failure);
  s.law.center = centers.front();
  return centers;
}

Controller make_composite(const ControllerSetup& setup) {
  CompositeSettings settings = read_composite_settings(setup.params);
  std::vector<CenterTrial> trials;
  const std::vector<int> centers = resolve(setup, settings, trials);
  auto law = std::make_unique<CompositeStepLaw>(setup.model, settings, centers);
  auto summary = std::make_unique<CompositeSummary>(*law, setup.chain);
  if (!trials.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const CenterTrial& t : trials) {
      nlohmann::json e = {{"center_joint", t.center}};
      if (t.failure.empty()) {
        e["min_h_ratio"] = t.min_h_ratio;
        e["stopped"] = t.stopped;
      } else {
        e["refused"] = t.failure;
      }
      list.push_back(e);
    }
    summary->add("center_joint_trials", list);
  }
  std::vector<ControllerSignal> signals{
      {distance_signal(), [law = law.get()] { return law->last().error; }}};
  return Controller("composite", "composite control", std::move(law), std::move(summary),
                    std::move(signals));
}

}  // namespace

CompositeSettings read_composite_settings(const Parameters& p) {
  return read_all(composite_bindings(), p, CompositeSettings{});
}

const ControllerModule& composite_module() {
  static const ControllerModule module{
      "composite",
      "composite control",
      "composite control (paper 2): the fast sigma loop and the slow p loop that bring an n-link "
      "chain upright",
      specs_of(composite_bindings()),
      {distance_signal()},
      {},
      [](const ControllerSetup& setup) {
        return with_parameter_names(composite_bindings(), [&] { return make_composite(setup); });
      },
  };
  return module;
}

}  // namespace gymsim
