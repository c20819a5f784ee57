// ddfc.design = auto: a DDFC design for robots the paper never saw, chosen on the nonlinear
// closed loop in a few seconds, whatever the run's own duration.
//
// The orbit and A, B are found once (a projected design, control/ddfc/ddfc_design.h); then twelve
// candidate gains (radial to 0.8 and 0.9, LQR with R = 1e-4 I and 1e-6 I, each with epsilon
// 0.5, 1 and 2) are tried on `auto_threads` threads. Each is run from
// 0.01 off the orbit in every section coordinate but q1 and, if captured there, from the
// scenario's own start. A trial lasts at most `auto_horizon` simulated seconds and stops early
// through the closed loop's own stop conditions (sim/closed_loop.h):
//   captured  step_norm < capture_tol on capture_sections crossings in a row: inside the law's
//             linear region, decaying at the designed rate; the trial's time is the first of
//             those crossings;
//   escaped   step_norm >= the candidate's epsilon on escape_sections crossings in a row: the
//             law has stopped acting and the motion is free (coming back by chance later is no
//             merit of the design);
//   diverged  as in any run.
// Candidates that differ in epsilon only are tried in one task, smallest epsilon first: the law
// with epsilon b acts exactly as with a < b on a trajectory on which no crossing's step_norm
// lies in [a, b), so such a trial stands for both, bit for bit, and is run once.
// A candidate counts when it is captured from both starts. When no candidate is captured from
// the scenario's start (a start far from the orbit, from which only the chaotic motion's
// wandering brings the state within reach), from 0.01 off alone, and the notes say so.
// Ranking: the smaller time (the later of the starts that count), then the smaller peak input,
// then the earlier candidate. Every trial is a function of its candidate and start only, so
// the choice is the same, bit for bit, on any number of threads. notify gets one line per
// candidate as it finishes (from the thread that ran it, one at a time); the notes list them
// all in candidate order.
//
// Why these numbers (measured, docs/ddfc.md): in 96 runs of 200 s (every candidate, both
// starts, the three shipped cases and a genmodel robot) each of the 77 captured at 1e-4 stayed
// below it and went on to 1e-8; a trial captured from 0.01 off never missed more than one
// crossing; the winners are captured by 24-31 s, hence the 40 s default horizon. What it costs
// is measured in docs/ddfc.md; most of it, since the capture stage, is the handovers in the
// trials, each a redesign on the orbit through the state (Newton and A, B: ~0.2 s; GRM-I case
// I: 54 in its 13 trials, at 42 states, the repeats from the orbit cache of ddfc_design.h).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "plugins/base/progress.h"
#include "plugins/control/ddfc/ddfc_design.h"
#include "plugins/mujoco/chain.h"
#include "plugins/sim/simulator.h"

namespace gymsim {

// The scenario's start and the trials' stopping rules (the horizon and the thread count are
// DdfcSettings::auto_horizon and auto_threads).
struct DdfcTrial {
  Eigen::VectorXd qpos0, qvel0;  // the scenario's own start
  double capture_tol = 1e-4;     // step_norm below which a crossing counts
  int capture_sections = 5;      // such crossings in a row that capture
  int escape_sections = 3;       // crossings in a row with step_norm >= epsilon that end a
                                 // trial as escaped (0: never)
  bool reuse_runs = true;        // a trial that stands for a candidate differing in epsilon
                                 // only is not run again (below)
};

// `user` gives mu, tau, u_max, force, lqr_q, the orbit's qd1 and guess, auto_horizon and
// auto_threads; notify gets one line per candidate; interrupt is polled before every step of the
// design and of its trials (base/progress.h).
// Throws std::runtime_error, in one line listing every candidate, when none is captured.
DdfcDesign design_ddfc_auto(const mjModel* m, const ChainInfo& chain, const Section& section,
                            const DdfcSettings& user, const DdfcTrial& trial,
                            const Notify& notify = {}, const Interrupt& interrupt = {});

}  // namespace gymsim
