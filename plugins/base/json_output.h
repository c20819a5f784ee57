// Eigen values as JSON, the one way gymsim prints vectors, matrices and spectra.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace gymsim {

// [x0, x1, ...]
nlohmann::json vector_json(const Eigen::VectorXd& v);
// [[row], [row], ...]
nlohmann::json matrix_json(const Eigen::MatrixXd& M);
// [[re, im], ...] sorted by modulus, largest first
nlohmann::json spectrum_json(const Eigen::VectorXcd& eigenvalues);
// the eigenvalues of a square matrix, as spectrum_json
nlohmann::json eigenvalues_json(const Eigen::MatrixXd& M);
// v, or null when v is not finite (JSON has no NaN)
nlohmann::json number_or_null(double v);

}  // namespace gymsim
