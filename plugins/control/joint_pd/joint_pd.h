// A PD law on the actuated joints, held over each step:
//   u = -kp (q_j - target_j) - kd qd_j,   j = 2..n
// The simplest step law there is: a baseline, and the C++ twin of the same law written in
// Python (the Python module's benchmark measures what a Python law costs per step against it).
#pragma once

#include <Eigen/Core>

#include "plugins/sim/control_law.h"

namespace gymsim {

struct JointPdGains {
  double kp = 400;         // [N m / rad]
  double kd = 40;          // [N m s / rad]
  Eigen::VectorXd target;  // q2..qn [rad]; empty: zero
};

class JointPdLaw final : public StepLaw {
 public:
  // for a chain of n links; throws FieldError (`kp`, `kd`, `target`) for non-finite gains or a
  // target that is not n - 1 finite angles
  JointPdLaw(const JointPdGains& gains, int n);
  void at_step(const StepState& state, StepCommand& out) override;

 private:
  double kp_, kd_;
  Eigen::VectorXd target_;
};

}  // namespace gymsim
