// URDF files as gymsim chains.
//
// MuJoCo 2.2 reads URDF and translates it to MJCF (its own translation, as mj_saveLastXML
// writes it). A URDF has no actuators (its <transmission>s are not MuJoCo's), so a translation
// without any gets a motor of gear 1 on every joint but the first (q2..qn of a chain; q1 stays
// passive), and one without picture settings the shipped models' off-screen buffer (1920x1080).
// Meshes stay where the URDF has them (MuJoCo's meshdir: the URDF's folder).
//
//   FILE.urdf => mj_loadXML => mj_saveLastXML => MJCF (+ <actuator><motor .../>) => the model
#pragma once

#include <string>
#include <vector>

namespace gymsim {

// the file's root element is <robot> (false for a file that cannot be read or parsed)
bool is_urdf(const std::string& path);

struct UrdfMjcf {
  std::string xml;                        // the MJCF that is loaded
  std::vector<std::string> motors_added;  // the joints given a gear-1 motor (empty: it had one)
};

// Throws std::runtime_error "cannot load PATH: why" (MuJoCo's reason, on one line).
UrdfMjcf urdf_to_mjcf(const std::string& path);

}  // namespace gymsim
