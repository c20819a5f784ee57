// DDFC in a run (paper 1, sec. 4-5): the design made at start-up from the
// model, and the runtime law bound to the event loop.
//
// Start-up: the periodic orbit by shooting (the design point is computed, not
// typed in), A and B of the Poincaré map with tau-long pulses by finite
// differences, then one of three designs (ddfc.design):
//   paper      eq. (27) and (37) as printed, in the paper's 2n coordinates.
//              With q1 kept, A has the eigenvalue 0 (uncontrollable) and the
//              family eigenvalue 1 (which a law fed by x(k) - x(k-1) cannot
//              move; DESIGN.md fact 2): placement can use only 2n-1 poles and
//              A_c keeps an eigenvalue 1, so the design is refused unless forced.
//   projected  2n-1 section coordinates (q1 dropped), the family direction split
//              off (controllers/ddfc.h, split_family_mode), gains on the 2n-2
//              dimensional rest by pole placement (the first 2n-2 of ddfc.poles),
//              by moving the open-loop multipliers radially to ddfc.radius, or by
//              discrete LQR, and the corrected controller ddfc_general, whose
//              eig(A_c) = eig(Ar + Br K) U {0}. The run settles on a nearby member
//              of the family.
//   auto       projected with LQR gains, for robots the paper never saw: tries a
//              short list of (R, epsilon) and keeps the first whose nonlinear
//              closed loop converges from a start 0.01 off the orbit.
// Every design computes eig(A_c) of eq. (25)-(26) directly and reports it; a
// design whose A_c is not Schur is refused unless ddfc.force = 1.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "controllers/ddfc.h"
#include "plugins/controller.h"
#include "plugins/linearize.h"
#include "plugins/periodic_orbit.h"

namespace gymsim {

struct DdfcSettings {
  std::string design = "projected";            // paper | projected | auto
  std::string gains = "poles";                 // poles | radial | lqr (projected only)
  double mu = 1;                               // sign of the delayed difference, +1 or -1
  double epsilon = 1;                          // capture radius on |y|
  double tau = 0.005;                          // pulse length [s]
  double u_max = 0;                            // input limit [N m] (0: none)
  double lqr_q = 1, lqr_r = 1e-6;              // LQR weights Q = q I, R = r I
  double radius = 0.8;                         // radial: modulus the multipliers move to
  Eigen::VectorXcd poles;                      // requested poles (may be empty for lqr/auto)
  double orbit_qd1 = 0;                        // qd1 of the design orbit at the handstand [rad/s]
  std::optional<Eigen::VectorXd> orbit_guess;  // qd2..qdn for the shooting
  bool force = false;                          // run a design whose A_c is not Schur

  static DdfcSettings from(const Scenario& scenario);
};

struct DdfcDesign {
  DdfcSettings settings;
  PeriodicOrbit orbit;
  PoincareLinearization lin;  // A, B in the design's section coordinates
  Eigen::MatrixXd A, B;       // what the gains are designed on
  Eigen::MatrixXd K;          // the gain (u = K x in the design coordinates)
  DdfcController controller;
  Eigen::MatrixXd projection;         // y = mu * projection * (z(k) - z(k-1))
  Eigen::VectorXcd spectrum;          // eig(A_c) of the design system
  Eigen::VectorXcd spectrum_section;  // eig(A_c) on all section coordinates (projected: + family 1)
  double spectral_radius = 0;
  bool schur = false;
  double family_eigenvalue = 0;    // projected: the eigenvalue split off
  std::vector<std::string> notes;  // what was chosen and why

  nlohmann::json to_json() const;
};

// Throws std::invalid_argument / std::runtime_error with a one-line reason.
DdfcDesign design_ddfc(const mjModel* m, const ChainInfo& chain, const Section& section,
                       const DdfcSettings& settings);

// The runtime controller; refuses (throws) a non-Schur design unless forced.
std::unique_ptr<Controller> make_ddfc_controller(const Scenario& scenario);
std::unique_ptr<Controller> make_ddfc_controller(const Scenario& scenario, DdfcDesign design);

}  // namespace gymsim
