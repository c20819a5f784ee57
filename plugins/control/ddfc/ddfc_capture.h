// DDFC's capture stage (ddfc.capture = orbit): a feedback at every model step that steers the
// motion toward the design orbit until the delayed-feedback law can take over.
//
// The paper's law acts only once the motion repeats itself to within epsilon at the section
// (|x(k) - x(k-1)| < epsilon, eq. 24); from a chaotic start the free motion has to wander there
// by itself, and that wait is most of the time to converge (docs/ddfc.md). The capture stage
// acts instead while the delayed-feedback law does not:
//
//   u = K_i e,   e = Pi_i (x - x*_i)   (analysis/transverse.h)
//
// clipped to each joint's limit: a periodic LQR (controllers/periodic_lqr.h) on the motion across
// the design orbit, Q = capture_q I and R = capture_r I per second of a model step (times h),
// found on the model the design is made on (the design model, not the plant). At a crossing
// where the motion repeats (|x(k) - x(k-1)| < capture_below) near the design orbit
// (|e| < capture_near), it hands over to the delayed-feedback law, which then acts alone; where
// that law lets go (|x(k) - x(k-1)| >= epsilon) the capture stage takes over again. The law near
// the orbit is the paper's: its compensator starts afresh at each handover (x̂ = 0).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>

#include "controllers/periodic_lqr.h"
#include "plugins/analysis/periodic_orbit.h"
#include "plugins/analysis/transverse.h"
#include "plugins/mujoco/chain.h"
#include "plugins/sim/control_law.h"

namespace gymsim {

// The capture stage's design: the orbit's transverse linearization and the LQR gains along it.
struct DdfcCaptureDesign {
  TransverseLinearization orbit;
  PeriodicLqrResult lqr;
  double q = 0, r = 0;  // the weights it was made with

  // the transverse offset of (qpos, qvel) from the orbit, |e| at the phase of q1
  double distance(const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel) const;
  // the design's summary keys: weights, steps per revolution, sweeps, spectral radius
  nlohmann::json to_json() const;
};

// The capture stage on `orbit` of model m (throws std::runtime_error when q1 cannot be the
// phase of the orbit, or the periodic Riccati iteration does not settle; FieldError (`capture_q`,
// `capture_r`) for weights that are not positive and finite). `interrupt` as the transverse
// linearization and the periodic Riccati sweeps take it.
std::shared_ptr<const DdfcCaptureDesign> design_capture(const mjModel* m, const ChainInfo& chain,
                                                        const PeriodicOrbit& orbit, double q,
                                                        double r, const Interrupt& interrupt = {});

// The feedback of a capture design, clipped to [lower, upper] per joint [N m].
class DdfcCaptureLaw final : public StepLaw {
 public:
  DdfcCaptureLaw(std::shared_ptr<const DdfcCaptureDesign> design, Eigen::VectorXd lower,
                 Eigen::VectorXd upper);
  void at_step(const StepState& state, StepCommand& out) override;
  const DdfcCaptureDesign& design() const { return *design_; }

 private:
  std::shared_ptr<const DdfcCaptureDesign> design_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace gymsim
