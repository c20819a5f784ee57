#include "plugins/ddfc_controller.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "controllers/ddfc_law.h"
#include "controllers/lqr.h"
#include "controllers/pole_placement.h"
#include "plugins/json_output.h"
#include "plugins/run.h"

namespace gymsim {
namespace {

// the controller acting on all section coordinates z: y = mu P (z - z_prev)
DdfcController lifted(const DdfcController& c, const Eigen::MatrixXd& P) {
  return {c.Ahat, c.Bhat * P, c.Chat, c.Dhat * P, c.mu};
}

void finish_spectrum(DdfcDesign& d) {
  d.spectrum = ddfc_spectrum(d.A, d.B, d.controller);
  d.spectral_radius = d.spectrum.cwiseAbs().maxCoeff();
  d.schur = d.spectral_radius < 1;
  d.spectrum_section = ddfc_spectrum(d.lin.A, d.lin.B, lifted(d.controller, d.projection));
}

void design_paper(DdfcDesign& d) {
  const DdfcSettings& s = d.settings;
  d.A = d.lin.A;
  d.B = d.lin.B;
  d.projection = Eigen::MatrixXd::Identity(d.A.rows(), d.A.rows());
  if (s.poles.size() != d.A.rows()) {
    throw std::invalid_argument(
        fmt::format("ddfc.design = paper needs {} poles (ddfc.poles: {} re,im pairs), got {}",
                    d.A.rows(), d.A.rows(), s.poles.size()));
  }
  // Khat places Theorem 1's matrix; the q1 mode (eigenvalue 0) is uncontrollable
  PolePlacementOptions o;
  o.allow_uncontrollable = true;
  PolePlacementReport report;
  Eigen::MatrixXd Khat;
  try {
    Khat = place_poles(d.A, d.B, s.poles, o, &report);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format(
        "ddfc.design=paper cannot place these poles: in the paper's {} coordinates the q1 mode "
        "(eigenvalue 0, a zero row of A) is uncontrollable, so only {} modes can move, and "
        "conjugate "
        "pairs alone cannot fill an odd number; list a real pole too, or use ddfc.design=projected "
        "({})",
        d.A.rows(), d.A.rows() - 1, e.what()));
  }
  if (report.num_uncontrollable > 0) {
    d.notes.push_back(
        fmt::format("{} mode(s) uncontrollable and left in place (the q1 row of A is zero); "
                    "{} requested pole(s) unused",
                    report.num_uncontrollable, report.unassigned.size()));
  }
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(d.A.rows(), d.A.rows());
  d.K = Khat * (I - d.A) * (I - s.mu * d.A).inverse();  // eq. (37)
  d.controller = ddfc_paper(d.A, d.B, d.K, s.mu);       // eq. (27)
  d.notes.push_back(
      fmt::format("paper design: eq. (27), (37) in the 2n coordinates; cond(I - A) = {:.3g}",
                  (I - d.A).jacobiSvd().singularValues()(0) /
                      (I - d.A).jacobiSvd().singularValues().tail(1)(0)));
}

// gains and controller on the split system already in d.A, d.B (ddfc.gains)
void design_gains(DdfcDesign& d) {
  const DdfcSettings& s = d.settings;
  const Eigen::Index dim = d.A.rows();
  if (s.gains == "radial") {
    // the open-loop multipliers moved radially to |z| = radius: the requested decay
    // rate with the least change of the spectrum, hence small gains
    const Eigen::VectorXcd open = Eigen::EigenSolver<Eigen::MatrixXd>(d.A, false).eigenvalues();
    Eigen::VectorXcd poles = open;
    for (Eigen::Index i = 0; i < open.size(); ++i) {
      if (std::abs(open[i]) > s.radius) poles[i] = open[i] * (s.radius / std::abs(open[i]));
    }
    d.K = place_poles(d.A, d.B, poles);
    d.notes.push_back(
        fmt::format("gains by pole placement (SLICOT SB01BD), the open-loop multipliers "
                    "moved radially to modulus {}",
                    s.radius));
  } else if (s.gains == "lqr") {
    const LqrResult lqr = discrete_lqr(d.A, d.B, s.lqr_q * Eigen::MatrixXd::Identity(dim, dim),
                                       s.lqr_r * Eigen::MatrixXd::Identity(d.B.cols(), d.B.cols()));
    d.K = lqr.K;
    d.notes.push_back(
        fmt::format("gains by discrete LQR, Q = {} I, R = {} I: spectral radius {:.4f}", s.lqr_q,
                    s.lqr_r, lqr.spectral_radius));
  } else {
    if (s.poles.size() < dim) {
      throw std::invalid_argument(
          fmt::format("ddfc.design = projected needs {} poles, got {}", dim, s.poles.size()));
    }
    Eigen::VectorXcd poles = s.poles.head(dim);
    if (s.poles.size() > dim) {
      // keep conjugate pairs whole: a cut through a pair moves the cut one back
      if (std::abs(poles[dim - 1].imag()) > 0 &&
          std::abs(poles[dim - 1] - std::conj(s.poles[dim])) < 1e-12) {
        throw std::invalid_argument(
            "ddfc.poles: the first design-size poles split a conjugate pair");
      }
      d.notes.push_back(
          fmt::format("using the first {} of the {} requested poles", dim, s.poles.size()));
    }
    d.K = place_poles(d.A, d.B, poles);
    d.notes.push_back("gains by pole placement (SLICOT SB01BD)");
  }
  d.controller = ddfc_general(d.A, d.B, d.K, s.mu);
}

void design_projected(DdfcDesign& d) {
  const FamilySplit split = split_family_mode(d.lin.A, d.lin.B, 1.0);
  d.family_eigenvalue = split.eigenvalue;
  d.A = split.Ar;
  d.B = split.Br;
  d.projection = split.Wt;
  d.notes.push_back(
      fmt::format("family eigenvalue {:.9f} split off (condition {:.3g}); design on {} coordinates",
                  split.eigenvalue, split.condition, d.A.rows()));
  design_gains(d);
}

}  // namespace

