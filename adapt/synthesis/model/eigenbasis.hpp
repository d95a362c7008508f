#pragma once
// Complex eigenbasis A = X diag(lambda) Y, Y = X^-1, of a real matrix, computed by LAPACK dgeevx
// with balancing. Conjugate pairs are exact conjugates (column j+1 = conj(column j)), which the
// fast Lyapunov path relies on (ALGORITHM.md section 4 "Speed").

#include <Eigen/Dense>
#include <vector>

#include "platform/core/result.hpp"

namespace midaas::synthesis {

struct Eigenbasis {
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd X;                 // right eigenvectors (unit 2-norm columns)
  Eigen::MatrixXcd Y;                 // X^-1: rows are left eigenvectors
  std::vector<Eigen::Index> partner;  // index of the conjugate partner (itself when real)
  double condition = 0.0;  // ||X||_F ||Y||_F / n, >= 1; large means non-normal / near-defective
};

Result<Eigenbasis> compute_eigenbasis(const Eigen::MatrixXd& A);

// Eigenvalues alone (LAPACK dgeev with balancing, no vectors): the dense pole checks.
Result<Eigen::VectorXcd> eigenvalues_of(const Eigen::MatrixXd& A);

// Largest real part of the eigenvalues.
double spectral_abscissa(const Eigen::VectorXcd& lambda);

}  // namespace midaas::synthesis
