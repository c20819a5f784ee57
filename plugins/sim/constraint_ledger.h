// What a model's joint limits and contacts did over a run, as a run's observer: on which steps
// each joint's range limit acted, on which a contact did, and the work they did then, from the
// energy balance of those steps (MuJoCo's limits and contacts are soft constraints; they may
// take energy out, as an impact does):
//
//   W_step = ΔE − Σ_j τ_j Δq_j − W_damping      (τ held constant over a step, so its work is exact;
//                                                 W_damping = −h/2 Σ_j b_j (q̇0_j² + q̇1_j²))
//
// A step counts for a limit or a contact when its constraint row exists (MuJoCo makes one where
// the joint is beyond its range or the geoms touch, within their margins) at the step's start or
// end; the work sums the steps on which any constraint row exists (friction loss and equality
// constraints included). The observer evaluates the states on its own copy of the model, so the
// simulation is not touched; the loop adds it only for a model with limits or contacts.
#pragma once

#include <vector>

#include "plugins/mujoco/actuation.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/sim/closed_loop.h"

namespace gymsim {

class ConstraintLedger : public RunObserver {
 public:
  ConstraintLedger(const mjModel* m, int section_joint);
  // a model whose joint limits or contacts can act (chain.h: nonsmooth_constraints)
  static bool needed(const mjModel* m);

  void step(const MotionStep& step) override;
  // RunResult::constraints (limit_steps per joint, contact_steps, work [J]) and a note of what
  // acted
  void end(RunResult& result) override;

 private:
  struct Evaluation {
    double energy = 0;
    std::vector<char> limit;  // per joint: its limit's row exists
    bool contact = false;
    bool any = false;  // some constraint row exists (limits, contacts, friction loss, equality)
  };
  Evaluation evaluate(const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel);

  ModelPtr m_;
  DataPtr d_;
  Actuation actuation_;
  int section_joint_;
  bool limits_ = false, contacts_ = false;  // what the model has
  Evaluation start_;
  bool have_start_ = false;
  long steps_ = 0;
  std::vector<long> limit_steps_;
  long contact_steps_ = 0;
  double work_ = 0;  // [J]
};

}  // namespace gymsim
