// MJCF robots from link parameters: the planar n-link chain of paper 1 (Fig. 1,
// gymnast on a bar) and paper 2 (Fig. 2, chain passive at the pivot).
//
// Link i (i = 1..n) is a rigid body hinged to link i-1 (link 1 to the world) about
// one common axis (world -y, so positive angles turn counter-clockwise seen from
// -y). q1 is absolute and passive; q2..qn are relative and each carries a motor
// of gear 1 without limits. No contacts, damping or armature; RK4 at 1 ms.
#pragma once

#include <string>
#include <vector>

namespace gymsim {

// One link, in paper 1's notation (Table 1).
struct LinkParams {
  double m = 1.0;  // mass [kg], > 0
  double I =
      0.0;  // moment of inertia about the centre of mass, about the hinge axis [kg m^2], >= 0
  double l = 1.0;  // length, joint i to joint i+1 [m], > 0
  double a = 0.5;  // distance from joint i to the centre of mass [m], in [0, l]

  // Throws std::invalid_argument naming the offending field.
  void validate(int index) const;
};

// gymnast: q = 0 hangs straight down (paper 1). chain: q = 0 stands upright (paper 2).
enum class Convention { gymnast, chain };

Convention parse_convention(const std::string& name);  // throws std::invalid_argument
const char* to_string(Convention c);

struct ChainSpec {
  std::string name = "chain";
  std::vector<LinkParams> links;  // n >= 2
  Convention convention = Convention::gymnast;
  double gravity = 9.81;    // [m/s^2], > 0
  double timestep = 0.001;  // [s], > 0
  std::string source;       // free text for the header comment (where the numbers come from)

  void validate() const;
};

// MuJoCo needs a positive inertia; a point mass (I = 0) gets this instead [kg m^2].
// Its effect on the mass matrix is ~2e-12 relative for the point-mass Acrobot (m = l = 1).
inline constexpr double kPointMassInertia = 1e-12;

// Parses "m,I,l,a;m,I,l,a;..." (throws std::invalid_argument on a malformed list).
std::vector<LinkParams> parse_links(const std::string& text);

// The MJCF text of the robot. Validates the spec first.
std::string chain_mjcf(const ChainSpec& spec);

}  // namespace gymsim
