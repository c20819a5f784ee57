#include "python/support.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <regex>

#include "plugins/base/field_error.h"

namespace gymsim::python {

py::array_t<double> array_of(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::array_t<double> array_of(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto out = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) out(i, j) = m(i, j);
  return a;
}

py::array_t<double> rows_of(const std::vector<double>& flat, size_t width) {
  const size_t rows = width ? flat.size() / width : 0;
  py::array_t<double> a({rows, width});
  std::copy(flat.begin(), flat.end(), a.mutable_data());
  return a;
}

py::object python_of(const nlohmann::json& j, const NumpyEntries& arrays) {
  py::object o = py::module_::import("json").attr("loads")(j.dump());
  if (arrays.empty()) return o;
  const py::module_ np = py::module_::import("numpy");
  py::dict d = o.cast<py::dict>();
  for (const auto& [key, kind] : arrays) {
    if (!d.contains(key.c_str())) continue;
    py::object a = np.attr("ascontiguousarray")(d[key.c_str()], "float64");
    // [[re, im], ...] (n x 2 doubles) read as n complex numbers
    if (kind == Numpy::complex) a = a.attr("view")("complex128").attr("reshape")(-1);
    d[key.c_str()] = a;
  }
  return std::move(d);
}

Eigen::VectorXd vector_of(const py::handle& values, const char* what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() > 1) {
    PyErr_Clear();
    throw py::value_error(fmt::format("{} must be a sequence of numbers", what));
  }
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.size());
}

namespace {

// a number as Python's repr writes it: the shortest text that reads back as the same double
std::string number_text(const py::handle& value) { return py::repr(value).cast<std::string>(); }

std::string override_value(const std::string& name, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "1" : "0";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value))
    return number_text(py::float_(py::reinterpret_borrow<py::object>(value)));
  std::string text;
  try {
    for (const py::handle item : value) {
      text += (text.empty() ? "" : ",") +
              number_text(py::float_(py::reinterpret_borrow<py::object>(item)));
    }
  } catch (const py::error_already_set&) {
    throw py::value_error(
        fmt::format("set['{}']: a {} ({}): expected a number, a bool, a string or a sequence "
                    "of numbers",
                    name, py::type::of(value).attr("__name__").cast<std::string>(),
                    py::repr(value).cast<std::string>()));
  }
  return text;
}

}  // namespace

std::vector<std::string> overrides_of(const py::object& set) {
  std::vector<std::string> out;
  if (set.is_none()) return out;
  if (!py::isinstance<py::dict>(set)) throw py::type_error("set must be a dict {name: value}");
  for (const auto& [key, value] : set.cast<py::dict>()) {
    const std::string name = py::str(key);
    out.push_back(name + "=" + override_value(name, value));
  }
  return out;
}

void add_duration(std::vector<std::string>& overrides, const std::optional<double>& duration) {
  if (duration) overrides.push_back(fmt::format("run.duration={}", *duration));
}

py::dict trajectory_of(const RunRecord& r, bool commanded) {
  py::dict d;
  d["t"] = py::array_t<double>(r.t().size(), r.t().data());
  d["qpos"] = rows_of(r.qpos(), static_cast<size_t>(r.n()));
  d["qvel"] = rows_of(r.qvel(), static_cast<size_t>(r.n()));
  d["u"] = rows_of(r.u(), static_cast<size_t>(r.nu()));
  d["revolutions"] = py::array_t<long>(r.revolutions().size(), r.revolutions().data());
  if (commanded) d["u_cmd"] = rows_of(r.u_commanded(), static_cast<size_t>(r.nu()));
  return d;
}

