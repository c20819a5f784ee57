#include "plugins/control/joint_pd/joint_pd_module.h"

#include <memory>

#include "plugins/base/parameter_binding.h"
#include "plugins/control/joint_pd/joint_pd.h"

namespace gymsim {
namespace {

using namespace binding;
constexpr double kInf = std::numeric_limits<double>::infinity();

// clang-format off
const Bindings<JointPdGains>& joint_pd_bindings() {
  using S = JointPdGains;
  static const Bindings<S> b = {
      number<S>("joint_pd.kp", &S::kp, "N m/rad", -kInf, kInf, "stiffness of u = -kp (q_j - target_j) - kd qd_j on each actuated joint"),
      number<S>("joint_pd.kd", &S::kd, "N m s/rad", -kInf, kInf, "damping of the same law"),
      vector<S>("joint_pd.target", &S::target, "rad", ParameterSpec::Length::actuated, 0, "zero", "the joint angles q2..qn held"),
  };
  return b;
}
// clang-format on

Controller make_joint_pd(const ControllerSetup& setup) {
  const JointPdGains gains = read_all(joint_pd_bindings(), setup.params, JointPdGains{});
  return Controller("joint_pd", "joint PD", std::make_unique<JointPdLaw>(gains, setup.chain.n));
}

}  // namespace

const ControllerModule& joint_pd_module() {
  static const ControllerModule module{
      "joint_pd",
      "joint PD",
      "a PD law on the actuated joints, held over each step: the baseline other laws are "
      "measured against",
      specs_of(joint_pd_bindings()),
      {},
      {},
      [](const ControllerSetup& setup) {
        return with_parameter_names(joint_pd_bindings(), [&] { return make_joint_pd(setup); });
      },
  };
  return module;
}

}  // namespace gymsim
