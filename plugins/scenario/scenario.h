// A scenario: an MJCF file that <include>s a robot, adds the keyframe named `initial` (the
// initial state) and <custom> parameters (<numeric>/<text> entries named as in
// scenario/parameter_table.h). An override "name=value" replaces any of them.
//
// The model.<body>.* parameters (scenario/model_parameters.h) change the model itself: `model`
// is the model as loaded with them set (a fresh copy whenever they change), and `chain` is
// inspected on it.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "plugins/base/parameters.h"
#include "plugins/mujoco/chain.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/scenario/parameter_table.h"
#include "plugins/sim/closed_loop.h"
#include "plugins/sim/simulator.h"

namespace gymsim {

struct Scenario {
  std::string path;
  std::string name;  // the file's stem
  ModelPtr model;    // the model run: as loaded, with the model.* values of `params`
  ChainInfo chain;
  Parameters params{parameter_table()};   // custom entries, then overrides; checked
  std::shared_ptr<const mjModel> loaded;  // the model as its file has it
  std::map<std::string, std::vector<double>> model_values;  // the model.* values `model` has
  // what loading chose that a user should know (the keyframe taken as the start, other
  // programs' <custom> entries ignored): each run's notes begin with them
  std::vector<std::string> notes;

  Eigen::VectorXd initial_qpos() const;
  Eigen::VectorXd initial_qvel() const;
  const std::string& controller() const;  // `controller`: none or a controller's name
  Section section() const;                // section.*, checked against the model
  ClosedLoopSettings settings() const;    // run.*
  RunSpec run_spec() const;               // the model, section, initial state and run.*
  // an independent copy (its own mjModel), for a run with other overrides
  Scenario copy() const;
};

// Loads, checks the robot, reads the start from the keyframe `initial` (or the model's only
// keyframe, whatever its name; with several and none named `initial`, a one-line error; without
// any, the reference pose at rest) and the custom parameters (entries that are not gymsim's,
// ParameterTable::is_own, are ignored with a note), then
// applies `overrides` ("name=value" each). Throws std::runtime_error or
// std::invalid_argument with a one-line message.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

// Applies "name=value" overrides to a loaded scenario (as load_scenario does); a malformed
// one is a FieldError of the field "overrides".
void apply_overrides(Scenario& scenario, const std::vector<std::string>& overrides);

// The scenario for a program's own model of its robot (same joints and actuators: else
// std::invalid_argument): a copy of `model` is what the scenario's runs and controller use from
// then on, its parameters checked against it again.
void adopt_model(Scenario& scenario, const mjModel* model);

// Loads a bare robot file (no parameters needed) and checks it is a chain.
Scenario load_robot(const std::string& path);

}  // namespace gymsim
