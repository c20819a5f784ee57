// Joint torques to MuJoCo's actuators and back, as MuJoCo defines a motor.
//
// gymsim's laws command joint torques τ of the actuated joints (every joint that has an
// actuator, in joint order: q2..qn of a chain). A motor a on joint j, of gear g and gain k
// (gainprm[0]), applies g·F, F = k·ctrl clamped to k·ctrlrange (ctrllimited, unless clamping is
// disabled) and to forcerange (forcelimited); several motors on one joint add up. So each joint
// has a torque range [lower, upper] (±inf without limits), and a torque inside it is met by
// filling the joint's motors in actuator order:
//
//   τ_j => saturate to [lower_j, upper_j] => ctrl_a = τ_a / (g_a k_a), Σ_a τ_a = τ_j
//
// Other actuators (servos with a bias, activation dynamics, tendons, sites) are refused: the
// laws here are torque laws.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <vector>

namespace gymsim {

class Actuation {
 public:
  // Throws std::invalid_argument naming the actuator that is not a joint motor.
  explicit Actuation(const mjModel* m);

  int size() const { return static_cast<int>(joints_.size()); }
  const std::vector<int>& joints() const { return joints_; }  // the actuated joints (dofs)
  const Eigen::VectorXd& lower() const { return lower_; }     // joint torque range [N m]
  const Eigen::VectorXd& upper() const { return upper_; }
  bool limited() const { return limited_; }  // some range is finite

  // the controls that apply the torques τ (already inside the ranges) into ctrl[nu]
  void to_ctrl(const Eigen::VectorXd& tau, mjtNum* ctrl) const;
  // the joint torques MuJoCo applies for ctrl[nu], computed as its actuation stage does (ctrl
  // clamped, times gain, force clamped, times gear, summed per joint) [N m]
  // into `tau` (sized size(), no allocation on the step loop's path)
  void applied(const mjModel* m, const mjtNum* ctrl, Eigen::VectorXd& tau) const;

 private:
  struct Motor {
    int id;
    double scale;   // joint torque per unit ctrl: gear · gain [N m]
    double lo, hi;  // the joint torque it can give [N m]
  };
  int nu_ = 0;
  std::vector<int> joints_;
  std::vector<std::vector<Motor>> motors_;  // per actuated joint
  Eigen::VectorXd lower_, upper_;
  bool limited_ = false;
};

}  // namespace gymsim
