// Shared helpers for the tests: model paths and loading.
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>

#include "plugins/scenario/scenario.h"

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

// a rows x cols matrix of standard normal entries (seeded tests)
inline Eigen::MatrixXd randn(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = N(rng);
  return M;
}

}  // namespace gymsim::testing
