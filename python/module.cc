// gymsim._gymsim: the library's functions for Python (the package is python/gymsim/). Thin, as
// tools/ is for the command line: take the arguments, call the library with the GIL released,
// return numpy arrays and dicts. Each function's help is the command line's own --help text.
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gymsim/embed.h"
#include "plugins/analysis/linearize.h"
#include "plugins/analysis/lyapunov.h"
#include "plugins/analysis/periodic_orbit.h"
#include "plugins/base/atomic_file.h"
#include "plugins/base/json_output.h"
#include "plugins/batch/sweep.h"
#include "plugins/mujoco/chain.h"
#include "plugins/mujoco/model_builder.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/render/recorder.h"
#include "plugins/render/stick_diagram.h"
#include "plugins/scenario/scenario_run.h"
#include "plugins/sim/parallel.h"
#include "python/docs.h"
#include "python/laws.h"
#include "python/support.h"

namespace gymsim::python {
namespace {

// a scenario's controller: the Python law if given, else its own, designed here with `watch`
// able to stop the design and the law's redesigns (the watch must outlive the controller)
Controller controller_for(const Scenario& scenario, const py::object& law, bool progress,
                          SignalWatch& watch) {
  if (!law.is_none()) return python_controller(law, scenario.chain.n - 1);
  const Notify notify = notes_to_stderr(progress);
  return without_gil(watch, [&] { return make_controller(scenario, notify, watch.interrupt()); });
}

// raises the RunError kind of a run that did not end ok, with the result as its .result
void raise_unless_ok(RunStatus status, const std::string& message, const py::object& result) {
  if (status == RunStatus::ok) return;
  const char* kind = status == RunStatus::diverged  ? "Diverged"
                     : status == RunStatus::stopped ? "Stopped"
                                                    : "Escaped";
  const py::object type = py::module_::import("gymsim._gymsim").attr(kind);
  py::object error = type(std::string(to_string(status)) + ": " + message);
  error.attr("result") = result;
  PyErr_SetObject(type.ptr(), error.ptr());
  throw py::error_already_set();
}

py::object run(const std::string& path, std::optional<double> duration, const py::object& set,
               const py::object& law, bool progress) {
  const Renames names{{"overrides", "set"}};
  return translated(names, [&]() -> py::object {
    std::vector<std::string> overrides = overrides_of(set);
    add_duration(overrides, duration);
    const Scenario scenario = load_scenario(path, overrides);
    SignalWatch watch;
    Controller controller = controller_for(scenario, law, progress, watch);
    RunRecord record(scenario.chain.n);
    const Progress report = progress_to_stderr("run", progress);
    const RunResult r = without_gil(watch, [&] {
      return run_scenario(scenario, controller, {&record}, report,
                          {std::nullopt, true, watch.interrupt()});
    });
    const nlohmann::json summary = summary_json(scenario, r);
    py::object result = py::module_::import("types").attr("SimpleNamespace")(
        py::arg("summary") = python_of(summary),
        py::arg("trajectory") = trajectory_of(record, scenario.chain.u_limited),
        py::arg("sections") = sections_of(record));
    raise_unless_ok(r.status, r.message, result);
    return result;
  });
}

// the scenario's controller, designed and not run: the keys its summary would report before a
// first step, which are its design (orbit, Jacobians, gains, compensator, spectra; targets,
// gains, poles)
py::object design(const std::string& path, const py::object& set, bool progress) {
  return translated({{"overrides", "set"}}, [&]() -> py::object {
    const Scenario scenario = load_scenario(path, overrides_of(set));
    SignalWatch watch;
    Controller controller = controller_for(scenario, py::none(), progress, watch);
    RunResult r;
    r.final_state.resize(2 * scenario.chain.n);
    r.final_state << scenario.initial_qpos(), scenario.initial_qvel();
    r.controller_name = controller.name();
    if (RunObserver* summary = controller.summary()) summary->end(r);
    nlohmann::json j = r.controller.is_object() ? r.controller : nlohmann::json::object();
    j["controller"] = controller.name();
    return python_of(j);
  });
}

py::object shoot(const std::string& model, double qd1, const py::object& guess, double tol) {
  return translated({{"return_tol", "tol"}}, [&] {
    const Scenario robot = load_robot(model);
    ShootOptions options;
    options.return_tol = tol;
    if (!guess.is_none()) options.guess = vector_of(guess, "guess");
    SignalWatch watch;
    options.interrupt = watch.interrupt();
    const nlohmann::json j = without_gil(
        watch, [&] { return shoot_json(robot.model.get(), robot.chain, qd1, options); });
    return python_of(j, {{"x0", Numpy::real}, {"multipliers", Numpy::complex}});
  });
}

py::object linearize(const std::string& model, const py::object& state, std::optional<double> tau,
                     int threads, bool full, double input_step, bool variational) {
  return translated({}, [&] {
    const Scenario robot = load_scenario(model);
    const Eigen::VectorXd x = vector_of(state, "state");
    LinearizeOptions options;
    options.tau = tau;
    options.threads = threads;
    options.full = full;
    options.input_step = input_step;
    const Section section = robot.section();
    SignalWatch watch;
    options.interrupt = watch.interrupt();
    const nlohmann::json j = without_gil(
        watch, [&] { return linearize_json(robot.model.get(), section, x, options, variational); });
    return python_of(j, {{"A", Numpy::real},
                         {"B", Numpy::real},
                         {"input_steps", Numpy::real},
                         {"eigenvalues", Numpy::complex},
                         {"A_variational", Numpy::real}});
  });
}

py::object lyapunov(const std::string& model, const py::object& state, double duration,
                    double transient, double history_every) {
  return translated({}, [&] {
    const Scenario robot = load_robot(model);
    const Eigen::VectorXd x = vector_of(state, "state");
    LyapunovOptions options;
    options.duration = duration;
    options.transient = transient;
    options.history_every = history_every;
    options.validate();
    SignalWatch watch;
    const LyapunovResult r = without_gil(
        watch, [&] { return lyapunov_spectrum(robot.model.get(), x, options, watch.interrupt()); });
    Eigen::MatrixXd history(static_cast<Eigen::Index>(r.history.size()), x.size());
    for (size_t k = 0; k < r.history.size(); ++k)
      history.row(static_cast<Eigen::Index>(k)) = r.history[k].transpose();
    py::object d = python_of(r.to_json(), {{"spectrum", Numpy::real}});
    d["history_t"] = py::array_t<double>(r.history_t.size(), r.history_t.data());
    d["history"] = array_of(history);
    raise_unless_ok(
        r.status, "the motion diverged after " + std::to_string(r.elapsed) + " s: no spectrum", d);
    return d;
  });
}

std::string genmodel(const std::vector<std::vector<double>>& links, const std::string& convention,
                     const std::optional<std::string>& path, const std::optional<std::string>& name,
                     double gravity, const std::string& source) {
  return translated({{"out", "path"}}, [&] {
    ChainSpec spec;
    for (const std::vector<double>& l : links) {
      if (l.size() != 4)
        throw py::value_error("each link is (m, I, l, a): 4 numbers, got " +
                              std::to_string(l.size()));
      spec.links.push_back({l[0], l[1], l[2], l[3]});
    }
    spec.convention = parse_convention(convention);
    spec.gravity = gravity;
    spec.source = source;
    spec.name = name ? *name : path ? std::filesystem::path(*path).stem().string() : "chain";
    return make_chain_model(spec, path.value_or(""));
  });
}

// {name: (lo, hi, n)} or {name: (lo, hi)} (with samples) as the sweep's axes
std::vector<SweepAxis> axes_of(const py::dict& vary) {
  std::vector<SweepAxis> axes;
  for (const auto& [key, value] : vary) {
    const std::string name = py::str(key);
    std::string text = name + "=";
    const Eigen::VectorXd v = vector_of(value, ("vary[" + name + "]").c_str());
    for (Eigen::Index i = 0; i < v.size(); ++i)
      text += (i ? ":" : "") + py::repr(py::float_(v[i])).cast<std::string>();
    if (v.size() == 3 && v[2] == std::floor(v[2]))
      text = text.substr(0, text.rfind(':') + 1) + std::to_string(static_cast<long>(v[2]));
    axes.push_back(parse_axis(text));
  }
  return axes;
}

py::dict sweep(const std::string& path, const py::dict& vary, std::optional<long> samples,
               unsigned long seed, int threads, std::optional<double> duration,
               const py::object& set, bool progress) {
  const Renames names{{"overrides", "set"}, {"vary", "vary"}};
  return translated(names, [&] {
    SweepOptions options;
    options.axes = axes_of(vary);
    options.overrides = overrides_of(set);
    add_duration(options.overrides, duration);
    options.samples = samples.value_or(0);
    options.seed = seed;
    options.threads = threads;
    options.validate();
    check_sweep(path, options);
    SignalWatch watch;
    std::function<void(long, long)> report;
    if (progress) {
      report = [clock = std::make_shared<ProgressClock>()](long done, long total) {
        if (done < total && !clock->due()) return;
        py::gil_scoped_acquire gil;
        py::module_::import("sys").attr("stderr").attr("write")(
            "sweep: " + std::to_string(done) + "/" + std::to_string(total) + " runs\n");
      };
    }
    const std::vector<SweepRow> rows = without_gil(watch, [&] {
      return run_sweep(path, options, report, notes_to_stderr(progress), watch.interrupt());
    });
    const size_t count = rows.size();
    py::array_t<long> index(count);
    py::array_t<bool> converged(count), singular(count);
    py::array_t<double> time(count), max_abs_u(count);
    py::list status, message;
    std::vector<py::array_t<double>> values;
    for (size_t a = 0; a < options.axes.size(); ++a) values.emplace_back(count);
    for (size_t i = 0; i < count; ++i) {
      const SweepRow& r = rows[i];
      index.mutable_at(i) = r.index;
      for (size_t a = 0; a < values.size(); ++a) values[a].mutable_at(i) = r.values[a];
      status.append(r.status ? to_string(*r.status) : "error");
      converged.mutable_at(i) = r.converged;
      time.mutable_at(i) = r.time_to_converge >= 0 ? r.time_to_converge : std::nan("");
      max_abs_u.mutable_at(i) = r.max_abs_u;
      singular.mutable_at(i) = r.singular;
      message.append(r.message);
    }
    py::dict d;
    d["index"] = index;
    for (size_t a = 0; a < values.size(); ++a) d[py::str(options.axes[a].name)] = values[a];
    d["status"] = py::module_::import("numpy").attr("array")(status);
    d["converged"] = converged;
    d["time_to_converge"] = time;
    d["max_abs_u"] = max_abs_u;
    d["singular"] = singular;
    d["message"] = py::module_::import("numpy").attr("array")(message, "object");
    return d;
  });
}

py::object render(const std::string& path, const std::string& out, std::optional<double> duration,
                  double start, int fps, std::pair<int, int> size, const py::object& set,
                  const std::optional<std::string>& snapshot, std::optional<double> snapshot_time,
                  const std::string& scene, double trail, int speed,
                  const std::optional<std::string>& compare, const py::object& compare_set,
                  const std::string& plots, const std::string& style, int stick_instants,
                  double stick_every, const py::object& law, bool progress) {
  const Renames names{{"overrides", "set"}, {"video", "out"}, {"from", "start"}};
  return translated(names, [&] {
    std::vector<std::string> overrides = overrides_of(set);
    add_duration(overrides, duration);
    const Scenario scenario = load_scenario(path, overrides);
    // the run on the right: another file and/or this one with other overrides
    std::optional<Scenario> right;
    if (compare || !compare_set.is_none()) {
      std::vector<std::string> more = overrides;
      for (const std::string& o : overrides_of(compare_set)) more.push_back(o);
      right.emplace(load_scenario(compare.value_or(path), more));
    }
    RecordSettings s;
    s.video = out;
    s.snapshot = snapshot.value_or("");
    s.duration = scenario.settings().duration;
    s.from = start;
    s.fps = fps;
    s.trail = trail;
    s.speed = speed;
    s.render.scene = parse_scene_style(scene);
    std::tie(s.render.width, s.render.height) = size;
    if (snapshot_time) s.snapshot_time = *snapshot_time;
    s.plots = plots;
    s.style = style;
    s.stick_instants = stick_instants;
    s.stick_every = stick_every;
    s.validate();
    s.validate_picture(scenario.model.get());
    SignalWatch watch;
    Controller controller = controller_for(scenario, law, progress, watch);
    std::optional<Controller> right_controller;
    if (right) right_controller.emplace(controller_for(*right, py::none(), progress, watch));
    std::vector<RecordedRun> runs{{&scenario, &controller, right ? controller.title() : ""}};
    if (right) runs.push_back({&*right, &*right_controller, right_controller->title()});
    const Progress report = progress_to_stderr("render", progress);
    std::vector<RunResult> others;
    const RecordResult r = without_gil(
        watch, [&] { return record_side_by_side(runs, s, report, watch.interrupt(), &others); });
    nlohmann::json j = record_summary_json(scenario, r, s);
    if (right) j["compare"] = summary_json(*right, others.at(0));
    py::object summary = python_of(j);
    raise_unless_ok(r.status, r.message, summary);
    return summary;
  });
}

py::object stick(const std::string& path, const std::string& out, std::optional<double> duration,
                 int instants, std::pair<int, int> size, const py::object& set,
                 const py::object& law, bool progress) {
  const Renames names{{"overrides", "set"}, {"path", "out"}};
  return translated(names, [&] {
    std::vector<std::string> overrides = overrides_of(set);
    add_duration(overrides, duration);
    const Scenario scenario = load_scenario(path, overrides);
    StickSettings s;
    s.path = out;
    s.duration = scenario.settings().duration;
    s.instants = instants;
    std::tie(s.render.width, s.render.height) = size;
    s.validate();
    s.render.validate(scenario.model.get());
    SignalWatch watch;
    Controller controller = controller_for(scenario, law, progress, watch);
    const Progress report = progress_to_stderr("stick", progress);
    const StickResult r = without_gil(
        watch, [&] { return draw_stick(scenario, controller, s, report, watch.interrupt()); });
    const nlohmann::json j = stick_summary_json(scenario, r, s);
    py::object summary = python_of(j);
    raise_unless_ok(r.status, r.message, summary);
    return summary;
  });
}

// A scenario stepped by mj_step in a loop of its own, with its controller as a program's loop
// has it (plugins/embed/include/gymsim/embed.h): the Python class gymsim.Sim.
class Sim {
 public:
  Sim(const std::string& path, const py::object& set) : Sim(path, overrides_of(set)) {}
  // the scenario's own model, its model.* parameters applied, as `run` steps it
  Sim(const std::string& path, const std::vector<std::string>& overrides)
      : model_(copy_model(load_scenario(path, overrides).model.get())),
        data_(make_data(model_.get())),
        controller_(EmbeddedController::from_scenario(path, model_.get(), overrides)) {
    controller_.set_initial_state(model_.get(), data_.get());
  }