DdfcSettings DdfcSettings::from(const Scenario& sc) {
  const Parameters& p = sc.params;
  DdfcSettings s;
  s.design = p.text("ddfc.design");
  s.gains = p.text("ddfc.gains");
  s.mu = p.number("ddfc.mu");
  s.epsilon = p.number("ddfc.epsilon");
  s.tau = p.number("ddfc.tau");
  s.u_max = p.number("ddfc.u_max");
  s.lqr_q = p.number("ddfc.lqr_q");
  s.lqr_r = p.number("ddfc.lqr_r");
  s.radius = p.number("ddfc.radius");
  s.force = p.integer("ddfc.force") != 0;
  if (p.is_set("ddfc.poles")) {
    const std::vector<double>& v = p.vector("ddfc.poles");
    if (v.size() % 2 != 0) throw std::invalid_argument("ddfc.poles must list re,im pairs");
    s.poles.resize(static_cast<Eigen::Index>(v.size() / 2));
    for (size_t i = 0; i < v.size() / 2; ++i)
      s.poles[static_cast<Eigen::Index>(i)] = {v[2 * i], v[2 * i + 1]};
  }
  s.orbit_qd1 = p.is_set("ddfc.orbit_qd1") ? p.number("ddfc.orbit_qd1") : sc.initial_qvel()[0];
  if (p.is_set("ddfc.orbit_guess")) {
    const std::vector<double>& g = p.vector("ddfc.orbit_guess");
    s.orbit_guess =
        Eigen::Map<const Eigen::VectorXd>(g.data(), static_cast<Eigen::Index>(g.size()));
  }
  return s;
}

nlohmann::json DdfcDesign::to_json() const {
  nlohmann::json j;
  j["design"] = settings.design;
  j["gains"] = settings.design == "paper" ? "poles" : settings.gains;
  j["mu"] = settings.mu;
  j["epsilon"] = settings.epsilon;
  j["tau"] = settings.tau;
  j["orbit"] = {{"x0", std::vector<double>(orbit.x0.data(), orbit.x0.data() + orbit.x0.size())},
                {"period", orbit.period},
                {"residual", orbit.residual}};
  j["coordinates"] = lin.coords.names();
  j["open_loop_eigenvalues"] = eigenvalues_json(lin.A);
  j["K"] = matrix_json(K);
  j["closed_loop_spectrum"] = spectrum_json(spectrum);
  j["closed_loop_spectrum_section"] = spectrum_json(spectrum_section);
  j["spectral_radius"] = spectral_radius;
  j["schur"] = schur;
  j["notes"] = notes;
  return j;
}

