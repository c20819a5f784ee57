#include "plugins/json_output.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <vector>

namespace gymsim {

nlohmann::json matrix_json(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    std::vector<double> row(static_cast<size_t>(M.cols()));
    for (Eigen::Index c = 0; c < M.cols(); ++c) row[static_cast<size_t>(c)] = M(r, c);
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json spectrum_json(const Eigen::VectorXcd& eigenvalues) {
  std::vector<std::complex<double>> e(eigenvalues.data(), eigenvalues.data() + eigenvalues.size());
  std::sort(e.begin(), e.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  nlohmann::json out = nlohmann::json::array();
  for (auto z : e) out.push_back({z.real(), z.imag()});
  return out;
}

nlohmann::json eigenvalues_json(const Eigen::MatrixXd& M) {
  return spectrum_json(Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues());
}

}  // namespace gymsim
