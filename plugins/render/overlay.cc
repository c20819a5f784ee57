#include "plugins/render/overlay.h"

#include <fmt/format.h>

namespace gymsim {

Overlay overlay_text(const mjModel* m, const Controller& controller, const MotionState& s,
                     bool torques) {
  Overlay o;
  auto line = [&](const std::string& name, const std::string& value) {
    if (!o.names.empty()) {
      o.names += '\n';
      o.values += '\n';
    }
    o.names += name;
    o.values += value;
  };
  line("t", fmt::format("{:.2f} s", s.t));
  line("rev", fmt::format("{}", s.revolutions));
  if (!controller.has_law()) {
    line("control", "none");
  } else {
    line(controller.name(), s.active ? "active" : "idle");
  }
  if (!torques || !m->nu || !controller.has_law()) return o;
  if (controller.acts_at_sections()) {  // a pulse lasts a few ms: the last one, and when
    if (!s.last_pulse.size()) return o;
    std::string pulse;
    for (Eigen::Index i = 0; i < s.last_pulse.size(); ++i)
      pulse += fmt::format("{}{:+.3g}", i ? " " : "", s.last_pulse[i]);
    line("pulse", fmt::format("{} N m at {:.2f} s", pulse, s.last_pulse_t));
    return o;
  }
  std::string u;
  for (int i = 0; i < m->nu; ++i)
    u += fmt::format("{}{:+.3g}", i ? " " : "", i < s.u.size() ? s.u[i] : 0.0);
  line("u", u + " N m");
  return o;
}

}  // namespace gymsim
