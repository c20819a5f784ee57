#include "plugins/render/overlay.h"

#include <fmt/format.h>

namespace gymsim {

Overlay overlay_text(const mjModel* m, ControllerKind controller, const MotionState& s, int width) {
  const bool compact = width < 640;
  Overlay o;
  auto line = [&](const std::string& name, const std::string& value) {
    if (!o.names.empty()) {
      o.names += '\n';
      o.values += '\n';
    }
    o.names += name;
    o.values += value;
  };
  const std::string control =
      controller == ControllerKind::none
          ? std::string(compact ? "free" : "none (free motion)")
          : std::string(to_string(controller)) + (s.active ? ": active" : ": idle");
  std::string torques;
  for (int i = 0; i < m->nu; ++i) {
    const char* name = mj_id2name(m, mjOBJ_ACTUATOR, i);
    torques += fmt::format("{}{} {:+.4g}", i ? "  " : "", name ? name : fmt::format("u{}", i + 2),
                           i < s.u.size() ? s.u[i] : 0.0);
  }
  if (compact) {  // one column: mjr_overlay draws `names` alone
    line(fmt::format("t {:.2f} s  rev {}", s.t, s.revolutions), "");
    line(control, "");
    if (m->nu) line(torques, "");
    o.values.clear();
    return o;
  }
  line("time", fmt::format("{:.3f} s", s.t));
  line("revolutions", fmt::format("{}", s.revolutions));
  line("control", control);
  if (m->nu) line("torque [N m]", torques);
  if (s.last_pulse.size()) {
    std::string pulse;
    for (Eigen::Index i = 0; i < s.last_pulse.size(); ++i)
      pulse += fmt::format("{}{:+.3g}", i ? ", " : "", s.last_pulse[i]);
    line("last pulse", fmt::format("{} at {:.2f} s", pulse, s.last_pulse_t));
  }
  return o;
}

}  // namespace gymsim
