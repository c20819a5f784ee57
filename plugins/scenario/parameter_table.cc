#include "plugins/scenario/parameter_table.h"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <type_traits>

#include "plugins/sim/parallel.h"

namespace gymsim {
namespace {

using Kind = ParameterSpec::Kind;
constexpr double kInf = std::numeric_limits<double>::infinity();

// One parameter bound to a field of the settings struct S: its spec, with the default read
// from a default-made S, and how a set value is written into an S. `field` is a member
// pointer or a function S& -> T&.
template <class S>
struct Binding {
  ParameterSpec spec;
  std::function<void(const Parameters&, S&)> read;
};

template <class S>
using Bindings = std::vector<Binding<S>>;

template <class S, class F>
decltype(auto) field_of(F field, S& s) {
  return std::invoke(field, s);
}

template <class S, class F>
Binding<S> number_binding(const char* name, F field, const char* units, double lo, double hi,
                          const char* doc, bool whole, bool has_default) {
  S defaults{};
  ParameterSpec spec{name, Kind::number, units, doc, {}, "", 1, lo, hi, whole, {}};
  if (has_default) spec.default_value = {static_cast<double>(field_of(field, defaults))};
  return {spec, [field, name = spec.name](const Parameters& p, S& s) {
            using T = std::decay_t<decltype(field_of(field, s))>;
            if constexpr (std::is_same_v<T, bool>) {
              field_of(field, s) = p.integer(name) != 0;
            } else if constexpr (std::is_integral_v<T>) {
              field_of(field, s) = p.integer(name);
            } else {
              field_of(field, s) = p.number(name);
            }
          }};
}

// a real number in [lo, hi]
template <class S, class F>
Binding<S> number(const char* name, F field, const char* units, double lo, double hi,
                  const char* doc) {
  return number_binding<S>(name, field, units, lo, hi, doc, false, true);
}

// a whole number in [lo, hi] (an int, a bool as 0/1, or a sign)
template <class S, class F>
Binding<S> whole(const char* name, F field, double lo, double hi, const char* doc) {
  return number_binding<S>(name, field, "", lo, hi, doc, true, true);
}

// a number whose default depends on the model or the start (no default in the table)
template <class S, class F>
Binding<S> derived(const char* name, F field, const char* units, const char* doc) {
  return number_binding<S>(name, field, units, -kInf, kInf, doc, false, false);
}

// a text naming one value of an enum (to_string gives the names)
template <class S, class F, class E>
Binding<S> choice(const char* name, F field, std::vector<E> values, const char* doc) {
  S defaults{};
  ParameterSpec spec{name, Kind::text, "",   doc,   {}, to_string(field_of(field, defaults)),
                     1,    -kInf,      kInf, false, {}};
  for (E v : values) spec.choices.push_back(to_string(v));
  return {spec, [field, values, name = spec.name](const Parameters& p, S& s) {
            for (E v : values) {
              if (p.text(name) == to_string(v)) field_of(field, s) = v;
            }
          }};
}

// a free text (a file name) in a std::string field
template <class S, class F>
Binding<S> text(const char* name, F field, const char* doc) {
  S defaults{};
  ParameterSpec spec{name, Kind::text, "",   doc,   {}, field_of(field, defaults),
                     1,    -kInf,      kInf, false, {}};
  return {spec, [field, name = spec.name](const Parameters& p, S& s) {
            field_of(field, s) = p.text(name);
          }};
}

// a vector (an Eigen vector field, or std::optional of one); length 0: set by the model
template <class S, class F>
Binding<S> vector(const char* name, F field, const char* units, int length, const char* doc) {
  S defaults{};
  ParameterSpec spec{name, Kind::vector, units, doc, {}, "", length, -kInf, kInf, false, {}};
  using T = std::decay_t<decltype(field_of(field, defaults))>;
  if constexpr (!std::is_same_v<T, std::optional<Eigen::VectorXd>>) {
    const auto& d = field_of(field, defaults);
    spec.default_value.assign(d.data(), d.data() + d.size());
  }
  return {spec, [field, name = spec.name](const Parameters& p, S& s) {
            const std::vector<double>& v = p.vector(name);
            field_of(field, s) =
                Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
          }};
}

// a vector with its own reader (values not stored as they are)
template <class S>
Binding<S> vector_read(const char* name, const char* units, const char* doc,
                       std::function<void(const std::vector<double>&, S&)> read) {
  ParameterSpec spec{name, Kind::vector, units, doc, {}, "", 0, -kInf, kInf, false, {}};
  return {spec, [read, name = spec.name](const Parameters& p, S& s) { read(p.vector(name), s); }};
}

template <class S>
S read_all(const Bindings<S>& bindings, const Parameters& p, S s) {
  for (const Binding<S>& b : bindings) {
    if (p.is_set(b.spec.name)) b.read(p, s);
  }
  return s;
}

// ---------------------------------------------------------------- the table

ControllerKind& kind_of(ControllerKind& k) { return k; }

const Bindings<ControllerKind>& controller_parameters() {
  static const Bindings<ControllerKind> b = {
      choice<ControllerKind>("controller", &kind_of,
                             std::vector<ControllerKind>{ControllerKind::none, ControllerKind::ddfc,
                                                         ControllerKind::composite},
                             "control law run on the robot"),
  };
  return b;
}

// initial.qpos, initial.qvel: the keyframe `initial` of the scenario (scenario/scenario.cc),
// within the 1e10 beyond which MuJoCo calls a state diverged (mjMAXVAL)
std::vector<ParameterSpec> initial_state_parameters() {
  constexpr double kMaxState = 1e10;
  return {
      {"initial.qpos",
       Kind::vector,
       "rad",
       "initial joint angles (keyframe 'initial'; length nq)",
       {},
       "",
       0,
       -kMaxState,
       kMaxState,
       false,
       {}},
      {"initial.qvel",
       Kind::vector,
       "rad/s",
       "initial joint velocities (keyframe 'initial'; length nv)",
       {},
       "",
       0,
       -kMaxState,
       kMaxState,
       false,
       {}},
  };
}

// model.<body>.*: a body's inertial numbers, set on the model as loaded before anything else
// (scenario/model_parameters.h), each defaulting to the model's own value; the checks that a
// moving body's numbers must pass are made there, with the model
std::vector<ParameterSpec> model_patterns() {
  const auto pattern = [](const char* name, Kind kind, const char* units, int length,
                          const char* doc) {
    return ParameterSpec{name, kind, units, doc, {}, "", length, -kInf, kInf, false, {}};
  };
  return {
      pattern("model.<body>.mass", Kind::number, "kg", 1, "mass of the body (positive)"),
      pattern("model.<body>.com", Kind::vector, "m", 3, "centre of mass in the body frame"),
      pattern("model.<body>.inertia", Kind::vector, "kg m^2", 3,
              "principal moments of inertia about the centre of mass, on the model's principal "
              "axes (positive, I1 + I2 >= I3 in every order)"),
  };
}

// clang-format off
const Bindings<Section>& section_parameters() {
  static const Bindings<Section> b = {
      whole<Section>("section.joint", &Section::joint, 0, kInf, "joint whose angle defines the Poincare section (0: q1)"),
      derived<Section>("section.level", &Section::level, "rad", "section angle, reduced mod 2 pi to [-pi, pi) (default: the handstand, -pi gymnast, 0 chain)"),
      whole<Section>("section.direction", &Section::direction, -1, 1, "+1: crossed while increasing, -1: while decreasing"),
  };
  return b;
}

const Bindings<ClosedLoopSettings>& run_parameters() {
  using S = ClosedLoopSettings;
  static const Bindings<S> b = {
      number<S>("run.duration", &S::duration, "s", 0, 1e7, "simulated time"),
      number<S>("run.log_dt", &S::log_dt, "s", 0, kInf, "trajectory.csv sample interval (0: every step)"),
      number<S>("run.converge_tol", &S::converge_tol, "", 0, kInf, "step_norm below which a run counts as converged"),
  };
  return b;
}

// DDFC (paper 1, sec. 4.2.2; control/ddfc_design.h)
const Bindings<DdfcSettings>& ddfc_parameters() {
  using S = DdfcSettings;
  static const Bindings<S> b = {
      choice<S>("ddfc.design", &S::design, std::vector<DdfcDesignKind>{DdfcDesignKind::paper, DdfcDesignKind::projected, DdfcDesignKind::automatic}, "paper (eq. 27, 37 as printed), projected (family mode split off) or auto"),
      choice<S>("ddfc.gains", &S::gains, std::vector<DdfcGains>{DdfcGains::poles, DdfcGains::radial, DdfcGains::lqr}, "projected design: poles (ddfc.poles), radial (ddfc.radius) or lqr"),
      whole<S>("ddfc.mu", &S::mu, -1, 1, "sign of the delayed difference y = mu (x(k) - x(k-1)) (eq. 24)"),
      number<S>("ddfc.epsilon", &S::epsilon, "rad, rad/s", 0, kInf, "capture radius: the law acts only while |x(k) - x(k-1)| < epsilon"),
      number<S>("ddfc.tau", &S::tau, "s", -kInf, kInf, "control period: each pulse lasts tau after its crossing (eq. 23); from one model timestep to 1 s (checked with the model, scenario/scenario.cc)"),
      vector_read<S>("ddfc.poles", "", "closed-loop poles as re,im pairs", [](const std::vector<double>& v, S& s) {
        if (v.size() % 2 != 0) throw std::invalid_argument("ddfc.poles must list re,im pairs");
        s.poles.resize(static_cast<Eigen::Index>(v.size() / 2));
        for (size_t i = 0; i < v.size() / 2; ++i) s.poles[static_cast<Eigen::Index>(i)] = {v[2 * i], v[2 * i + 1]};
      }),
      number<S>("ddfc.radius", &S::radius, "", 0, 1, "radial gains: the modulus the open-loop multipliers are moved to"),
      number<S>("ddfc.fast_radius", &S::fast_radius, "", 0, 1, "gain schedule: once captured, the multipliers moved radially to this modulus (0: one stage)"),
      number<S>("ddfc.fast_below", &S::fast_below, "rad, rad/s", 0, kInf, "gain schedule: the fast stage takes over once |x(k) - x(k-1)| < fast_below"),
      number<S>("ddfc.fast_leave", &S::fast_leave, "rad, rad/s", 0, kInf, "gain schedule: and hands back once |x(k) - x(k-1)| >= fast_leave"),
      whole<S>("ddfc.fast_redesign", &S::fast_redesign, 0, 1, "gain schedule: 1: the fast gains designed again on the orbit through the state where they take over; 0: on the design orbit"),
      number<S>("ddfc.lqr_q", &S::lqr_q, "", 0, kInf, "LQR state weight (Q = q I)"),
      number<S>("ddfc.lqr_r", &S::lqr_r, "1/(N m)^2", 1e-300, kInf, "LQR input weight (R = r I)"),
      derived<S>("ddfc.orbit_qd1", &S::orbit_qd1, "rad/s", "qd1 of the design orbit at the handstand (default: the initial qd1)"),
      vector<S>("ddfc.orbit_guess", &S::orbit_guess, "rad/s", 0, "shooting start for qd2..qdn (default: grid search)"),
      number<S>("ddfc.u_max", &S::u_max, "N m", 0, kInf, "input limit per joint (0: none)"),
      whole<S>("ddfc.force", &S::force, 0, 1, "1: run a design whose closed loop is not Schur"),
      text<S>("ddfc.design_model", &S::design_model, "file of the model the orbit, A, B and gains are designed on, relative to the scenario file (default: the plant, the scenario's own model with its model.* values)"),
      number<S>("ddfc.auto_horizon", &S::auto_horizon, "s", 0, 1e7, "design auto: longest closed-loop trial of a candidate (trials stop earlier when captured or escaped)"),
      whole<S>("ddfc.auto_threads", &S::auto_threads, 0, max_threads(), "design auto: threads running the candidates' trials (0: one per core)"),
  };
  return b;
}

// composite control (paper 2, eq. 33 and Theorem 2; control/composite_runtime.h)
const Bindings<CompositeSettings>& composite_parameters() {
  using S = CompositeSettings;
  static const Bindings<S> b = {
      number<S>("composite.theta", [](S& s) -> double& { return s.law.theta; }, "", 1e-6, 1e6, "Theta of eq. (33): time-scale factor of the fast sigma loop"),
      vector<S>("composite.k", [](S& s) -> Eigen::Vector4d& { return s.law.k; }, "N m/s^2, 1/s^3, 1/s^2, 1/s", 4, "K1..K4 of eq. (33): K1 > 0, s^3 + K4 s^2 + K3 s + K2 Hurwitz"),
      whole<S>("composite.center_joint", [](S& s) -> int& { return s.law.center; }, 1, kInf, "index of the joint carrying w, 1..n-1 (1: q2)"),
      vector<S>("composite.k_slow", [](S& s) -> Eigen::VectorXd& { return s.law.k_slow; }, "1/s^2, 1/s", 0, "K_i1, K_i2 of v_i = -K_i1 (q_i - q_i*) - K_i2 qd_i for the other joints (2 values, or 2 per joint)"),
      number<S>("composite.u_max", [](S& s) -> double& { return s.law.u_max; }, "N m", 0, kInf, "torque limit per joint (0: none)"),
      number<S>("composite.singular_tol", [](S& s) -> double& { return s.law.singular_tol; }, "", 0, 0.999, "|h_c| / (g M reach) below which the state counts as singular"),
      choice<S>("composite.on_singular", [](S& s) -> CompositeParams::OnSingular& { return s.law.on_singular; }, std::vector<CompositeParams::OnSingular>{CompositeParams::OnSingular::stop, CompositeParams::OnSingular::saturate}, "at a singular point: stop the run, or bound h_c and the torques and go on"),
      vector<S>("composite.targets", &S::targets, "rad", 0, "target postures q2..qn, flattened (q1 of each: centre of mass over the pivot; default: straight up)"),
      number<S>("composite.hold", &S::hold, "s", 1e-3, kInf, "seconds each target is held before the next (composite.targets)"),
  };
  return b;
}
// clang-format on

template <class S>
void add_specs(std::vector<ParameterSpec>& specs, const Bindings<S>& bindings) {
  for (const Binding<S>& b : bindings) specs.push_back(b.spec);
}

}  // namespace

const std::vector<ParameterSpec>& parameter_specs() {
  static const std::vector<ParameterSpec> specs = [] {
    std::vector<ParameterSpec> s;
    add_specs(s, controller_parameters());
    for (const ParameterSpec& spec : initial_state_parameters()) s.push_back(spec);
    add_specs(s, section_parameters());
    add_specs(s, run_parameters());
    add_specs(s, ddfc_parameters());
    add_specs(s, composite_parameters());
    return s;
  }();
  return specs;
}

const std::vector<ParameterSpec>& parameter_patterns() {
  static const std::vector<ParameterSpec> patterns = model_patterns();
  return patterns;
}

ControllerKind read_controller_kind(const Parameters& p) {
  return read_all(controller_parameters(), p, ControllerKind::none);
}

Section read_section(const Parameters& p, double top_angle) {
  Section s;
  s.level = top_angle;
  s = read_all(section_parameters(), p, s);
  // one section, however it is written: the level reduced to [-pi, pi), so that -pi, pi and
  // 3 pi count the same revolutions; beyond a few hundred turns the reduction loses digits
  if (!(std::abs(s.level) <= 1000))
    throw std::invalid_argument("section.level must be an angle in [-1000, 1000] rad");
  s.level -= 2 * M_PI * std::floor((s.level + M_PI) / (2 * M_PI));
  if (s.level >= M_PI) s.level -= 2 * M_PI;
  return s;
}

ClosedLoopSettings read_closed_loop(const Parameters& p) {
  return read_all(run_parameters(), p, ClosedLoopSettings{});
}

DdfcSettings read_ddfc(const Parameters& p, double initial_qd1) {
  DdfcSettings s;
  s.orbit_qd1 = initial_qd1;
  return read_all(ddfc_parameters(), p, s);
}

CompositeSettings read_composite(const Parameters& p) {
  return read_all(composite_parameters(), p, CompositeSettings{});
}

}  // namespace gymsim
