// gymsim's controllers in a MuJoCo program of your own: the public header of the installed
// library (find_package(gymsim CONFIG REQUIRED), target gymsim::gymsim).
//
//   mjModel* m = mj_loadXML("my-scenario.xml", nullptr, error, sizeof error);
//   mjData* d = mj_makeData(m);
//   auto controller = gymsim::EmbeddedController::from_scenario("my-scenario.xml", m);
//   controller.set_initial_state(m, d);   // the scenario's start (its keyframe `initial`)
//   while (d->time < 60) {
//     controller.control(m, d);   // writes d->ctrl for the step about to be taken
//     mj_step(m, d);
//   }
//   controller.converged(), controller.summary_json()
//
// The scenario (an MJCF file with gymsim's <custom> parameters, docs/parameters.md) names the
// controller and its parameters; the controller is designed for the model you pass (a copy is
// kept, so your model may change or go afterwards) from the scenario's start.
//
// How it acts in your loop, as a digital controller at the model's timestep would:
//  - A law sampled every step (a law of the joint state) is sampled at the state control()
//    is called with and held over the step: the motion is what `gymsim run` gives.
//  - A law that acts at Poincare-section crossings (delayed feedback) learns of a crossing at
//    the first control() after it: the crossing is located between your two steps on the
//    controller's own scratch data (your mjData is never stepped), and the pulse the law
//    answers starts with that step, its length rounded to whole steps (at least one). `gymsim run`
//    instead starts it at the crossing itself, so the two runs differ by up to one step's delay per
//    pulse.
//
// Your mjData is read (time, qpos, qvel) and only its ctrl is written. A time that goes back
// (you reset your data) starts locating crossings again from that state, the first one after it
// with no step_norm of its own; the counts, converged() and the summary go on over all the steps
// seen, and the law keeps its own state (a delayed-feedback law's memory): for a fresh start,
// make a fresh controller. Not thread-safe: one controller per mjData, its calls from the
// thread that steps it.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

namespace gymsim {

// the version of the installed library ("0.1.0"), as the command line and the CMake package
// report it
const char* version();

class EmbeddedController {
 public:
  // Designs the controller `scenario` names for `model` (same joints and actuators as the
  // scenario's robot). `overrides` set the scenario's parameters, each
  // "name=value" (docs/parameters.md). Throws std::invalid_argument (a bad parameter or a model
  // that is not the scenario's chain, the message naming it) or std::runtime_error (a design
  // refused, a file not found).
  static EmbeddedController from_scenario(const std::string& scenario, const mjModel* model,
                                          const std::vector<std::string>& overrides = {});

  EmbeddedController(EmbeddedController&&) noexcept;
  EmbeddedController& operator=(EmbeddedController&&) noexcept;
  ~EmbeddedController();  // uninstalls

  // the scenario's initial state into d (time 0, qpos, qvel), then mj_forward
  void set_initial_state(const mjModel* m, mjData* d) const;

  // The input for the step about to be taken from d's state: writes d->ctrl (nu). Call it once
  // before each mj_step. Throws std::invalid_argument for a model of other sizes than the
  // design's or a non-finite state.
  void control(const mjModel* m, mjData* d);

  // As `gymsim run` reports: for a section law, |x(k) - x(k-1)| at the last crossing is below
  // run.converge_tol; for a law with its own criterion (a step law's), that criterion.
  bool converged() const;
  double step_norm() const;  // at the last crossing (NaN before the second)
  long sections() const;     // crossings seen
  // the law asked to stop (a singular point of the law), or control() failed inside the
  // installed callback (install(), where no exception can pass through MuJoCo): why; empty
  // otherwise. The input is then zero.
  const std::string& stopped() const;
  // summary.json as `gymsim run` writes it, for the steps control() has seen
  std::string summary_json() const;

  // For a program that steps elsewhere (a viewer's loop): control() through MuJoCo's
  // mjcb_control for this d, with the model given to from_scenario (which must then stay
  // alive). The callback runs control() once per step, at its first stage, and keeps ctrl over
  // the step's other stages. One controller per mjData; uninstall() (or the destructor) ends
  // it. Do not install it and also call control() yourself.
  void install(mjData* d);
  void uninstall();

 private:
  struct Impl;
  explicit EmbeddedController(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gymsim
