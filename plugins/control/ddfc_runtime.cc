#include "plugins/control/ddfc_runtime.h"

#include <fmt/format.h>

#include <limits>
#include <stdexcept>

namespace gymsim {

DdfcSectionLaw::DdfcSectionLaw(const DdfcDesign& design)
    : law_(design.compensator, design.projection, design.settings.epsilon, design.settings.u_max),
      coords_(design.lin.coords),
      tau_(design.settings.tau),
      log_size_(design.projection.rows() + 1),
      lower_(design.u_lower),
      upper_(design.u_upper),
      state_(law_.initial_state()) {}

std::vector<std::string> DdfcSectionLaw::log_names() const {
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i + 1 < log_size_; ++i) names.push_back(fmt::format("y{}", i + 1));
  names.push_back("difference");
  return names;
}

Pulse DdfcSectionLaw::at_section(long, const Crossing& x) {
  Eigen::VectorXd full(x.qpos.size() + x.qvel.size());
  full << x.qpos, x.qvel;
  const DdfcLawOutput out = law_.step(coords_.to_z(full), state_);
  Pulse p;
  p.u = out.u;
  p.duration = tau_;
  p.active = out.active;
  // the actuators' ranges bind too (the loop clips the pulse to them)
  p.saturated = out.saturated || (out.u.array() < lower_.array()).any() ||
                (out.u.array() > upper_.array()).any();
  p.log = Eigen::VectorXd::Constant(log_size_, std::numeric_limits<double>::quiet_NaN());
  if (out.y.size()) {
    p.log.head(out.y.size()) = out.y;
    p.log[out.y.size()] = out.difference;
  }
  return p;
}

void DdfcReport::section(const SectionRecord& r) {
  if (r.active) {
    if (!(first_active_ >= 0)) first_active_ = r.t;
    ++active_;
  }
  saturated_ += r.saturated ? 1 : 0;
}

void DdfcReport::end(RunResult& result) {
  result.controller = design_;
  result.controller["first_active_time"] =
      first_active_ >= 0 ? nlohmann::json(first_active_) : nlohmann::json(nullptr);
  result.controller["active_sections"] = active_;
  result.controller["saturated_sections"] = saturated_;
}

Controller make_ddfc_controller(const DdfcDesign& design) {
  if (!design.schur && !design.settings.force) {
    throw std::runtime_error(
        fmt::format("ddfc design '{}' is not stable: spectral radius of A_c = {:.6f} (set "
                    "ddfc.force=1 to run it anyway)",
                    to_string(design.settings.design), design.spectral_radius));
  }
  Controller c;
  c.kind = ControllerKind::ddfc;
  c.section_law = std::make_unique<DdfcSectionLaw>(design);
  c.report = std::make_unique<DdfcReport>(design.to_json());
  return c;
}

}  // namespace gymsim
