#include "plugins/control/ddfc/ddfc_module.h"

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <stdexcept>

#include "plugins/analysis/linearize.h"
#include "plugins/base/parameter_binding.h"
#include "plugins/control/ddfc/ddfc_auto_design.h"
#include "plugins/control/ddfc/ddfc_runtime.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/sim/parallel.h"

namespace gymsim {
namespace {

using namespace binding;
using Length = ParameterSpec::Length;
constexpr double kInf = std::numeric_limits<double>::infinity();

void read_poles(const std::vector<double>& v, DdfcSettings& s) {
  if (v.size() % 2 != 0) throw FieldError("poles", "must list re,im pairs");
  s.poles.resize(static_cast<Eigen::Index>(v.size() / 2));
  for (size_t i = 0; i < v.size() / 2; ++i)
    s.poles[static_cast<Eigen::Index>(i)] = {v[2 * i], v[2 * i + 1]};
}

// paper 1, sec. 4.2.2 (ddfc_design.h)
// clang-format off
const Bindings<DdfcSettings>& ddfc_bindings() {
  using S = DdfcSettings;
  static const Bindings<S> b = {
      choice<S>("ddfc.design", &S::design, std::vector<DdfcDesignKind>{DdfcDesignKind::paper, DdfcDesignKind::projected, DdfcDesignKind::automatic}, "`paper` (eq. 27, 37 as printed), `projected` (family mode split off) or `auto` (candidates tried on the nonlinear closed loop)"),
      choice<S>("ddfc.gains", &S::gains, std::vector<DdfcGains>{DdfcGains::poles, DdfcGains::radial, DdfcGains::lqr}, "projected design: `poles` (ddfc.poles), `radial` (ddfc.radius) or `lqr`"),
      whole<S>("ddfc.mu", &S::mu, -1, 1, "sign of the delayed difference y = mu (x(k) - x(k-1)) (eq. 24), +1 or -1"),
      number_above<S>("ddfc.epsilon", &S::epsilon, "rad, rad/s", 0, kInf, "capture radius: the law acts only while |x(k) - x(k-1)| < epsilon"),
      derived<S>("ddfc.tau", &S::tau, "s", -kInf, kInf, "5 model timesteps (5 ms at 1 ms)", "control period: each pulse lasts tau after its crossing (eq. 23), from one model timestep to 1 s"),
      vector_read<S>("ddfc.poles", "", "none", "closed-loop poles as re,im pairs", read_poles),
      number<S>("ddfc.radius", &S::radius, "", 0, 1, "`radial` gains: the modulus the open-loop multipliers are moved to"),
      number<S>("ddfc.fast_radius", &S::fast_radius, "", 0, 1, "gain schedule: once captured, the multipliers moved radially to this modulus, below the capture stage's (0: one stage)"),
      number_above<S>("ddfc.fast_below", &S::fast_below, "rad, rad/s", 0, kInf, "gain schedule: the fast stage takes over once |x(k) - x(k-1)| < fast_below, at crossings where its pulse fits within ddfc.u_max"),
      number<S>("ddfc.fast_leave", &S::fast_leave, "rad, rad/s", 0, kInf, "gain schedule: and hands back to the capture stage once |x(k) - x(k-1)| >= fast_leave (>= fast_below)"),
      whole<S>("ddfc.fast_redesign", &S::fast_redesign, 0, 1, "gain schedule: 1 designs the fast stage again, at run time, on the orbit of the family through the state where it takes over (when its qd1 is more than 0.02 from the last design's); 0 keeps the design orbit's"),
      number<S>("ddfc.lqr_q", &S::lqr_q, "", 0, kInf, "LQR state weight (Q = q I)"),
      number<S>("ddfc.lqr_r", &S::lqr_r, "1/(N m)^2", 1e-300, kInf, "LQR input weight (R = r I)"),
      derived<S>("ddfc.orbit_qd1", &S::orbit_qd1, "rad/s", -kInf, kInf, "the initial qd1", "qd1 of the design orbit at the handstand"),
      vector<S>("ddfc.orbit_guess", &S::orbit_guess, "rad/s", Length::actuated, 0, "grid search", "shooting start for qd2..qdn"),
      number<S>("ddfc.u_max", &S::u_max, "N m", 0, kInf, "input limit per joint (0: none)"),
      whole<S>("ddfc.force", &S::force, 0, 1, "1: run a design whose closed loop is not Schur"),
      text<S>("ddfc.design_model", &S::design_model, "the plant", "file of the model the orbit, A, B and gains are designed on, relative to the scenario file as includes are, loaded as its file has it (without model.* values): a chain of as many links in the same convention as the plant"),
      number<S>("ddfc.auto_horizon", &S::auto_horizon, "s", 0, 1e7, "ddfc.design = auto: longest closed-loop trial of a candidate, independent of run.duration; a trial stops earlier when captured or escaped"),
      whole<S>("ddfc.auto_threads", &S::auto_threads, 0, max_threads(), "ddfc.design = auto: threads running the candidates' trials (0: one per core); the choice is the same on any number"),
      choice<S>("ddfc.capture", &S::capture, std::vector<DdfcCaptureKind>{DdfcCaptureKind::none, DdfcCaptureKind::orbit, DdfcCaptureKind::automatic}, "the capture stage: `orbit` steers the motion toward the design orbit at every step (a periodic LQR across it) until the delayed-feedback law holds it; `none` waits for the motion to come within reach (the paper); `auto`: orbit for ddfc.design = auto, none otherwise"),
      number<S>("ddfc.capture_q", &S::capture_q, "1/s", 1e-12, 1e12, "capture stage: LQR weight of the offset from the orbit (Q = q I per second; rad, rad/s)"),
      number<S>("ddfc.capture_r", &S::capture_r, "1/((N m)^2 s)", 1e-12, 1e12, "capture stage: LQR weight of the torques (R = r I per second)"),
      number<S>("ddfc.capture_below", &S::capture_below, "rad, rad/s", 0, kInf, "capture stage: hands over to the delayed-feedback law at a crossing where |x(k) - x(k-1)| < capture_below ..."),
      number<S>("ddfc.capture_near", &S::capture_near, "rad, rad/s", 0, kInf, "... and the offset from the design orbit is below capture_near"),
  };
  return b;
}
// clang-format on

// A pulse length given is checked against the model's timestep when the scenario is loaded, not
// at the design.
void check_ddfc(const Parameters& p, const mjModel* m) {
  if (!p.is_set("ddfc.tau")) return;
  with_parameter_names(ddfc_bindings(),
                       [&] { check_pulse_length(p.number("ddfc.tau"), m->opt.timestep); });
}

// The design model: the file relative to the scenario's folder, loaded bare (its own model.*
// entries are not read: the design model is nominal), a chain the plant's section and
// coordinates mean the same in.
std::shared_ptr<const mjModel> design_model(const ControllerSetup& plant, const std::string& file,
                                            ChainInfo& chain, std::string& resolved) {
  namespace fs = std::filesystem;
  const fs::path path = fs::path(file).is_absolute()
                            ? fs::path(file)
                            : (fs::path(plant.path).parent_path() / file).lexically_normal();
  resolved = path.string();
  std::shared_ptr<const mjModel> m;
  try {
    m = std::shared_ptr<const mjModel>(load_model(path.string()).release(), ModelDeleter{});
    chain = inspect_chain(m.get());
  } catch (const std::exception& e) {
    throw FieldError("design_model", std::string(": ") + e.what());
  }
  const ChainInfo& b = plant.chain;
  if (chain.n != b.n || chain.convention != b.convention) {
    throw FieldError(
        "design_model",
        fmt::format(
            ": {} is a chain of {} links in the {} convention, the plant {} one of {} in the "
            "{} convention; a design carries over only between chains of the same links "
            "and section",
            path.string(), chain.n, to_string(chain.convention), plant.path, b.n,
            to_string(b.convention)));
  }
  // the design shoots for a periodic orbit of the model's own free motion: only RK4 keeps one
  // (Euler and implicit change the energy every revolution)
  if (m->opt.integrator != mjINT_RK4) {
    throw FieldError("design_model",
                     fmt::format(": {} integrates with {}, whose free motion has no periodic "
                                 "orbit to design on; give it <option integrator=\"RK4\"/>",
                                 path.string(),
                                 m->opt.integrator == mjINT_EULER ? "Euler"
                                                                  : "the implicit "
                                                                    "integrator"));
  }
  return m;
}

// The design on `m` (the plant or the design model), automatic or not.
DdfcDesign design(const ControllerSetup& setup, const mjModel* m, const ChainInfo& chain,
                  const DdfcSettings& s) {
  if (s.design != DdfcDesignKind::automatic)
    return design_ddfc(m, chain, setup.section, s, setup.interrupt);
  // the candidates are tried on the model designed on: a design knows only its model
  const DdfcTrial trial{setup.qpos0, setup.qvel0};
  return design_ddfc_auto(m, chain, setup.section, s, trial, setup.notify, setup.interrupt);
}

Controller make_ddfc(const ControllerSetup& setup) {
  const DdfcSettings s =
      read_ddfc_settings(setup.params, setup.qvel0[0], setup.model->opt.timestep);
  std::shared_ptr<const mjModel> other;
  ChainInfo other_chain;
  std::string other_path;
  if (!s.design_model.empty()) other = design_model(setup, s.design_model, other_chain, other_path);
  const mjModel* m = other ? other.get() : setup.model;
  const ChainInfo& chain = other ? other_chain : setup.chain;
  DdfcDesign d = design(setup, m, chain, s);
  if (other) {
    // the law runs on the plant: its actuators' ranges bind the pulses
    check_input_limit(setup.chain, s.u_max, "u_max");
    d.u_lower = setup.chain.u_lower;
    d.u_upper = setup.chain.u_upper;
    d.model = other_path;
    assess_on_plant(d, setup.model, setup.chain, setup.section, setup.interrupt);
  }
  if (!d.schur && !s.force) {
    throw std::runtime_error(
        fmt::format("ddfc design '{}' is not stable: spectral radius of A_c = {:.6f} (set "
                    "ddfc.force=1 to run it anyway)",
                    to_string(s.design), d.spectral_radius));
  }
  FastRedesign redesign;
  if (d.fast && s.fast_redesign) {
    // on the model designed on, which the law keeps alive (the plant outlives its run)
    redesign = [other, m, chain, section = setup.section, base = d,
                interrupt = setup.interrupt](const Eigen::VectorXd& x) {
      return fast_stage_at(base, m, chain, section, x, interrupt);
    };
  }
  LawRedesign handover;
  if (d.capture) {
    handover = [other, m, chain, section = setup.section, base = d,
                interrupt = setup.interrupt](const Eigen::VectorXd& x) {
      return design_at(base, m, chain, section, x, interrupt);
    };
  }
  auto law = std::make_unique<DdfcSectionLaw>(d, std::move(redesign), std::move(handover));
  auto summary = std::make_unique<DdfcSummary>(d.to_json(), law.get());
  return Controller("ddfc", "DDFC", std::move(law), std::move(summary));
}

}  // namespace

DdfcSettings read_ddfc_settings(const Parameters& p, double initial_qd1, double timestep) {
  DdfcSettings s;
  s.orbit_qd1 = initial_qd1;
  s.tau = pulse_length({}, timestep);
  s = read_all(ddfc_bindings(), p, s);
  s.orbit_qd1_from_start = !p.is_set("ddfc.orbit_qd1") && s.design == DdfcDesignKind::automatic;
  return s;
}

const ControllerModule& ddfc_module() {
  static const ControllerModule module{
      "ddfc",
      "DDFC",
      "dynamic delayed feedback control (paper 1): pulses at the Poincare section crossings that "
      "stabilise a periodic giant swing",
      specs_of(ddfc_bindings()),
      {},
      check_ddfc,
      [](const ControllerSetup& setup) {
        return with_parameter_names(ddfc_bindings(), [&] { return make_ddfc(setup); });
      },
  };
  return module;
}

}  // namespace gymsim
