// Binds a control law to one mjData through MuJoCo's global mjcb_control.
//
// mjcb_control is a single global function pointer; under RK4 MuJoCo calls it
// at every stage of every step. gymsim installs one trampoline that looks up
// the law registered for the mjData it is called with, so rollouts on several
// threads (one mjData each) stay independent. The registry is the one global
// in gymsim; a shared mutex guards it. A callback mjcb_control held before the first binding
// (a program's own, or another copy of gymsim's in the same process) is called for every
// mjData that has no law here.
//
// A law must be a pure function of (time, state, committed controller state):
// discrete controller updates are committed by the event loop between steps,
// never inside a stage.
#pragma once

#include <mujoco/mujoco.h>

#include <functional>

namespace gymsim {

// (t, qpos[nq], qvel[nv]) => ctrl[nu]
using ControlCallback =
    std::function<void(double t, const mjtNum* qpos, const mjtNum* qvel, mjtNum* ctrl)>;

// RAII registration of `law` for `d`; unregisters on destruction. Not copyable.
class ControlBinding {
 public:
  ControlBinding(const mjData* d, ControlCallback law);
  ~ControlBinding();
  ControlBinding(const ControlBinding&) = delete;
  ControlBinding& operator=(const ControlBinding&) = delete;

 private:
  const mjData* d_;
};

}  // namespace gymsim
