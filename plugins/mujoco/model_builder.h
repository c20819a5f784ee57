// MJCF robots from link parameters: the planar n-link chain of paper 1 (Fig. 1,
// gymnast on a bar) and paper 2 (Fig. 2, chain passive at the pivot).
//
// Link i (i = 1..n) is a rigid body hinged to link i-1 (link 1 to the world) about
// one common axis (world -y, so positive angles turn counter-clockwise seen from
// -y). q1 is absolute and passive; q2..qn are relative and each carries a motor
// of gear 1 without limits. No contacts, damping or armature; RK4 at 1 ms.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "plugins/base/command_doc.h"

namespace gymsim {

// The robots genmodel writes: numbers of a physical robot, so that a mistyped exponent is an
// error rather than a model that diverges on its first step, and few enough links for
// MuJoCo's XML parser (it nests elements at most 100 deep: 96 links, measured with MuJoCo 2.2).
struct ChainLimits {
  static constexpr double mass_min = 1e-6, mass_max = 1e6;      // [kg]
  static constexpr double inertia_max = 1e12;                   // [kg m^2]: mass_max length_max^2
  static constexpr double length_min = 1e-3, length_max = 1e3;  // [m]
  static constexpr double gravity_max = 1e3;                    // |g| [m/s^2], > 0
  static constexpr int links_max = 64;
};

// One link, in paper 1's notation (Table 1); the ranges are ChainLimits'.
struct LinkParams {
  double m = 1.0;  // mass [kg], in [1e-6, 1e6]
  // moment of inertia about the centre of mass, about the hinge axis [kg m^2], in [0, 1e12]
  double I = 0.0;
  double l = 1.0;  // length, joint i to joint i+1 [m], in [1e-3, 1e3]
  double a = 0.5;  // distance from joint i to the centre of mass [m], in [0, l]

  // Throws FieldError (`links`) naming the link and the offending number.
  void validate(int index) const;
};

// gymnast: q = 0 hangs straight down (paper 1). chain: q = 0 stands upright (paper 2).
enum class Convention { gymnast, chain };

Convention parse_convention(const std::string& name);  // throws FieldError (`convention`)
const char* to_string(Convention c);

struct ChainSpec {
  std::string name = "chain";     // any text without control characters (escaped in the file)
  std::vector<LinkParams> links;  // 2 to ChainLimits::links_max links
  Convention convention = Convention::gymnast;
  double gravity = 9.81;    // [m/s^2], in (0, 1e3]
  double timestep = 0.001;  // [s], > 0
  std::string source;       // free text for the header comment (where the numbers come from); any
                            // "--" in it is written "- -", which an XML comment cannot hold

  void validate() const;
};

// MuJoCo needs a positive inertia; a point mass (I = 0) gets this instead [kg m^2].
// Its effect on the mass matrix is ~2e-12 relative for the point-mass Acrobot (m = l = 1).
inline constexpr double kPointMassInertia = 1e-12;

// Parses "m,I,l,a;m,I,l,a;..." (throws FieldError (`links`) on a malformed list).
std::vector<LinkParams> parse_links(const std::string& text);

// The MJCF text of the robot. Validates the spec first.
std::string chain_mjcf(const ChainSpec& spec);

// Within the limits a chain can still be too stiff for its timestep (a heavy link on a short
// light one, say): throws std::invalid_argument when the compiled chain `m`, let go from every
// joint 0.3 rad off q = 0, diverges within 1 s of free motion.
void check_free_swing(const mjModel* m);

// genmodel: the MJCF text of the robot (chain_mjcf), checked by compiling it with MuJoCo into
// the chain meant (chain.h: inspect_chain) and by a free swing (check_free_swing), then written
// to `path` whole (nothing when it is empty).
std::string make_chain_model(const ChainSpec& spec, const std::string& path);

// genmodel: links, convention, out (the MJCF file), name, gravity, source
const CommandDoc& genmodel_doc();

}  // namespace gymsim
