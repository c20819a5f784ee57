// The DDFC design made at start-up from the model (paper 1, sec. 4-5).
//
// The periodic orbit by shooting (the design point is computed, not typed in), A and B of the
// Poincaré map with tau-long pulses by finite differences, then one of two designs:
//   paper      eq. (27) and (37) as printed, in the paper's 2n coordinates. With q1 kept, A
//              has the eigenvalue 0 (uncontrollable) and the family eigenvalue 1, which a law
//              fed by x(k) - x(k-1) cannot move (docs/ddfc.md): placement can use only 2n-1
//              poles and A_c keeps an eigenvalue 1, so the runtime refuses it unless forced.
//   projected  2n-1 section coordinates (q1 dropped), the family direction split off
//              (controllers/ddfc.h, split_family_mode), gains on the 2n-2 dimensional rest by
//              pole placement (the first 2n-2 of the poles), by moving the open-loop
//              multipliers radially to `radius`, or by discrete LQR, and the corrected
//              compensator ddfc_general, whose eig(A_c) = eig(Ar + Br K) U {0}. The run
//              settles on a nearby member of the family.
// A third, `automatic` (control/ddfc/ddfc_auto_design.h), tries projected candidates on the
// nonlinear closed loop. Every design computes eig(A_c) of eq. (25)-(26) directly and reports
// it.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "controllers/ddfc.h"
#include "plugins/analysis/linearize.h"
#include "plugins/analysis/periodic_orbit.h"
#include "plugins/control/ddfc/ddfc_capture.h"
#include "plugins/mujoco/chain.h"

namespace gymsim {

enum class DdfcDesignKind { paper, projected, automatic };
enum class DdfcGains { poles, radial, lqr };
// the capture stage (ddfc_capture.h): none (the paper's law waits for the motion), orbit, or
// automatic (orbit for an automatic design, none for the others)
enum class DdfcCaptureKind { none, orbit, automatic };
const char* to_string(DdfcDesignKind kind);   // "paper", "projected", "auto"
const char* to_string(DdfcGains gains);       // "poles", "radial", "lqr"
const char* to_string(DdfcCaptureKind kind);  // "none", "orbit", "auto"

// The design's settings: each field is the parameter ddfc.<field> (its meaning, units and range
// are in the table of ddfc_module.cc, docs/parameters.md).
struct DdfcSettings {
  DdfcDesignKind design = DdfcDesignKind::projected;
  DdfcGains gains = DdfcGains::poles;  // of the projected design
  double mu = 1;
  double epsilon = 1;  // [rad, rad/s]
  double tau = 0.005;  // [s]; read_ddfc_settings: five of the model's timesteps unless set
  double u_max = 0;    // [N m]
  double lqr_q = 1, lqr_r = 1e-6;
  double radius = 0.8;
  Eigen::VectorXcd poles;  // empty: none requested (lqr, radial)
  double orbit_qd1 = 0;    // [rad/s]; the scenario's own initial qd1 unless set
  // not a parameter: an automatic design whose orbit_qd1 came from the start, which may move
  // along the family to the nearest straight-body orbit (ddfc_design.cc: straight_orbit_near)
  bool orbit_qd1_from_start = false;
  std::optional<Eigen::VectorXd> orbit_guess;  // [rad/s]; none: grid search
  bool force = false;
  // "": the plant; read by whoever loads models (ddfc_module.cc): design_ddfc designs on the
  // model it is given
  std::string design_model;
  // the gain schedule (controllers/ddfc_law.h): 0 is one stage
  double fast_radius = 0;
  double fast_below = 0.05, fast_leave = 0.2;  // [rad, rad/s]
  bool fast_redesign = true;                   // DdfcDesign::Fast, fast_stage_at
  double auto_horizon = 40;                    // [s]
  int auto_threads = 0;                        // 0: one per core
  DdfcCaptureKind capture = DdfcCaptureKind::automatic;
  double capture_q = 1, capture_r = 1e-4;           // its LQR weights per second
  double capture_below = 0.05, capture_near = 0.5;  // its handover [rad, rad/s]
};

// The orbits and Poincare-map Jacobians that redesigns at a section state found (design_at,
// fast_stage_at: Newton from the state's qd2..qdn at its qd1, A and B there), kept by that qd1
// and start bit for bit. They are the costly part of a redesign, and they repeat: the automatic
// design's candidates share the capture stage, so their trials hand over at the same states
// (GRM-I case I: 54 handovers at 12 states), and the run that follows at the states of its
// winner's trial. An entry is a function of its key only (the design's model, section and tau
// are fixed), so what is found does not depend on which thread found it first. Thread-safe.
class DdfcOrbitCache {
 public:
  struct Entry {
    PeriodicOrbit orbit;
    PoincareLinearization lin;
  };
  // the entry for the orbit at qd1 found from `guess` (qd2..qdn), if there is one
  std::optional<Entry> find(double qd1, const Eigen::VectorXd& guess) const;
  void add(double qd1, const Eigen::VectorXd& guess, const Entry& entry);
  long size() const;

