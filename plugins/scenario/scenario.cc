#include "plugins/scenario/scenario.h"

#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "plugins/base/field_error.h"
#include "plugins/control/registry.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/mujoco/urdf.h"
#include "plugins/scenario/model_parameters.h"

namespace gymsim {
namespace {

std::string model_name(const mjModel* m, const int* adr, int i) {
  return std::string(m->names + adr[i]);
}

// the start: the keyframe `initial`, else the only keyframe there is (with a note), else the
// reference pose at rest
void read_keyframe(const mjModel* m, Parameters& p, std::vector<std::string>& notes,
                   const std::string& path) {
  std::vector<double> qpos(m->qpos0, m->qpos0 + m->nq), qvel(m->nv, 0.0);
  int key = mj_name2id(m, mjOBJ_KEY, "initial");
  if (key < 0 && m->nkey > 1) {
    throw std::invalid_argument(fmt::format(
        "{} has {} keyframes and none named `initial`: name the one to start from `initial`", path,
        m->nkey));
  }
  if (key < 0 && m->nkey == 1) {
    key = 0;
    const std::string name = model_name(m, m->name_keyadr, 0);
    notes.push_back(fmt::format("the start is the model's only keyframe{}",
                                name.empty() ? " (unnamed)" : " '" + name + "'"));
  }
  if (key >= 0) {
    qpos.assign(m->key_qpos + key * m->nq, m->key_qpos + (key + 1) * m->nq);
    qvel.assign(m->key_qvel + key * m->nv, m->key_qvel + (key + 1) * m->nv);
  }
  p.set_vector("initial.qpos", qpos);
  p.set_vector("initial.qvel", qvel);
}

void read_custom(const mjModel* m, Parameters& p, const std::string& path,
                 std::vector<std::string>& notes) {
  std::vector<std::string> foreign;
  const auto ours = [&](const std::string& name) {
    if (parameter_table().is_own(name)) return true;
    foreign.push_back(name);
    return false;
  };
  try {
    for (int i = 0; i < m->nnumeric; ++i) {
      const std::string name = model_name(m, m->name_numericadr, i);
      if (!ours(name)) continue;
      const mjtNum* data = m->numeric_data + m->numeric_adr[i];
      p.set_vector(name, std::vector<double>(data, data + m->numeric_size[i]));
    }
    for (int i = 0; i < m->ntext; ++i) {
      const std::string name = model_name(m, m->name_textadr, i);
      if (!ours(name)) continue;
      p.set(name, std::string(m->text_data + m->text_adr[i]));
    }
    if (!foreign.empty()) {
      notes.push_back(
          fmt::format("ignored <custom> entries that are not gymsim parameters "
                      "(another program's settings): {}",
                      fmt::join(foreign, ", ")));
    }
  } catch (const FieldError& e) {
    const bool colon = e.message().rfind(':', 0) == 0;
    throw FieldError(e.field(), "(in " + path + ")" + (colon ? "" : " ") + e.message());
  }
}

ChainInfo chain_of(const mjModel* m, const std::string& what) {
  try {
    return inspect_chain(m);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
}

// the model as loaded with the model.* values of the parameters, when they changed
void apply_model_parameters(Scenario& s) {
  std::map<std::string, std::vector<double>> values = s.params.pattern_values();
  if (values == s.model_values) return;
  ModelPtr m = model_with_parameters(s.loaded.get(), s.params);
  std::vector<std::string> set;
  for (const auto& [name, v] : values) set.push_back(fmt::format("{}={}", name, fmt::join(v, ",")));
  s.chain = chain_of(m.get(), fmt::format("{} with {}", s.path, fmt::join(set, ", ")));
  s.model = std::move(m);
  s.model_values = std::move(values);
}

// the parameters that depend on the model, checked against it
void check_against_model(const Scenario& s) {
  s.section();  // validates the section parameters against the model
  // the controllers' checks that need the model (a pulse length against its timestep)
  for (const ControllerModule* c : controller_modules()) {
    if (c->check) c->check(s.params, s.model.get());
  }
}

}  // namespace

Eigen::VectorXd Scenario::initial_qpos() const {
  const auto& v = params.vector("initial.qpos");
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Eigen::VectorXd Scenario::initial_qvel() const {
  const auto& v = params.vector("initial.qvel");
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

const std::string& Scenario::controller() const { return params.text("controller"); }

Section Scenario::section() const { return read_section(params, chain.top_angle, chain.n); }

ClosedLoopSettings Scenario::settings() const { return read_closed_loop(params); }

RunSpec Scenario::run_spec() const {
  return {model.get(), section(), initial_qpos(), initial_qvel(), settings(), {}};
}

Scenario load_robot(const std::string& path) {
  Scenario s;
  s.path = path;
  s.name = std::filesystem::path(path).stem().string();
  if (is_urdf(path)) {
    const UrdfMjcf urdf = urdf_to_mjcf(path);
    s.model = load_model_from_string(urdf.xml, path);
    const mjOption& o = s.model->opt;
    s.notes.push_back(fmt::format(
        "a URDF: {}MuJoCo's default options (timestep {:g} s, {}); `gymsim convert {} -o "
        "FILE.xml` writes the MJCF that runs, to edit",
        urdf.motors_added.empty()
            ? ""
            : fmt::format("a motor of gear 1 on {} (a URDF has no actuators), ",
                          fmt::join(urdf.motors_added, ", ")),
        o.timestep,
        o.integrator == mjINT_RK4     ? "RK4"
        : o.integrator == mjINT_EULER ? "Euler"
                                      : "implicit",
        path));
  } else {
    s.model = load_model(path);
  }
  s.chain = chain_of(s.model.get(), path);
  s.loaded = std::shared_ptr<const mjModel>(copy_model(s.model.get()).release(), ModelDeleter{});
  register_model_parameters(s.model.get(), s.params);
  s.params.set_sizes(s.model->nq, s.model->nv, s.chain.n - 1);
  read_keyframe(s.model.get(), s.params, s.notes, path);
  return s;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  Scenario s = load_robot(path);
  read_custom(s.model.get(), s.params, path, s.notes);
  apply_overrides(s, overrides);
  return s;
}

void apply_overrides(Scenario& s, const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw FieldError("overrides", "expects name=value, got '" + o + "'");
    s.params.set(o.substr(0, eq), o.substr(eq + 1));
  }
  apply_model_parameters(s);  // first: the section's default comes from the chain
  check_against_model(s);
}

void adopt_model(Scenario& s, const mjModel* model) {
  const mjModel* own = s.model.get();
  if (model->nq != own->nq || model->nv != own->nv || model->nu != own->nu ||
      model->njnt != own->njnt)
    throw std::invalid_argument(fmt::format(
        "the model has {} joints, nq={} nv={} nu={}; the scenario {}'s robot {}, {} {} {}",
        model->njnt, model->nq, model->nv, model->nu, s.path, own->njnt, own->nq, own->nv,
        own->nu));
  if (!s.model_values.empty())
    s.notes.push_back("the scenario's model.* parameters are not applied to the program's model");
  s.chain = chain_of(model, "the program's model");
  s.model = copy_model(model);
  check_against_model(s);
}

Scenario Scenario::copy() const {
  Scenario s;
  s.path = path;
  s.name = name;
  s.model = copy_model(model.get());
  s.chain = chain;
  s.params = params;
  s.loaded = loaded;
  s.model_values = model_values;
  s.notes = notes;
  return s;
}

}  // namespace gymsim
