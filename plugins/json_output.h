// Eigen values as JSON, the one way gymsim prints matrices and spectra.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace gymsim {

// [[row], [row], ...]
nlohmann::json matrix_json(const Eigen::MatrixXd& M);
// [[re, im], ...] sorted by modulus, largest first
nlohmann::json spectrum_json(const Eigen::VectorXcd& eigenvalues);
// the eigenvalues of a square matrix, as spectrum_json
nlohmann::json eigenvalues_json(const Eigen::MatrixXd& M);

}  // namespace gymsim
