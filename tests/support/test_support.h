// Shared helpers for the tests: model paths and loading, an interrupt that counts its polls.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "plugins/base/progress.h"
#include "plugins/scenario/scenario.h"
#include "tests/support/doc_figures.h"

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

// An Interrupt (base/progress.h) that lets `allowed` polls through, from any thread, and throws
// Interrupted at every poll after them; polls() counts them all. Work that stops at an
// interrupt has polls() <= allowed + the threads that poll it: each stops at its first poll
// after the last allowed one.
class InterruptAfter {
 public:
  explicit InterruptAfter(long allowed) : allowed_(allowed) {}
  Interrupt interrupt() {
    return [polls = polls_, allowed = allowed_] {
      if (++*polls > allowed) throw Interrupted();
    };
  }
  long polls() const { return polls_->load(); }

 private:
  long allowed_;
  std::shared_ptr<std::atomic<long>> polls_ = std::make_shared<std::atomic<long>>(0);
};

}  // namespace gymsim::testing