DdfcDesign design_ddfc(const mjModel* m, const ChainInfo& chain, const Section& section,
                       const DdfcSettings& s) {
  if (std::abs(s.mu) != 1) throw std::invalid_argument("ddfc.mu must be 1 or -1");
  if (section.joint != 0 ||
      std::abs(std::remainder(section.level - chain.top_angle, 2 * M_PI)) > 1e-12) {
    throw std::invalid_argument(
        "ddfc needs the section at the handstand (section.joint = 0, section.level = top)");
  }
  DdfcDesign d;
  d.settings = s;
  ShootOptions shoot;
  shoot.guess = s.orbit_guess;
  d.orbit = find_symmetric_orbit(m, chain, s.orbit_qd1, shoot);
  LinearizeOptions lo;
  lo.tau = s.tau;
  lo.full = s.design == "paper";
  d.lin = linearize_poincare_map(m, section, d.orbit.x0, lo);
  if (s.design == "paper") {
    design_paper(d);
  } else {
    design_projected(d);
  }
  finish_spectrum(d);
  return d;
}

namespace {

class DdfcRuntime final : public Controller {
 public:
  DdfcRuntime(DdfcDesign design)
      : design_(std::move(design)),
        law_(design_.controller, design_.projection, design_.settings.epsilon,
             design_.settings.u_max),
        state_(law_.initial_state()) {}

  std::string name() const override { return "ddfc"; }
  std::vector<std::string> log_names() const override {
    std::vector<std::string> names;
    for (Eigen::Index i = 0; i < design_.projection.rows(); ++i)
      names.push_back(fmt::format("y{}", i + 1));
    names.push_back("difference");
    return names;
  }

  Hold on_section(long, const Crossing& x) override {
    Eigen::VectorXd full(x.qpos.size() + x.qvel.size());
    full << x.qpos, x.qvel;
    const DdfcLawOutput out = law_.step(design_.lin.coords.to_z(full), state_);
    Hold h;
    h.u = out.u;
    h.until = x.t + design_.settings.tau;
    h.active = out.active;
    h.log = Eigen::VectorXd::Constant(design_.projection.rows() + 1,
                                      std::numeric_limits<double>::quiet_NaN());
    if (out.y.size()) {
      h.log.head(out.y.size()) = out.y;
      h.log[out.y.size()] = out.difference;
    }
    if (out.active) {
      if (!(first_active_ >= 0)) first_active_ = x.t;
      ++active_;
    }
    saturated_ += out.saturated ? 1 : 0;
    return h;
  }

  nlohmann::json summary() const override {
    nlohmann::json j = design_.to_json();
    j["first_active_time"] =
        first_active_ >= 0 ? nlohmann::json(first_active_) : nlohmann::json(nullptr);
    j["active_sections"] = active_;
    j["saturated_sections"] = saturated_;
    return j;
  }

 private:
  DdfcDesign design_;
  DdfcLaw law_;
  DdfcLawState state_;
  double first_active_ = -1;
  long active_ = 0, saturated_ = 0;
};

}  // namespace

std::unique_ptr<Controller> make_ddfc_controller(const Scenario& scenario, DdfcDesign design) {
  if (!design.schur && !design.settings.force) {
    throw std::runtime_error(
        fmt::format("ddfc design '{}' is not stable: spectral radius of A_c = {:.6f} (set "
                    "ddfc.force=1 to run it anyway)",
                    design.settings.design, design.spectral_radius));
  }
  (void)scenario;
  return std::make_unique<DdfcRuntime>(std::move(design));
}

