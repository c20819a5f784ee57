// Shared helpers for the tests: model paths and loading.
#pragma once

#include <string>

#include "plugins/scenario.h"

namespace gymsim::testing {

inline std::string model_path(const std::string& relative) {
  return std::string(GYMSIM_MODELS_DIR) + "/" + relative;
}

inline Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double e : v) x[i++] = e;
  return x;
}

}  // namespace gymsim::testing
