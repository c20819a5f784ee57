// Shared helpers for the tests: model paths and loading, an interrupt that counts its polls.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cmath>
#include <fstream>
#include <memory>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "plugins/base/progress.h"
#include "plugins/scenario/scenario.h"

namespace gymsim::testing {

inline std::string model_path(const std::string& relative) {
  return std::string(GYMSIM_MODELS_DIR) + "/" + relative;
}

// The numbers of a row of docs/figures.md, the one place a figure the docs state is written:
// "| `case1.time` | 86.6 s | ..." gives {86.6} and its decimals {1}; "(4.5568, 8.8701, −6.8868)"
// three numbers. A test that computes the figure checks it against this (expect_figure), so
// a change of the code or of a definition fails there instead of leaving the docs stale.
struct Figure {
  std::vector<double> values;
  std::vector<int> decimals;  // as written: the rounding the docs use
};

inline Figure figure(const std::string& id) {
  std::ifstream f(std::string(GYMSIM_MODELS_DIR) + "/../docs/figures.md");
  const std::string key = "| `" + id + "` |";
  for (std::string line; std::getline(f, line);) {
    if (line.rfind(key, 0) != 0) continue;
    std::string cell = line.substr(key.size());
    cell = cell.substr(0, cell.find('|'));
    for (size_t at; (at = cell.find("\u2212")) != std::string::npos;) cell.replace(at, 3, "-");
    Figure fig;
    const std::regex number(R"(-?[0-9]+(\.([0-9]+))?)");
    for (std::sregex_iterator m(cell.begin(), cell.end(), number), end; m != end; ++m) {
      fig.values.push_back(std::stod(m->str()));
      fig.decimals.push_back(static_cast<int>((*m)[2].length()));
    }
    return fig;
  }
  ADD_FAILURE() << "docs/figures.md has no row " << id;
  return {};
}

// `computed` rounds to the figure's i-th number as the docs write it
inline void expect_figure(const std::string& id, const std::vector<double>& computed) {
  const Figure fig = figure(id);
  ASSERT_EQ(fig.values.size(), computed.size()) << id;
  for (size_t i = 0; i < computed.size(); ++i) {
    const double scale = std::pow(10.0, fig.decimals[i]);
    EXPECT_EQ(std::round(computed[i] * scale), std::round(fig.values[i] * scale))
        << "docs/figures.md " << id << " [" << i << "]: " << fig.values[i] << ", the code gives "
        << computed[i];
  }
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
