// The time from which a quantity has stayed below a tolerance: a run's time to converge.
#pragma once

#include <cmath>
#include <limits>

namespace gymsim {

struct SettleClock {
  double tol = 0;                                           // the tolerance
  double since = std::numeric_limits<double>::quiet_NaN();  // NaN while not below

  // the value at time t: below tol starts the clock (if it is not running), anything else
  // (NaN included) stops it
  void sample(double t, double value) {
    if (!(value < tol)) {
      since = std::numeric_limits<double>::quiet_NaN();
    } else if (!std::isfinite(since)) {
      since = t;
    }
  }
  bool settled() const { return std::isfinite(since); }
};

}  // namespace gymsim