 private:
  static std::vector<std::uint64_t> key(double qd1, const Eigen::VectorXd& guess);
  mutable std::mutex mutex_;
  std::map<std::vector<std::uint64_t>, Entry> entries_;
};

struct DdfcDesign {
  DdfcSettings settings;
  PeriodicOrbit orbit;
  PoincareLinearization lin;  // A, B in the design's section coordinates
  Eigen::MatrixXd A, B;       // what the gains are designed on
  Eigen::MatrixXd K;          // the gain (u = K x in the design coordinates)
  DdfcCompensator compensator;
  Eigen::MatrixXd projection;         // y = mu * projection * (z(k) - z(k-1))
  Eigen::VectorXcd spectrum;          // eig(A_c) of the design system
  Eigen::VectorXcd spectrum_section;  // eig(A_c) on all section coordinates (projected: + family 1)
  double spectral_radius = 0;
  bool schur = false;
  double family_eigenvalue = 0;  // projected: the eigenvalue split off
  // the gain schedule's fast stage (settings.fast_radius > 0): its gain, compensator and eig(A_c)
  struct Fast {
    Eigen::MatrixXd K;
    DdfcCompensator compensator;
    Eigen::MatrixXd projection;  // y = mu projection (z(k) - z(k-1)) of this stage
    double orbit_qd1 = 0;        // the orbit it was designed at
    Eigen::VectorXcd spectrum;
    double spectral_radius = 0;
  };
  std::optional<Fast> fast;
  // the capture stage (settings.capture = orbit), on the design orbit of the model designed on
  std::shared_ptr<const DdfcCaptureDesign> capture;
  std::vector<std::string> notes;    // what was chosen and why
  Eigen::VectorXd u_lower, u_upper;  // the actuators' joint torque ranges [N m] (ChainInfo)
  std::string model;                 // the file of the model designed on ("": the plant)
  nlohmann::json on_plant;           // assess_on_plant's findings (null: designed on the plant)
  double design_seconds = 0;         // wall time the design took, orbit and trials included [s]
  // what its redesigns found, shared by every design made from it (with_gains, design_at)
  std::shared_ptr<DdfcOrbitCache> orbits = std::make_shared<DdfcOrbitCache>();

  nlohmann::json to_json() const;
};

// The paper or projected design; settings.design = automatic is made by design_ddfc_auto
// (ddfc_auto_design.h) and refused here. Throws std::invalid_argument / std::runtime_error
// with a one-line reason. `interrupt` (base/progress.h) is polled before every step the design
// simulates, here and in the functions below that take one. `orbits`: the cache the design keeps
// its orbit and A, B in (and finds them in, with an orbit_guess), a new one if empty.
DdfcDesign design_ddfc(const mjModel* m, const ChainInfo& chain, const Section& section,
                       const DdfcSettings& settings, const Interrupt& interrupt = {},
                       std::shared_ptr<DdfcOrbitCache> orbits = nullptr);

// The gain schedule's fast stage of a projected design (d.settings.fast_radius > 0): radial gains
// to fast_radius on d's orbit and A, B, written into d.fast; nothing when fast_radius = 0. Throws
// std::invalid_argument for a paper design or when fast_radius is not below the capture stage's
// decay.
void add_fast_stage(DdfcDesign& d);

// The fast stage of `base` designed on the symmetric orbit of the family through the section
// state x = (qpos, qvel) (its qd1; Newton from x's qd2..qdn): orbit, A and B there, radial gains
// to base.settings.fast_radius. Throws when there is no such orbit or the loop is not Schur.
DdfcDesign::Fast fast_stage_at(const DdfcDesign& base, const mjModel* m, const ChainInfo& chain,
                               const Section& section, const Eigen::VectorXd& x,
                               const Interrupt& interrupt = {});

// `base` (projected, its gains, epsilon and fast stage) designed again on the symmetric orbit of
// the family through the section state x, without a capture stage: what the capture stage hands
// over to (ddfc_runtime.h). Throws when there is no such orbit or the loop is not Schur.
DdfcDesign design_at(const DdfcDesign& base, const mjModel* m, const ChainInfo& chain,
                     const Section& section, const Eigen::VectorXd& x,
                     const Interrupt& interrupt = {});

// eig(A_c) of the law of `d` closing the loop on the Poincare map A, B of a model in the same
// section coordinates (d.lin.A, d.lin.B: spectrum_section).
Eigen::VectorXcd spectrum_on(const DdfcDesign& d, const Eigen::MatrixXd& A,
                             const Eigen::MatrixXd& B);

// The law of `d`, designed on another model, on `plant`: the plant's symmetric orbit at the
// design orbit's qd1 (Newton from the design orbit's velocities, else the grid search), A and B
// there with the design's tau, and spectrum_on them. Its largest modulus but the plant's family
// eigenvalue 1 says whether the law stabilises the plant's orbit. Written into d.on_plant (orbit,
// closed_loop_spectrum, spectral_radius, schur), or a note there when the plant has no such orbit.
void assess_on_plant(DdfcDesign& d, const mjModel* plant, const ChainInfo& chain,
                     const Section& section, const Interrupt& interrupt = {});

// The gains a projected design is made with, and the capture radius of its law.
struct DdfcGainChoice {
  DdfcGains gains = DdfcGains::radial;
  double radius = 0.8, lqr_q = 1, lqr_r = 1e-6;  // as in DdfcSettings
  Eigen::VectorXcd poles;
  double epsilon = 1;
};

// `base` (a projected design) with other gains on the same orbit and A, B; every other setting
// (tau, mu, u_max, force, the orbit's) stays base's.
DdfcDesign with_gains(const DdfcDesign& base, const DdfcGainChoice& choice);

}  // namespace gymsim
