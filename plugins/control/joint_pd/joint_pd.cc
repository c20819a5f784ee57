#include "plugins/control/joint_pd/joint_pd.h"

#include <cmath>
#include <string>

#include "plugins/base/field_error.h"

namespace gymsim {

JointPdLaw::JointPdLaw(const JointPdGains& gains, int n)
    : kp_(gains.kp),
      kd_(gains.kd),
      target_(gains.target.size() ? gains.target : Eigen::VectorXd::Zero(n - 1)) {
  if (!std::isfinite(kp_)) throw FieldError("kp", "must be a finite number");
  if (!std::isfinite(kd_)) throw FieldError("kd", "must be a finite number");
  if (target_.size() != n - 1 || !target_.allFinite())
    throw FieldError("target", "must be " + std::to_string(n - 1) + " finite angles (q2..qn)");
}

void JointPdLaw::at_step(const StepState& s, StepCommand& out) {
  const Eigen::Index m = target_.size();
  out.u = -kp_ * (s.qpos.tail(m) - target_) - kd_ * s.qvel.tail(m);
}

}  // namespace gymsim
