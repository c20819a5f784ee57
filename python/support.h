// What the Python module's functions share: numpy arrays from Eigen and from the library's
// records, scenario overrides from a dict, the library's errors as Python exceptions, the GIL
// released around C++ work that a KeyboardInterrupt can stop.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "plugins/base/progress.h"
#include "plugins/sim/closed_loop.h"
#include "plugins/sim/run_record.h"

namespace gymsim::python {

namespace py = pybind11;

// copies into numpy: a vector, a matrix (row-major in numpy), n values per row of a flat list
py::array_t<double> array_of(const Eigen::VectorXd& v);
py::array_t<double> array_of(const Eigen::MatrixXd& m);
py::array_t<double> rows_of(const std::vector<double>& flat, size_t width);

// A JSON value as the Python object json.loads would give, the one conversion of the library's
// results (which become JSON in the library, as the command line prints them); the entries of
// an object named in `arrays` become numpy arrays: of floats, or of complex numbers from a list
// of [re, im] pairs.
enum class Numpy { real, complex };
using NumpyEntries = std::map<std::string, Numpy>;
py::object python_of(const nlohmann::json& j, const NumpyEntries& arrays = {});

// the numbers of a Python sequence (or array) of floats; `what` names it in an error
Eigen::VectorXd vector_of(const py::handle& values, const char* what);

// scenario overrides "name=value" from a dict {name: value}; a value is a number, a bool,
// a string or a sequence of numbers (a vector parameter)
std::vector<std::string> overrides_of(const py::object& set);

// run.duration=D among the overrides, when given
void add_duration(std::vector<std::string>& overrides, const std::optional<double>& duration);

// a run's arrays as dicts, the keys as trajectory.csv's and sections.csv's columns (see
// python/gymsim/__init__.py)
py::dict trajectory_of(const RunRecord& record, bool commanded);
py::dict sections_of(const RunRecord& record);

// The library's messages name fields in backquotes; as Python exceptions they name the
// function's arguments instead: `renames` maps a field to its argument, any other field loses
// its quotes.
using Renames = std::map<std::string, std::string>;
std::string with_arguments(const std::string& message, const Renames& renames);

// Raises the library's exception `error` in Python: FieldError and invalid_argument as
// ValueError; FileError as FileNotFoundError, PermissionError, IsADirectoryError or OSError by
// its errno; anything else as RuntimeError.
[[noreturn]] void raise_python(const std::exception& error, const Renames& renames);

// Runs body(), the library's exceptions raised in Python (Python's own pass as they are).
template <class Body>
auto translated(const Renames& renames, Body body) {
  try {
    return body();
  } catch (const py::error_already_set&) {
    throw;
  } catch (const py::builtin_exception&) {
    throw;
  } catch (const std::exception& e) {
    raise_python(e, renames);
  }
}

// KeyboardInterrupt (or any exception a Python signal handler raises) during C++ work: a run, a
// design, a shooting, a linearization, a sweep. The interrupt() it gives the library runs
// Python's signal handlers, on the thread that made the watch, at most every 20 ms; once one
// raises, every thread's next poll throws Interrupted, and rethrow() raises the handler's
// exception in Python.
class SignalWatch {
 public:
  SignalWatch();
  Interrupt interrupt();
  // call with the GIL held, after the work threw Interrupted
  [[noreturn]] void rethrow();

 private:
  void poll();

  using Clock = std::chrono::steady_clock;
  std::thread::id caller_;
  Clock::time_point last_;
  std::atomic<bool> stop_{false};
  std::optional<py::error_already_set> raised_;
};

// Runs work() with the GIL released and `watch` able to stop it; an Interrupted becomes the
// Python exception that asked for it.
template <class Work>
auto without_gil(SignalWatch& watch, Work work) {
  try {
    py::gil_scoped_release release;
    return work();
  } catch (const Interrupted&) {
    watch.rethrow();
  }
}

// progress lines (the command line's, "run: t = ... s") to Python's sys.stderr, from any thread
Progress progress_to_stderr(const char* what, bool on);
Notify notes_to_stderr(bool on);

}  // namespace gymsim::python