namespace {

// ddfc.design = auto: candidate gains, each checked by the nonlinear closed loop
DdfcDesign auto_design(const Scenario& scenario, const DdfcSettings& user) {
  const mjModel* m = scenario.model.get();
  const Section section = scenario.section();
  const int n = scenario.chain.n;
  struct Candidate {
    std::string gains;
    double value;  // radius or R
    double epsilon;
  };
  std::vector<Candidate> candidates;
  for (double eps : {0.5, 1.0, 2.0}) {
    for (double r : {0.8, 0.9}) candidates.push_back({"radial", r, eps});
    for (double R : {1e-4, 1e-6}) candidates.push_back({"lqr", R, eps});
  }
  ClosedLoopSettings check;
  check.duration = scenario.params.number("run.duration");
  check.log_dt = 0;
  check.converge_tol = 1e-8;
  check.stop_when_converged = true;

  std::optional<DdfcDesign> best;
  double best_time = INFINITY, best_u = INFINITY;
  std::vector<std::string> tried;
  // the orbit and A, B do not depend on the candidate: design once, then swap gains
  DdfcSettings base = user;
  base.design = "projected";
  base.gains = "radial";
  const DdfcDesign first = design_ddfc(m, scenario.chain, section, base);
  for (const Candidate& c : candidates) {
    DdfcSettings s = base;
    s.gains = c.gains;
    s.epsilon = c.epsilon;
    (c.gains == "radial" ? s.radius : s.lqr_r) = c.value;
    DdfcDesign d = first;
    d.settings = s;
    d.notes = {first.notes.front()};
    try {
      design_gains(d);
      finish_spectrum(d);
    } catch (const std::exception& e) {
      tried.push_back(
          fmt::format("{} {} eps {}: design failed ({})", c.gains, c.value, c.epsilon, e.what()));
      continue;
    }
    // starts: 0.01 off the orbit in every component but q1, and the scenario's own
    Eigen::VectorXd off = d.orbit.x0;
    off.tail(2 * n - 1).array() += 0.01;
    double t_total = 0, u_max = 0;
    bool ok = d.schur;
    for (int start = 0; start < 2 && ok; ++start) {
      const Eigen::VectorXd q0 =
          start == 0 ? Eigen::VectorXd(off.head(n)) : scenario.initial_qpos();
      const Eigen::VectorXd qd0 =
          start == 0 ? Eigen::VectorXd(off.tail(n)) : scenario.initial_qvel();
      auto controller = make_ddfc_controller(scenario, d);
      NullSink sink;
      const RunResult r = run_closed_loop(m, section, q0, qd0, *controller, check, sink);
      ok = r.status == "ok" && r.t_converged >= 0;
      t_total = std::max(t_total, r.t_converged);
      u_max = std::max(u_max, r.max_abs_u);
    }
    tried.push_back(
        ok ? fmt::format("{} {} eps {}: converges by {:.1f} s, max |u| {:.0f} N m", c.gains,
                         c.value, c.epsilon, t_total, u_max)
           : fmt::format("{} {} eps {}: does not converge", c.gains, c.value, c.epsilon));
    std::fprintf(stderr, "ddfc auto: %s\n", tried.back().c_str());
    if (ok && (t_total < best_time - 1e-9 || (t_total < best_time + 1e-9 && u_max < best_u))) {
      best = d;
      best_time = t_total;
      best_u = u_max;
    }
  }
  if (!best) {
    std::string all;
    for (const auto& t : tried) all += (all.empty() ? "" : "; ") + t;
    throw std::runtime_error("ddfc auto: no candidate design converges (" + all + ")");
  }
  best->settings.design = "auto";
  best->notes.push_back(
      fmt::format("auto: chose {} (epsilon {}) as the fastest of the candidates that converge both "
                  "from 0.01 off the "
                  "orbit and from the scenario's initial state",
                  best->settings.gains == "radial"
                      ? fmt::format("radial gains, radius {}", best->settings.radius)
                      : fmt::format("LQR gains, R = {} I", best->settings.lqr_r),
                  best->settings.epsilon));
  for (const auto& t : tried) best->notes.push_back("auto tried: " + t);
  return *best;
}

}  // namespace

std::unique_ptr<Controller> make_ddfc_controller(const Scenario& scenario) {
  const DdfcSettings s = DdfcSettings::from(scenario);
  if (s.design == "auto") return make_ddfc_controller(scenario, auto_design(scenario, s));
  return make_ddfc_controller(
      scenario, design_ddfc(scenario.model.get(), scenario.chain, scenario.section(), s));
}

}  // namespace gymsim