py::dict sections_of(const RunRecord& r) {
  const std::vector<SectionRecord>& s = r.sections();
  const size_t k = s.size(), n = static_cast<size_t>(r.n()), nu = static_cast<size_t>(r.nu());
  py::array_t<long> index(k);
  py::array_t<double> t(k), step_norm(k), qpos({k, n}), qvel({k, n}), u({k, nu});
  py::array_t<bool> active(k), saturated(k);
  std::vector<py::array_t<double>> logs;
  for (size_t j = 0; j < r.section_log_names().size(); ++j) logs.emplace_back(k);
  for (size_t i = 0; i < k; ++i) {
    index.mutable_at(i) = s[i].k;
    t.mutable_at(i) = s[i].t;
    step_norm.mutable_at(i) = s[i].step_norm;
    active.mutable_at(i) = s[i].active;
    saturated.mutable_at(i) = s[i].saturated;
    for (size_t j = 0; j < n; ++j) {
      qpos.mutable_at(i, j) = s[i].qpos[static_cast<Eigen::Index>(j)];
      qvel.mutable_at(i, j) = s[i].qvel[static_cast<Eigen::Index>(j)];
    }
    for (size_t j = 0; j < nu; ++j) u.mutable_at(i, j) = s[i].u[static_cast<Eigen::Index>(j)];
    for (size_t j = 0; j < logs.size(); ++j) {
      const double v = s[i].log[static_cast<Eigen::Index>(j)];
      logs[j].mutable_at(i) = std::isfinite(v) ? v : std::nan("");
    }
  }
  py::dict d;
  d["k"] = index;
  d["t"] = t;
  d["qpos"] = qpos;
  d["qvel"] = qvel;
  d["u"] = u;
  d["step_norm"] = step_norm;
  d["active"] = active;
  d["saturated"] = saturated;
  for (size_t j = 0; j < logs.size(); ++j) d[py::str(r.section_log_names()[j])] = logs[j];
  return d;
}

std::string with_arguments(const std::string& message, const Renames& renames) {
  return with_field_names(message, [&](const std::string& field) -> std::optional<std::string> {
    const auto named = renames.find(field);
    if (named == renames.end()) return std::nullopt;
    return named->second;
  });
}

void raise_python(const std::exception& error, const Renames& renames) {
  const std::string message = with_arguments(error.what(), renames);
  PyObject* type = PyExc_RuntimeError;
  if (dynamic_cast<const std::invalid_argument*>(&error)) type = PyExc_ValueError;
  if (const auto* f = dynamic_cast<const FileError*>(&error)) {
    switch (f->error_code()) {
      case ENOENT:
        type = PyExc_FileNotFoundError;
        break;
      case EACCES:
      case EPERM:
        type = PyExc_PermissionError;
        break;
      case EISDIR:
        type = PyExc_IsADirectoryError;
        break;
      default:
        type = PyExc_OSError;
    }
  }
  PyErr_SetString(type, message.c_str());
  throw py::error_already_set();
}

SignalWatch::SignalWatch() : caller_(std::this_thread::get_id()), last_(Clock::now()) {}

Interrupt SignalWatch::interrupt() {
  return [this] { poll(); };
}

void SignalWatch::poll() {
  if (stop_.load(std::memory_order_relaxed)) throw Interrupted();
  if (std::this_thread::get_id() != caller_) return;
  const Clock::time_point now = Clock::now();  // ~20 ns, against a step's microseconds
  if (now - last_ < std::chrono::milliseconds(20)) return;
  last_ = now;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return;
  raised_.emplace();  // takes the handler's exception (KeyboardInterrupt)
  stop_ = true;
  throw Interrupted();
}

void SignalWatch::rethrow() {
  if (!raised_) PyErr_SetNone(PyExc_KeyboardInterrupt);
  if (!raised_) throw py::error_already_set();
  py::error_already_set e = std::move(*raised_);
  raised_.reset();
  throw e;
}

Progress progress_to_stderr(const char* what, bool on) {
  if (!on) return {};
  return [what](double t, double duration, long sections) {
    py::gil_scoped_acquire gil;
    py::module_::import("sys").attr("stderr").attr("write")(
        progress_text(what, t, duration, sections) + "\n");
  };
}

Notify notes_to_stderr(bool on) {
  if (!on) return {};
  return [](const std::string& line) {
    py::gil_scoped_acquire gil;
    py::module_::import("sys").attr("stderr").attr("write")(line + "\n");
  };
}

}  // namespace gymsim::python
