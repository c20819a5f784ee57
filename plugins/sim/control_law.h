// The two kinds of control law the closed loop (sim/closed_loop.h) runs.
//
// A SectionLaw acts at located Poincaré-section crossings (paper 1's law, eq. 23-24). At
// crossing k the loop hands it the located state, between steps and never inside an RK4 stage;
// the law commits its discrete update and answers with a Pulse, which the loop holds from the
// crossing for pulse.duration, ending the hold exactly on a fractional step, then holds zero.
// A section law may also name, at each crossing, a StepLaw that acts between the crossings
// (between_crossings()): the loop samples it at the start of every step while no pulse is held,
// as it samples a step law of its own.
//
// A StepLaw is sampled once per step (paper 2's law). The loop hands it the state
// at the start of each step together with MuJoCo's position and velocity stages computed there
// (Simulator::begin_step), and holds its input over that step: a zero-order hold at the
// model's timestep.
//
// A law answers with what it commands; what it saw at its last call it may show (an output,
// read by the observer that reports on it). Statistics over a run (summary keys, the law's own
// convergence criterion, settle times) are kept by observers of the loop (RunObserver), never
// inside the law.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "plugins/sim/simulator.h"

namespace gymsim {

class StepLaw;

// What a section law commits at a crossing.
struct Pulse {
  Eigen::VectorXd u;                                          // actuator inputs (nu) [N m]
  double duration = std::numeric_limits<double>::infinity();  // hold from the crossing [s]
  bool active = false;                                        // the law acted at this crossing
  bool saturated = false;                                     // an input was clipped to its limit
  Eigen::VectorXd log;  // the law's extra sections.csv columns (SectionLaw::log_names())
};

class SectionLaw {
 public:
  virtual ~SectionLaw() = default;
  // the names of the extra sections.csv columns that Pulse::log fills
  virtual std::vector<std::string> log_names() const { return {}; }
  // crossing k (1 for the first) at the located state x: the law's discrete update. A pulse
  // of duration 0, or of zero input, holds nothing: from the step's end on the law between
  // crossings acts (or zero). A pulse that acts starts at the crossing, so the loop ends that
  // step there.
  virtual Pulse at_section(long k, const Crossing& x) = 0;
  // the law sampled at every step while no pulse is held, until the next crossing (nullptr:
  // zero input there); asked before the first step and after every crossing
  virtual StepLaw* between_crossings() { return nullptr; }
};

// What a step law sees: the state at the start of the step and MuJoCo's position and velocity
// stages computed there, which the step then goes on from, so a law's mass matrix, bias
// forces, ... cost no MuJoCo pass of its own. Only those stages are current in `data` (not
// qacc, actuator forces or ctrl).
struct StepState {
  double t;
  Eigen::Map<const Eigen::VectorXd> qpos, qvel;
  const mjData& data;  // MuJoCo's data at the start of the step, its first stages computed
};

// What a step law answers; the law sizes u, the loop reuses it from step to step.
struct StepCommand {
  Eigen::VectorXd u;  // the input held over the step (nu) [N m]
  std::string stop;   // not empty: the law asks the loop to stop before this step, and why
};

class StepLaw {
 public:
  virtual ~StepLaw() = default;
  // the command for the step that starts at `state`
  virtual void at_step(const StepState& state, StepCommand& out) = 0;
};

// The law a run closes the loop with: none (free motion, zero input), or one of the two kinds.
using ControlLaw = std::variant<std::monostate, SectionLaw*, StepLaw*>;

}  // namespace gymsim
