#include "python/laws.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/numpy.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "python/support.h"

namespace gymsim::python {
namespace {

// the torques a law answered, checked: nu finite numbers; `where` says at which call
Eigen::VectorXd torques_of(const py::handle& answer, int nu, const std::string& where) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  Array a = Array::ensure(answer);
  if (!a) PyErr_Clear();
  if (!a || a.ndim() > 1 || a.size() != nu) {
    std::string had = py::repr(answer).cast<std::string>();
    if (a) {
      std::vector<std::string> shape;
      for (py::ssize_t i = 0; i < a.ndim(); ++i) shape.push_back(std::to_string(a.shape(i)));
      had = a.ndim() == 1 ? fmt::format("{} values", a.size())
                          : fmt::format("of shape ({})", fmt::join(shape, ", "));
    }
    throw py::value_error(fmt::format(
        "the controller's answer at {} is {}: expected {} joint torques (u2..u{}), shape ({},)",
        where, had, nu, nu + 1, nu));
  }
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(a.data(), nu);
  if (!u.allFinite()) {
    throw py::value_error(fmt::format("the controller's answer at {} is not finite: {}", where,
                                      py::repr(answer).cast<std::string>()));
  }
  return u;
}

class PythonStepLaw final : public StepLaw {
 public:
  PythonStepLaw(py::object law, int nu) : law_(std::move(law)), nu_(nu) {}
  ~PythonStepLaw() override {
    py::gil_scoped_acquire gil;
    law_ = py::object();
  }

  void at_step(const StepState& s, StepCommand& out) override {
    py::gil_scoped_acquire gil;
    const py::object answer =
        law_(s.t, array_of(Eigen::VectorXd(s.qpos)), array_of(Eigen::VectorXd(s.qvel)));
    out.u = torques_of(answer, nu_, fmt::format("step {} (t = {:g} s)", step_++, s.t));
  }

 private:
  py::object law_;
  int nu_;
  long step_ = 0;
};

class PythonSectionLaw final : public SectionLaw {
 public:
  PythonSectionLaw(py::object law, int nu) : law_(std::move(law)), nu_(nu) {}
  ~PythonSectionLaw() override {
    py::gil_scoped_acquire gil;
    law_ = py::object();
  }

  Pulse at_section(long k, const Crossing& x) override {
    py::gil_scoped_acquire gil;
    const py::object answer = law_.attr("section")(k, x.t, array_of(x.qpos), array_of(x.qvel));
    Pulse p;
    p.u = Eigen::VectorXd::Zero(nu_);
    if (answer.is_none()) return p;
    const std::string where = fmt::format("section crossing {} (t = {:g} s)", k, x.t);
    if (!py::isinstance<py::tuple>(answer) || py::len(answer) != 2) {
      throw py::value_error(
          fmt::format("the controller's answer at {} is {}: expected (torques, duration) or None",
                      where, py::repr(answer).cast<std::string>()));
    }
    const py::tuple pair = answer.cast<py::tuple>();
    p.u = torques_of(pair[0], nu_, where);
    p.duration = py::float_(pair[1]).cast<double>();
    if (!(p.duration > 0)) {
      throw py::value_error(
          fmt::format("the controller's pulse at {} lasts {} s: expected a duration > 0 (inf: "
                      "until the next crossing; None instead of a pulse for no input)",
                      where, p.duration));
    }
    p.active = true;  // the law answered with a pulse
    return p;
  }

 private:
  py::object law_;
  int nu_;
};

}  // namespace

Controller python_controller(const py::object& law, int nu) {
  if (py::hasattr(law, "section"))
    return Controller("python", "Python law", std::make_unique<PythonSectionLaw>(law, nu));
  if (!PyCallable_Check(law.ptr())) {
    throw py::type_error(
        "controller must be a callable law(t, qpos, qvel) or an object with a method "
        "section(k, t, qpos, qvel)");
  }
  return Controller("python", "Python law", std::make_unique<PythonStepLaw>(law, nu));
}

}  // namespace gymsim::python
