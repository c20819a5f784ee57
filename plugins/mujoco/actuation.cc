#include "plugins/mujoco/actuation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gymsim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void reject(int a, const std::string& why) {
  throw std::invalid_argument("actuator " + std::to_string(a) + " " + why +
                              "; gymsim drives joints with motors (joint torque = gear x gain x "
                              "ctrl)");
}

}  // namespace

Actuation::Actuation(const mjModel* m) : nu_(m->nu) {
  std::vector<int> slot(m->nv, -1);
  const bool clamp_ctrl = !(m->opt.disableflags & mjDSBL_CLAMPCTRL);
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] != mjTRN_JOINT) reject(a, "does not act on a joint");
    if (m->actuator_dyntype[a] != mjDYN_NONE) reject(a, "has activation dynamics");
    if (m->actuator_gaintype[a] != mjGAIN_FIXED || m->actuator_biastype[a] != mjBIAS_NONE)
      reject(a, "is not a motor (it has a state-dependent gain or a bias: a servo)");
    const int joint = m->actuator_trnid[2 * a];
    const double scale = m->actuator_gear[6 * a] * m->actuator_gainprm[a * mjNGAIN];
    if (!std::isfinite(scale) || scale == 0) reject(a, "has gear x gain = 0 or not finite");
    double flo = -kInf, fhi = kInf;  // actuator force range
    if (clamp_ctrl && m->actuator_ctrllimited[a]) {
      const double k = m->actuator_gainprm[a * mjNGAIN];
      const double c0 = k * m->actuator_ctrlrange[2 * a], c1 = k * m->actuator_ctrlrange[2 * a + 1];
      flo = std::min(c0, c1);
      fhi = std::max(c0, c1);
    }
    if (m->actuator_forcelimited[a]) {
      flo = std::max(flo, m->actuator_forcerange[2 * a]);
      fhi = std::min(fhi, m->actuator_forcerange[2 * a + 1]);
    }
    if (!(flo <= fhi)) reject(a, "has an empty control or force range");
    const double g = m->actuator_gear[6 * a];
    const double t0 = g * flo, t1 = g * fhi;  // inf * 0 cannot occur: g != 0
    const int dof = m->jnt_dofadr[joint];
    if (slot[dof] < 0) {
      slot[dof] = static_cast<int>(joints_.size());
      joints_.push_back(dof);
      motors_.emplace_back();
    }
    motors_[slot[dof]].push_back({a, scale, std::min(t0, t1), std::max(t0, t1)});
  }
  // joint order, not actuator order
  std::vector<size_t> order(joints_.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t x, size_t y) { return joints_[x] < joints_[y]; });
  std::vector<int> joints;
  std::vector<std::vector<Motor>> motors;
  for (size_t i : order) {
    joints.push_back(joints_[i]);
    motors.push_back(motors_[i]);
  }
  joints_ = std::move(joints);
  motors_ = std::move(motors);
  lower_.setZero(size());
  upper_.setZero(size());
  for (int j = 0; j < size(); ++j) {
    for (const Motor& motor : motors_[j]) {
      lower_[j] += motor.lo;
      upper_[j] += motor.hi;
    }
  }
  limited_ = (lower_.array() > -kInf).any() || (upper_.array() < kInf).any();
}

void Actuation::to_ctrl(const Eigen::VectorXd& tau, mjtNum* ctrl) const {
  for (int a = 0; a < nu_; ++a) ctrl[a] = 0;
  for (int j = 0; j < size(); ++j) {
    double rest = tau[j];
    for (const Motor& motor : motors_[j]) {
      const double share = std::clamp(rest, motor.lo, motor.hi);
      ctrl[motor.id] = share / motor.scale;
      rest -= share;
    }
  }
}

void Actuation::applied(const mjModel* m, const mjtNum* ctrl, Eigen::VectorXd& tau) const {
  const bool clamp_ctrl = !(m->opt.disableflags & mjDSBL_CLAMPCTRL);
  tau.setZero(size());
  for (int j = 0; j < size(); ++j) {
    for (const Motor& motor : motors_[j]) {
      const int a = motor.id;
      double c = ctrl[a];
      if (clamp_ctrl && m->actuator_ctrllimited[a])
        c = std::clamp(c, m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]);
      double force = m->actuator_gainprm[a * mjNGAIN] * c;
      if (m->actuator_forcelimited[a])
        force = std::clamp(force, m->actuator_forcerange[2 * a], m->actuator_forcerange[2 * a + 1]);
      tau[j] += m->actuator_gear[6 * a] * force;
    }
  }
}

}  // namespace gymsim
