#include "plugins/sim/poincare_map.h"

namespace gymsim {

std::optional<PoincareImage> poincare_map(Simulator& sim, const Eigen::VectorXd& qpos,
                                          const Eigen::VectorXd& qvel, const Eigen::VectorXd& u0,
                                          double tau, const PoincareMapOptions& options) {
  const double max_time = options.max_time;
  const int nu = sim.actuation().size();
  sim.set_state(0.0, qpos, qvel);
  const bool pulse = u0.size() > 0 && tau > 0;
  sim.set_torque(pulse ? u0 : Eigen::VectorXd::Zero(nu));
  double hold_until = pulse ? tau : max_time;
  while (sim.time() < max_time) {
    const StepStatus s = sim.step(std::min(hold_until, max_time));
    if (s == StepStatus::diverged) return std::nullopt;
    if (options.after_step) options.after_step(sim);
    if (s == StepStatus::crossed && sim.time() >= options.min_time) {
      return PoincareImage{sim.last_crossing(), sim.last_crossing().t};
    }
    if (pulse && sim.time() >= hold_until && hold_until < max_time) {
      sim.set_torque(Eigen::VectorXd::Zero(nu));
      hold_until = max_time;
    }
  }
  return std::nullopt;
}

}  // namespace gymsim
