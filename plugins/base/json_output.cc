#include "plugins/base/json_output.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

namespace gymsim {

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

nlohmann::json matrix_json(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) rows.push_back(vector_json(M.row(r).transpose()));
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

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace gymsim
