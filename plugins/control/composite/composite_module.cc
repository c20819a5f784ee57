#include "plugins/control/composite/composite_module.h"

#include <memory>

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
      number<S>("composite.theta", [](S& s) -> double& { return s.law.theta; }, "", 1e-6, 1e6, "Theta of eq. (33): time-scale factor of the fast sigma loop"),
      vector<S>("composite.k", [](S& s) -> Eigen::Vector4d& { return s.law.k; }, "N m/s^2, 1/s^3, 1/s^2, 1/s", Length::fixed, 4, nullptr, "K1..K4 of eq. (33): K1 > 0, s^3 + K4 s^2 + K3 s + K2 Hurwitz"),
      whole<S>("composite.center_joint", [](S& s) -> int& { return s.law.center; }, 1, kInf, "index of the joint carrying w, 1..n-1 (1: q2)").as("center"),
      vector<S>("composite.k_slow", [](S& s) -> Eigen::VectorXd& { return s.law.k_slow; }, "1/s^2, 1/s", Length::any, 0, nullptr, "K_i1, K_i2 of v_i = -K_i1 (q_i - q_i*) - K_i2 qd_i for the other joints (2 values, or 2 per joint)"),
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

Controller make_composite(const ControllerSetup& setup) {
  auto law = std::make_unique<CompositeStepLaw>(setup.model, read_composite_settings(setup.params));
  auto summary = std::make_unique<CompositeSummary>(*law, setup.chain);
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