  void step(long n) {
    if (n < 0) throw py::value_error(fmt::format("step: n = {} must be >= 0", n));
    SignalWatch watch;
    const Interrupt interrupt = watch.interrupt();
    without_gil(watch, [&] {
      const int bad = data_->warning[mjWARN_BADQACC].number;
      for (long i = 0; i < n; ++i) {
        interrupt();
        controller_.control(model_.get(), data_.get());
        mj_step(model_.get(), data_.get());
        if (data_->warning[mjWARN_BADQACC].number != bad)
          throw std::runtime_error(
              fmt::format("the motion diverged at t = {:g} s (MuJoCo reset "
                          "the data)",
                          data_->time));
      }
    });
  }

  double t() const { return data_->time; }
  py::array_t<double> qpos() const { return py::array_t<double>(model_->nq, data_->qpos); }
  py::array_t<double> qvel() const { return py::array_t<double>(model_->nv, data_->qvel); }
  py::array_t<double> ctrl() const { return py::array_t<double>(model_->nu, data_->ctrl); }
  double timestep() const { return model_->opt.timestep; }
  const EmbeddedController& controller() const { return controller_; }

 private:
  ModelPtr model_;
  DataPtr data_;
  EmbeddedController controller_;
};

}  // namespace

// gymsim.Sim's binding (after the module's functions)
void bind_sim(py::module_& m);

PYBIND11_MODULE(_gymsim, m) {
  m.doc() = "gymsim: simulation and control of underactuated link chains on MuJoCo 2.2";
  m.attr("__version__") = GYMSIM_VERSION;
  install_mujoco_handlers();
  // a run that did not end ok (gymsim run's exit status 3), by how it ended
  const py::object base = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "gymsim.RunError",
      "A run that did not end ok; .result holds what it produced (gymsim run's exit status 3).",
      PyExc_RuntimeError, nullptr));
  m.attr("RunError") = base;
  const auto kind = [&](const char* name, const char* doc) {
    m.attr(name) = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
        (std::string("gymsim.") + name).c_str(), doc, base.ptr(), nullptr));
  };
  kind("Diverged", "The state became non-finite or too large.");
  kind("Stopped", "The control law stopped the run (a singular point, say).");
  kind("Escaped", "step_norm stayed at or above run.escape_norm.");

  const Docs docs;
  m.def("run", &run, docs.run().c_str(), py::arg("scenario"), py::arg("duration") = py::none(),
        py::arg("set") = py::none(), py::arg("controller") = py::none(),
        py::arg("progress") = false);
  m.def("design", &design, docs.design().c_str(), py::arg("scenario"), py::arg("set") = py::none(),
        py::arg("progress") = false);
  m.def("shoot", &shoot, docs.shoot().c_str(), py::arg("model"), py::arg("qd1"),
        py::arg("guess") = py::none(), py::arg("tol") = 1e-6);
  const LinearizeOptions lin;
  m.def("linearize", &linearize, docs.linearize().c_str(), py::arg("model"), py::arg("state"),
        py::arg("tau") = py::none(), py::arg("threads") = lin.threads, py::arg("full") = lin.full,
        py::arg("input_step") = lin.input_step, py::arg("variational") = false);
  const LyapunovOptions lya;
  m.def("lyapunov", &lyapunov, docs.lyapunov().c_str(), py::arg("model"), py::arg("state"),
        py::arg("duration") = lya.duration, py::arg("transient") = lya.transient,
        py::arg("history_every") = lya.history_every);
  const ChainSpec chain;
  m.def("genmodel", &genmodel, docs.genmodel().c_str(), py::arg("links"),
        py::arg("convention") = std::string(to_string(chain.convention)),
        py::arg("path") = py::none(), py::arg("name") = py::none(),
        py::arg("gravity") = chain.gravity, py::arg("source") = chain.source);
  m.def("sweep", &sweep, docs.sweep().c_str(), py::arg("scenario"), py::arg("vary"),
        py::arg("samples") = py::none(), py::arg("seed") = 0UL, py::arg("threads") = 0,
        py::arg("duration") = py::none(), py::arg("set") = py::none(), py::arg("progress") = false);
  const RecordSettings rec;
  m.def("render", &render, docs.render().c_str(), py::arg("scenario"), py::arg("out"),
        py::arg("duration") = py::none(), py::arg("start") = rec.from, py::arg("fps") = rec.fps,
        py::arg("size") = std::make_pair(rec.render.width, rec.render.height),
        py::arg("set") = py::none(), py::arg("snapshot") = py::none(),
        py::arg("snapshot_time") = py::none(),
        py::arg("scene") = std::string(to_string(rec.render.scene)), py::arg("trail") = rec.trail,
        py::arg("speed") = rec.speed, py::arg("compare") = py::none(),
        py::arg("compare_set") = py::none(), py::arg("plots") = rec.plots,
        py::arg("style") = rec.style, py::arg("stick_instants") = rec.stick_instants,
        py::arg("stick_every") = rec.stick_every, py::arg("controller") = py::none(),
        py::arg("progress") = false);
  const StickSettings st;
  m.def("stick", &stick, docs.stick().c_str(), py::arg("scenario"), py::arg("out"),
        py::arg("duration") = py::none(), py::arg("instants") = st.instants,
        py::arg("size") = std::make_pair(st.render.width, st.render.height),
        py::arg("set") = py::none(), py::arg("controller") = py::none(),
        py::arg("progress") = false);
  m.def("max_threads", &max_threads, "The most worker threads a job may ask for.");
  m.attr("_source_models_dir") = GYMSIM_MODELS_DIR;
  bind_sim(m);
}

