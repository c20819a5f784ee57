#include "plugins/scenario/model_parameters.h"

#include <fmt/format.h>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "plugins/base/field_error.h"
#include "plugins/mujoco/body_inertia.h"

namespace gymsim {
namespace {

std::string body_name(const mjModel* m, int b) {
  const char* name = mj_id2name(m, mjOBJ_BODY, b);
  return name ? name : "";
}

// the names of body `body`'s parameters, as the patterns of scenario/parameter_table.cc form them
std::string name_of(const std::string& body, const char* field) {
  return "model." + body + "." + field;
}

std::vector<double> values(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

Eigen::Vector3d vector3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

// what MuJoCo 2.2's compiler requires of a moving body's mass and principal moments
void check(const std::string& body, const BodyInertia& v) {
  if (!(v.mass >= mjMINVAL)) {
    throw FieldError(name_of(body, "mass"),
                     fmt::format("= {:g} must be positive (MuJoCo needs a moving body's mass to be "
                                 "at least mjMINVAL = {:g} kg)",
                                 v.mass, mjMINVAL));
  }
  const std::string inertia = name_of(body, "inertia");
  for (int k = 0; k < 3; ++k) {
    if (v.inertia[k] >= mjMINVAL) continue;
    throw FieldError(fmt::format("{}.{}", inertia, k),
                     fmt::format("= {:g} must be positive (MuJoCo needs a moving body's principal "
                                 "moments to be at least mjMINVAL = {:g} kg m^2)",
                                 v.inertia[k], mjMINVAL));
  }
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    if (v.inertia[i] + v.inertia[j] >= v.inertia[k]) continue;
    throw FieldError(
        inertia, fmt::format("= ({:g}, {:g}, {:g}) breaks the triangle inequality of principal "
                             "moments: I{} + I{} = {:g} < I{} = {:g}",
                             v.inertia[0], v.inertia[1], v.inertia[2], std::min(i, j) + 1,
                             std::max(i, j) + 1, v.inertia[i] + v.inertia[j], k + 1, v.inertia[k]));
  }
}

}  // namespace

void register_model_parameters(const mjModel* m, Parameters& p) {
  std::vector<std::string> bodies;
  std::map<std::string, std::vector<double>> defaults;
  for (int b = 1; b < m->nbody; ++b) {
    const std::string name = body_name(m, b);
    if (name.empty()) continue;  // an unnamed body cannot be named
    bodies.push_back(name);
    const BodyInertia v = body_inertia(m, b);
    defaults[name_of(name, "mass")] = {v.mass};
    defaults[name_of(name, "com")] = values(v.com);
    defaults[name_of(name, "inertia")] = values(v.inertia);
  }
  p.set_bodies(body_name(m, 0), bodies, std::move(defaults));
}

ModelPtr model_with_parameters(const mjModel* loaded, const Parameters& p) {
  ModelPtr m = copy_model(loaded);
  std::map<int, BodyInertia> changed;
  for (int b = 1; b < m->nbody; ++b) {
    const std::string name = body_name(m.get(), b);
    if (name.empty()) continue;
    const std::string mass = name_of(name, "mass"), com = name_of(name, "com"),
                      inertia = name_of(name, "inertia");
    if (!p.is_set(mass) && !p.is_set(com) && !p.is_set(inertia)) continue;
    BodyInertia v;
    v.mass = p.number(mass);
    v.com = vector3(p.vector(com));
    v.inertia = vector3(p.vector(inertia));
    check(name, v);
    changed[b] = v;
  }
  set_body_inertias(m.get(), changed);
  return m;
}

}  // namespace gymsim
