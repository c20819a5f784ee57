// A controller: the control law that closes a run's loop (sim/control_law.h), the observer
// that keeps its statistics and writes them into the run's result, and the signals it shows.
//
// Each controller is a folder of control/ (control/<name>/) whose module says
// what it is (ControllerModule: its name, its parameters, the signals it shows, how it is
// made), plus one line in control/registry.cc. Nothing else knows which controllers there
// are: the scenario loader checks the parameters the modules list, the command line and
// Python take them by name, the pictures plot whatever signals a controller shows, and the
// summary holds the keys its observer writes.
//
// A Controller is used for one run: its law's state (a compensator's, say) moves on.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "plugins/base/parameters.h"
#include "plugins/base/progress.h"
#include "plugins/mujoco/chain.h"
#include "plugins/sim/closed_loop.h"
#include "plugins/sim/control_law.h"
#include "plugins/sim/simulator.h"

namespace gymsim {

// A number a controller shows while it runs, which a picture can plot over time (render's
// insets); the law's value after each of its outputs.
struct SignalSpec {
  std::string name;         // as a list of plots names it ("distance")
  std::string title;        // over its plot ("distance to target")
  std::string short_title;  // over a small plot ("distance")
  std::string doc;          // one line for help texts
  bool log_axis = false;    // plotted as log10
};

struct ControllerSignal {
  SignalSpec spec;
  std::function<double()> value;  // after the law's last output (NaN: nothing to show)
};

class Controller {
 public:
  using Law = std::variant<std::unique_ptr<SectionLaw>, std::unique_ptr<StepLaw>>;

  // free motion: no law, zero input
  Controller() = default;
  // `name` as the summary's "controller" gives it, `title` as a picture does;
  // `summary` (may be null) sees the loop before any other observer
  Controller(std::string name, std::string title, Law law,
             std::unique_ptr<RunObserver> summary = nullptr,
             std::vector<ControllerSignal> signals = {});

  const std::string& name() const { return name_; }
  const std::string& title() const { return title_; }
  // the law as the closed loop takes it (std::monostate: free motion)
  ControlLaw law() const;
  bool has_law() const { return law_.has_value(); }
  bool acts_at_sections() const;  // a section law: it acts at crossings only
  RunObserver* summary() const { return summary_.get(); }
  const std::vector<ControllerSignal>& signals() const { return signals_; }

 private:
  std::string name_ = "none", title_ = "free motion";
  std::optional<Law> law_;
  std::unique_ptr<RunObserver> summary_;
  std::vector<ControllerSignal> signals_;
};

// What a controller is made for: the run's plant, section and start, and its parameters.
struct ControllerSetup {
  const mjModel* model;  // the plant, as the run steps it
  const ChainInfo& chain;
  const Section& section;
  Eigen::VectorXd qpos0, qvel0;  // the run's start
  std::string path;              // the scenario file: files its parameters name are relative to
                                 // its folder, as its includes are
  const Parameters& params;
  Notify notify;  // news from a long design (each candidate tried)
  // polled before every step the design simulates (its shooting, linearizations, trials) and
  // by the law's own redesigns in the run; it must stay callable while the controller runs.
  // Empty: never.
  Interrupt interrupt;
};

// What gymsim knows of a controller: one per folder of control/, registered in registry.cc.
struct ControllerModule {
  std::string name;   // the value of the `controller` parameter, the folder's name
  std::string title;  // what a picture calls it
  std::string doc;    // one line: the law and where it comes from
  std::vector<ParameterSpec> parameters;  // its own, each named `<name>.<field>`
  std::vector<SignalSpec> signals;        // what its controllers show
  // checks of its parameters that need the model (a pulse length against the timestep), made
  // whenever a scenario is loaded; throws FieldError naming the parameter. May be empty.
  std::function<void(const Parameters&, const mjModel*)> check;
  // designs the controller; throws FieldError naming a parameter, or another error with a
  // one-line reason (an unstable design, say)
  std::function<Controller(const ControllerSetup&)> make;
};

// The closed loop (run_closed_loop) with the controller's law, its summary observer first among
// the observers (so the others see in end() the result it completed), then `others`. The
// result's controller_name is the controller's.
RunResult run_controller(const RunSpec& spec, Controller& controller, const Observers& others = {},
                         const Progress& progress = {});

}  // namespace gymsim