void bind_sim(py::module_& m) {
  py::class_<Sim>(m, "Sim", "A scenario stepped with its controller in a loop of its own.")
      .def(py::init([](const std::string& path, const py::object& set) {
             return translated({{"overrides", "set"}},
                               [&] { return std::make_unique<Sim>(path, set); });
           }),
           py::arg("scenario"), py::arg("set") = py::none())
      .def(
          "step", [](Sim& s, long n) { translated({}, [&] { s.step(n); }); }, py::arg("n") = 1,
          "Takes n steps of the model's timestep (each: the controller's input, then mj_step).")
      .def_property_readonly("t", &Sim::t, "The time [s].")
      .def_property_readonly("qpos", &Sim::qpos,
                             "Joint angles [rad] (a copy), as MuJoCo has them: the section "
                             "joint not wrapped.")
      .def_property_readonly("qvel", &Sim::qvel, "Joint velocities [rad/s] (a copy).")
      .def_property_readonly("ctrl", &Sim::ctrl, "The actuators' controls of the last step.")
      .def_property_readonly("timestep", &Sim::timestep, "The model's timestep [s].")
      .def_property_readonly(
          "converged", [](const Sim& s) { return s.controller().converged(); },
          "As run's summary says converged, for the steps taken so far.")
      .def_property_readonly(
          "step_norm", [](const Sim& s) { return s.controller().step_norm(); },
          "|x(k) - x(k-1)| at the last section crossing (NaN before the second).")
      .def_property_readonly(
          "sections", [](const Sim& s) { return s.controller().sections(); },
          "Section crossings so far.")
      .def(
          "summary",
          [](const Sim& s) {
            return python_of(nlohmann::json::parse(s.controller().summary_json()));
          },
          "summary.json's dict, as run returns it, for the steps taken so far.");
}

}  // namespace gymsim::python
