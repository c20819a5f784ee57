// Lyapunov spectrum by the standard QR method (Benettin et al. 1980; Geist,
// Parlitz, Lauterborn 1990) on the tangent dynamics of the simulated flow.
//
//   lyapunov_spectrum(m, x0, duration) -> spectrum [1/s], sorted from largest to smallest
//
// The tangent map of each step is its transition Jacobian (centred differences of
// one mj_step, step_transition_jacobian in analysis/linearize.h; MuJoCo 2.2.2's
// mjd_transitionFD is off under RK4). An orthonormal frame Q is pushed through
// every step and re-orthonormalised by QR; the logs of |R_jj| are summed and
// divided by the simulated time actually elapsed. Exponents are per second of
// simulated time, not per iterate of a map.
//
// Options: LyapunovOptions (lyapunov_doc() says what each means). Caveats: for a conservative
// system the exact spectrum sums to zero in +/- pairs, with two zeros (the flow direction and the
// energy); the finite-time estimate approaches that like ~1/T.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "plugins/base/command_doc.h"
#include "plugins/base/progress.h"
#include "plugins/sim/run_status.h"

namespace gymsim {

// The reusable core: feed it tangent maps, read the spectrum. Eigen only.
class LyapunovAccumulator {
 public:
  explicit LyapunovAccumulator(int dimension);
  // Q <- qr(J Q); sums log |R_jj|; dt is the time the map J spans [s].
  void add(const Eigen::MatrixXd& J, double dt);
  // sum log|R_jj| / elapsed, in the order of the frame (largest first, for a
  // generic start)
  Eigen::VectorXd spectrum() const;
  double elapsed() const { return elapsed_; }

 private:
  Eigen::MatrixXd Q_;
  Eigen::VectorXd sums_;
  double elapsed_ = 0;
};

struct LyapunovOptions {
  double duration = 100;     // [s]
  double transient = 0;      // [s]
  double history_every = 1;  // [s]

  void validate() const;  // throws std::invalid_argument
};

struct LyapunovResult {
  Eigen::VectorXd spectrum;              // [1/s], largest first
  std::vector<double> history_t;         // [s]
  std::vector<Eigen::VectorXd> history;  // spectrum estimate at history_t
  double elapsed = 0;                    // simulated time accumulated [s]
  RunStatus status = RunStatus::ok;      // ok or diverged

  // what `gymsim lyapunov` prints: spectrum, per ("second"), sum, elapsed, status, method
  nlohmann::json to_json() const;
};

// Free motion (zero input) from (qpos, qvel). A diverging integration returns
// status "diverged" and NaN exponents rather than throwing. `interrupt` is polled before every
// step (base/progress.h).
LyapunovResult lyapunov_spectrum(const mjModel* m, const Eigen::VectorXd& qpos,
                                 const Eigen::VectorXd& qvel, const LyapunovOptions& options = {},
                                 const Interrupt& interrupt = {});
// The same from the state x = (q, qd); FieldError (`state`) unless it has 2 nq values
// (check_state, which a caller may call first).
void check_state(const mjModel* m, const Eigen::VectorXd& x);
LyapunovResult lyapunov_spectrum(const mjModel* m, const Eigen::VectorXd& x,
                                 const LyapunovOptions& options = {},
                                 const Interrupt& interrupt = {});

// lyapunov: model, state, duration, transient, history (a CSV), png, history_every
const CommandDoc& lyapunov_doc();

}  // namespace gymsim
