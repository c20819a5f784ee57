#include "plugins/control/ddfc/ddfc_design.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>

#include "controllers/lqr.h"
#include "controllers/pole_placement.h"
#include "plugins/base/field_error.h"
#include "plugins/base/json_output.h"

namespace gymsim {

const char* to_string(DdfcDesignKind kind) {
  switch (kind) {
    case DdfcDesignKind::paper:
      return "paper";
    case DdfcDesignKind::projected:
      return "projected";
    case DdfcDesignKind::automatic:
      return "auto";
  }
  return "?";
}

const char* to_string(DdfcGains gains) {
  switch (gains) {
    case DdfcGains::poles:
      return "poles";
    case DdfcGains::radial:
      return "radial";
    case DdfcGains::lqr:
      return "lqr";
  }
  return "?";
}

const char* to_string(DdfcCaptureKind kind) {
  switch (kind) {
    case DdfcCaptureKind::none:
      return "none";
    case DdfcCaptureKind::orbit:
      return "orbit";
    case DdfcCaptureKind::automatic:
      return "auto";
  }
  return "?";
}

namespace {

// the compensator acting on all section coordinates z: y = mu P (z - z_prev)
DdfcCompensator lifted(const DdfcCompensator& c, const Eigen::MatrixXd& P) {
  return {c.Ahat, c.Bhat * P, c.Chat, c.Dhat * P, c.mu};
}

void finish_spectrum(DdfcDesign& d) {
  d.spectrum = ddfc_spectrum(d.A, d.B, d.compensator);
  d.spectral_radius = d.spectrum.cwiseAbs().maxCoeff();
  d.schur = d.spectral_radius < 1;
  d.spectrum_section = spectrum_on(d, d.lin.A, d.lin.B);
}

void design_paper(DdfcDesign& d) {
  const DdfcSettings& s = d.settings;
  d.A = d.lin.A;
  d.B = d.lin.B;
  d.projection = Eigen::MatrixXd::Identity(d.A.rows(), d.A.rows());
  if (s.poles.size() != d.A.rows()) {
    throw FieldError("poles",
                     fmt::format("needs {} poles ({} re,im pairs) for `design` = paper, got {}",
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
    throw FieldError(
        "poles",
        fmt::format("cannot be placed by `design` = paper: in the paper's {} coordinates the q1 "
                    "mode (eigenvalue 0, a zero row of A) is uncontrollable, so only {} modes can "
                    "move, and conjugate pairs alone cannot fill an odd number; list a real pole "
                    "too, or use `design` = projected ({})",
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
  d.compensator = ddfc_paper(d.A, d.B, d.K, s.mu);      // eq. (27)
  d.notes.push_back(
      fmt::format("paper design: eq. (27), (37) in the 2n coordinates; cond(I - A) = {:.3g}",
                  (I - d.A).jacobiSvd().singularValues()(0) /
                      (I - d.A).jacobiSvd().singularValues().tail(1)(0)));
}

// the open-loop multipliers moved radially to |z| = radius: the requested decay rate with the
// least change of the spectrum, hence small gains
void radial_gains(DdfcDesign& d) {
  const double radius = d.settings.radius;
  const Eigen::VectorXcd open = Eigen::EigenSolver<Eigen::MatrixXd>(d.A, false).eigenvalues();
  Eigen::VectorXcd poles = open;
  for (Eigen::Index i = 0; i < open.size(); ++i) {
    if (std::abs(open[i]) > radius) poles[i] = open[i] * (radius / std::abs(open[i]));
  }
  d.K = place_poles(d.A, d.B, poles);
  d.notes.push_back(
      fmt::format("gains by pole placement (SLICOT SB01BD), the open-loop multipliers "
                  "moved radially to modulus {}",
                  radius));
}

void lqr_gains(DdfcDesign& d) {
  const DdfcSettings& s = d.settings;
  const Eigen::Index dim = d.A.rows();
  const LqrResult lqr = discrete_lqr(d.A, d.B, s.lqr_q * Eigen::MatrixXd::Identity(dim, dim),
                                     s.lqr_r * Eigen::MatrixXd::Identity(d.B.cols(), d.B.cols()));
  d.K = lqr.K;
  d.notes.push_back(fmt::format(
      "gains by discrete LQR (SLICOT SB02OD), Q = {} I, R = {} I: spectral radius {:.4f}", s.lqr_q,
      s.lqr_r, lqr.spectral_radius));
}

// the first design-size poles of ddfc.poles, placed
void placed_gains(DdfcDesign& d) {
  const Eigen::VectorXcd& requested = d.settings.poles;
  const Eigen::Index dim = d.A.rows();
  if (requested.size() < dim) {
    throw FieldError("poles", fmt::format("needs {} poles for `design` = projected, got {}", dim,
                                          requested.size()));
  }
  Eigen::VectorXcd poles = requested.head(dim);
  if (requested.size() > dim) {
    // keep conjugate pairs whole: a cut through a pair moves the cut one back
    if (std::abs(poles[dim - 1].imag()) > 0 &&
        std::abs(poles[dim - 1] - std::conj(requested[dim])) < 1e-12) {
      throw FieldError("poles", "split a conjugate pair at the design's size");
    }
    d.notes.push_back(
        fmt::format("using the first {} of the {} requested poles", dim, requested.size()));
  }
  d.K = place_poles(d.A, d.B, poles);
  d.notes.push_back("gains by pole placement (SLICOT SB01BD)");
}

// gains (ddfc.gains) and the corrected compensator on the split system already in d.A, d.B
void design_gains(DdfcDesign& d) {
  switch (d.settings.gains) {
    case DdfcGains::radial:
      radial_gains(d);
      break;
    case DdfcGains::lqr:
      lqr_gains(d);
      break;
    case DdfcGains::poles:
      placed_gains(d);
      break;
  }
  d.compensator = ddfc_general(d.A, d.B, d.K, d.settings.mu);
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

// A giant swing whose relative joint motion (periodic_orbit.h) is below this is a straight-body
// one: GRM-I's at qd1 = 6.7 and 7.483 have 0.45 and 0.40, the random gymnasts' of
// scripts/robot-classes.py 0.1-0.45; the wild orbits shoot also finds there 0.8-1.9. (The papers'
// case II and GRM-II orbits, 2.4 and 1.3, are wild ones: the only ones at their qd1.)
constexpr double kStraight = 0.6;

// The design orbit of an automatic design whose orbit_qd1 came from the start: the start's own
// orbit when it is a straight-body one, else the straight-body orbit at the nearest of qd1 +-
// 0.4, +- 0.8 (a random gymnast's family can have only wild orbits at some qd1, and the capture
// toward those is slow or fails), else the start's own.
PeriodicOrbit straight_orbit_near(const mjModel* m, const ChainInfo& chain, double qd1,
                                  const ShootOptions& shoot, std::vector<std::string>& notes) {
  std::optional<PeriodicOrbit> own;
  std::string own_error;
  try {
    own = find_symmetric_orbit(m, chain, qd1, shoot);
    if (own->joint_motion < kStraight) return *own;
  } catch (const std::runtime_error& e) {
    own_error = e.what();
  }
  ShootOptions quiet = shoot;
  quiet.name_nearest = false;  // a miss only moves on to the next
  for (const double d : {0.4, -0.4, 0.8, -0.8}) {
    const double q = qd1 + d;
    if (q * qd1 <= 0) continue;
    try {
      PeriodicOrbit o = find_symmetric_orbit(m, chain, q, quiet);
      if (o.joint_motion >= kStraight) continue;
      notes.push_back(fmt::format(
          "design orbit at qd1 = {:g} rad/s, the nearest straight-body one (relative joint "
          "motion {:.3g}; the start's qd1 = {:g} has {})",
          q, o.joint_motion, qd1,
          own ? fmt::format("{:.3g}", own->joint_motion) : std::string("no orbit")));
      return o;
    } catch (const std::runtime_error&) {
      // no orbit at this qd1: try the next
    }
  }
  if (!own) throw std::runtime_error(own_error);
  notes.push_back(fmt::format(
      "no straight-body orbit within 0.8 rad/s of qd1 = {:g}: the design orbit there has "
      "relative joint motion {:.3g}",
      qd1, own->joint_motion));
  return *own;
}

// the design orbit and A, B there (from d.orbits when a design with the same qd1 and guess found
// them); an error about the shooting's or the linearization's fields names the DdfcSettings
// field that filled it
void orbit_and_jacobians(DdfcDesign& d, const mjModel* m, const ChainInfo& chain,
                         const Section& section, bool along_family, const Interrupt& interrupt) {
  const std::optional<Eigen::VectorXd>& guess = d.settings.orbit_guess;
  if (guess && !along_family) {
    if (std::optional<DdfcOrbitCache::Entry> known = d.orbits->find(d.settings.orbit_qd1, *guess)) {
      d.orbit = std::move(known->orbit);
      d.lin = std::move(known->lin);
      return;
    }
  }
  ShootOptions shoot;
  shoot.guess = d.settings.orbit_guess;
  shoot.interrupt = interrupt;
  LinearizeOptions lo;
  lo.interrupt = interrupt;
  lo.tau = d.settings.tau;
  lo.full = d.settings.design == DdfcDesignKind::paper;
  try {
    if (along_family && !shoot.guess) {
      d.orbit = straight_orbit_near(m, chain, d.settings.orbit_qd1, shoot, d.notes);
      d.settings.orbit_qd1 = d.orbit.x0[chain.n];
    } else {
      d.orbit = find_symmetric_orbit(m, chain, d.settings.orbit_qd1, shoot);
    }
    d.lin = linearize_poincare_map(m, section, d.orbit.x0, lo);
    if (guess && !along_family) d.orbits->add(d.settings.orbit_qd1, *guess, {d.orbit, d.lin});
  } catch (const FieldError& e) {
    static const std::map<std::string, std::string> fields = {{"qd1", "orbit_qd1"},
                                                              {"guess", "orbit_guess"}};
    const auto f = fields.find(e.field());
    if (f == fields.end()) throw;
    throw e.renamed(f->second);
  }
}

}  // namespace

std::vector<std::uint64_t> DdfcOrbitCache::key(double qd1, const Eigen::VectorXd& guess) {
  std::vector<std::uint64_t> k(static_cast<size_t>(guess.size()) + 1);
  std::memcpy(k.data(), &qd1, sizeof qd1);
  std::memcpy(k.data() + 1, guess.data(), sizeof(double) * static_cast<size_t>(guess.size()));
  return k;
}

std::optional<DdfcOrbitCache::Entry> DdfcOrbitCache::find(double qd1,
                                                          const Eigen::VectorXd& guess) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto e = entries_.find(key(qd1, guess));
  if (e == entries_.end()) return std::nullopt;
  return e->second;
}

void DdfcOrbitCache::add(double qd1, const Eigen::VectorXd& guess, const Entry& entry) {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.emplace(key(qd1, guess), entry);
}

long DdfcOrbitCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<long>(entries_.size());
}

nlohmann::json DdfcDesign::to_json() const {
  nlohmann::json j;
  const bool paper = settings.design == DdfcDesignKind::paper;
  j["design"] = to_string(settings.design);
  j["gains"] = to_string(paper ? DdfcGains::poles : settings.gains);
  j["mu"] = settings.mu;
  j["epsilon"] = settings.epsilon;
  j["tau"] = settings.tau;
  j["design_model"] = model.empty() ? "plant" : model;
  j["orbit"] = {
      {"x0", vector_json(orbit.x0)}, {"period", orbit.period}, {"residual", orbit.residual}};
  j["coordinates"] = lin.coords.names();
  j["open_loop_eigenvalues"] = eigenvalues_json(lin.A);
  // eq. (16): the Poincare map's Jacobians in the section coordinates, and the system the gains
  // are designed on (the projected design's basis maps one to the other: x_design =
  // projection x, K acts on x_design; the paper's design: projection = I)
  j["section_A"] = matrix_json(lin.A);
  j["section_B"] = matrix_json(lin.B);
  j["A"] = matrix_json(A);
  j["B"] = matrix_json(B);
  j["projection"] = matrix_json(projection);
  j["K"] = matrix_json(K);
  // eq. (24): the dynamic compensator on y = mu projection (x(k) - x(k-1))
  j["compensator"] = {{"Ahat", matrix_json(compensator.Ahat)},
                      {"Bhat", matrix_json(compensator.Bhat)},
                      {"Chat", matrix_json(compensator.Chat)},
                      {"Dhat", matrix_json(compensator.Dhat)},
                      {"mu", compensator.mu}};
  j["closed_loop_spectrum"] = spectrum_json(spectrum);
  j["closed_loop_spectrum_section"] = spectrum_json(spectrum_section);
  j["spectral_radius"] = spectral_radius;
  j["schur"] = schur;
  j["notes"] = notes;
  if (!on_plant.is_null()) j["on_plant"] = on_plant;
  if (capture) j["capture"] = capture->to_json();
  if (fast) {
    j["fast_stage"] = {{"radius", settings.fast_radius},
                       {"below", settings.fast_below},
                       {"leave", settings.fast_leave},
                       {"K", matrix_json(fast->K)},
                       {"closed_loop_spectrum", spectrum_json(fast->spectrum)},
                       {"spectral_radius", fast->spectral_radius}};
  }
  j["design_seconds"] = design_seconds;
  return j;
}

void add_fast_stage(DdfcDesign& d) {
  const DdfcSettings& s = d.settings;
  d.fast.reset();
  if (s.fast_radius == 0) return;
  if (!(s.fast_below > 0)) throw FieldError("fast_below", "must be > 0");
  if (!(s.fast_below <= s.fast_leave))
    throw FieldError("fast_below", fmt::format("= {:g} must not exceed `fast_leave` = {:g}",
                                               s.fast_below, s.fast_leave));
  DdfcGainChoice fast;
  fast.radius = s.fast_radius;
  fast.epsilon = s.epsilon;
  const DdfcDesign f = with_gains(d, fast);
  if (!(f.spectral_radius < d.spectral_radius)) {
    throw FieldError("fast_radius",
                     fmt::format("= {:g} gives a closed loop no faster than the capture stage's "
                                 "(spectral radius {:.4f} against {:.4f})",
                                 s.fast_radius, f.spectral_radius, d.spectral_radius));
  }
  d.fast = DdfcDesign::Fast{f.K,          f.compensator,
                            f.projection, d.orbit.x0[d.orbit.x0.size() / 2],
                            f.spectrum,   f.spectral_radius};
  d.notes.push_back(fmt::format(
      "gain schedule: once |x(k) - x(k-1)| < {:g}, radial gains to {:g} (max |K| {:.0f}), until "
      "it reaches {:g}{}",
      s.fast_below, s.fast_radius, f.K.cwiseAbs().maxCoeff(), s.fast_leave,
      s.fast_redesign ? ", designed again on the orbit through the state where it takes over"
                      : ""));
}

namespace {

// base's settings for a design on the symmetric orbit of the family through the section state x
// (its qd1; Newton from x's qd2..qdn), without a capture stage
DdfcSettings settings_at(const DdfcDesign& base, int n, const Eigen::VectorXd& x) {
  DdfcSettings s = base.settings;
  s.design = DdfcDesignKind::projected;
  s.capture = DdfcCaptureKind::none;  // what is designed acts on the captured motion
  s.orbit_qd1 = x[n];
  s.orbit_guess = x.tail(n - 1);
  s.orbit_qd1_from_start = false;
  return s;
}

}  // namespace

DdfcDesign::Fast fast_stage_at(const DdfcDesign& base, const mjModel* m, const ChainInfo& chain,
                               const Section& section, const Eigen::VectorXd& x,
                               const Interrupt& interrupt) {
  DdfcSettings s = settings_at(base, chain.n, x);
  s.gains = DdfcGains::radial;
  s.radius = s.fast_radius;
  s.fast_radius = 0;
  const DdfcDesign f = design_ddfc(m, chain, section, s, interrupt, base.orbits);
  if (!f.schur) throw std::runtime_error("the fast stage's loop there is not Schur");
  return {f.K, f.compensator, f.projection, s.orbit_qd1, f.spectrum, f.spectral_radius};
}

DdfcDesign design_at(const DdfcDesign& base, const mjModel* m, const ChainInfo& chain,
                     const Section& section, const Eigen::VectorXd& x, const Interrupt& interrupt) {
  const DdfcDesign d =
      design_ddfc(m, chain, section, settings_at(base, chain.n, x), interrupt, base.orbits);
  if (!d.schur) throw std::runtime_error("the delayed-feedback loop there is not Schur");
  return d;
}

Eigen::VectorXcd spectrum_on(const DdfcDesign& d, const Eigen::MatrixXd& A,
                             const Eigen::MatrixXd& B) {
  return ddfc_spectrum(A, B, lifted(d.compensator, d.projection));
}

void assess_on_plant(DdfcDesign& d, const mjModel* plant, const ChainInfo& chain,
                     const Section& section, const Interrupt& interrupt) {
  PeriodicOrbit orbit;
  ShootOptions from_design;
  from_design.guess = d.orbit.x0.tail(chain.n - 1);
  from_design.interrupt = interrupt;
  try {
    try {
      orbit = find_symmetric_orbit(plant, chain, d.orbit.x0[chain.n], from_design);
    } catch (const std::exception&) {
      ShootOptions grid;
      grid.interrupt = interrupt;
      orbit = find_symmetric_orbit(plant, chain, d.orbit.x0[chain.n], grid);
    }
  } catch (const std::exception& e) {
    d.on_plant = {
        {"note", std::string("the plant has no symmetric orbit at the design's qd1: ") + e.what()}};
    return;
  }
  LinearizeOptions lo;
  lo.tau = d.settings.tau;
  lo.full = d.settings.design == DdfcDesignKind::paper;
  lo.interrupt = interrupt;
  PoincareLinearization lin;
  try {
    lin = linearize_poincare_map(plant, section, orbit.x0, lo);
  } catch (const std::exception& e) {
    d.on_plant = {{"note", std::string("the plant's map cannot be linearized: ") + e.what()}};
    return;
  }
  const Eigen::VectorXcd s = spectrum_on(d, lin.A, lin.B);
  Eigen::Index family = 0;
  (s.array() - 1.0).abs().minCoeff(&family);  // the plant's own family eigenvalue 1
  double radius = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (i != family) radius = std::max(radius, std::abs(s[i]));
  }
  d.on_plant = {{"orbit", {{"x0", vector_json(orbit.x0)}, {"period", orbit.period}}},
                {"closed_loop_spectrum", spectrum_json(s)},
                {"spectral_radius", radius},
                {"schur", radius < 1}};
}

DdfcDesign design_ddfc(const mjModel* m, const ChainInfo& chain, const Section& section,
                       const DdfcSettings& s, const Interrupt& interrupt,
                       std::shared_ptr<DdfcOrbitCache> orbits) {
  if (s.design == DdfcDesignKind::automatic)
    throw std::logic_error("design_ddfc: an automatic design is made by design_ddfc_auto");
  if (std::abs(s.mu) != 1) throw FieldError("mu", "must be 1 or -1");
  if (section.joint != 0 ||
      std::abs(std::remainder(section.level - chain.top_angle, 2 * M_PI)) > 1e-12) {
    throw std::invalid_argument(
        "DDFC needs the Poincare section at the handstand (q1 at its top angle, crossed "
        "increasing): leave the section at its default");
  }
  require_smooth(m, "a DDFC design");
  check_input_limit(chain, s.u_max, "u_max");
  if (s.fast_radius > 0 && s.design == DdfcDesignKind::paper)
    throw FieldError("fast_radius", "needs `design` = projected or auto");
  const auto start = std::chrono::steady_clock::now();
  DdfcDesign d;
  d.settings = s;
  if (orbits) d.orbits = std::move(orbits);
  d.u_lower = chain.u_lower;
  d.u_upper = chain.u_upper;
  orbit_and_jacobians(d, m, chain, section, s.orbit_qd1_from_start, interrupt);
  if (s.design == DdfcDesignKind::paper) {
    design_paper(d);
  } else {
    design_projected(d);
  }
  finish_spectrum(d);
  add_fast_stage(d);
  // the capture stage on the design orbit (an automatic design asks for it itself)
  if (s.capture == DdfcCaptureKind::orbit)
    d.capture = design_capture(m, chain, d.orbit, s.capture_q, s.capture_r, interrupt);
  d.design_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return d;
}

DdfcDesign with_gains(const DdfcDesign& base, const DdfcGainChoice& choice) {
  if (base.settings.design != DdfcDesignKind::projected)
    throw std::logic_error("with_gains: the base design must be a projected one");
  DdfcDesign d = base;
  d.fast.reset();
  d.settings.gains = choice.gains;
  d.settings.radius = choice.radius;
  d.settings.lqr_q = choice.lqr_q;
  d.settings.lqr_r = choice.lqr_r;
  d.settings.poles = choice.poles;
  d.settings.epsilon = choice.epsilon;
  d.notes = {base.notes.front()};  // the family split
  design_gains(d);
  finish_spectrum(d);
  return d;
}

}  // namespace gymsim
