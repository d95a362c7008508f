#pragma once
// Lyapunov equations by Bartels-Stewart (real Schur + quasi-triangular Sylvester solve, LAPACK
// dtrsyl). Never by Kronecker products.

#include <Eigen/Dense>
#include <optional>

#include "platform/core/result.hpp"

namespace midaas::lti {

// Tunables of the solvers; the defaults are the documented ones (adapt/lti/README.md).
struct LyapunovOptions {
  // dgebal-style diagonal scaling of A before the Schur decomposition (X is transformed back).
  bool balance = true;
  // The solve fails when the relative residual (formulas below) exceeds this.
  double residual_tolerance = 1e-8;
  // Q may differ from Q^T by this much (relative, Frobenius) and is then symmetrised;
  // a larger asymmetry is an error.
  double symmetry_tolerance = 1e-10;
  // "No unique solution" when |lambda_i + lambda_j| <= this * max(1, max |lambda|) (continuous)
  // or |1 - lambda_i lambda_j| <= this * max(1, |lambda_i lambda_j|) (discrete).
  double singularity_tolerance = 1e-12;
};

// Continuous: A X + X A^T + Q = 0 (Q symmetric). Fails when A has eigenvalue pairs with
// lambda_i + lambda_j ~ 0 (no unique solution) or the residual check fails.
Result<Eigen::MatrixXd> solve_continuous_lyapunov(const Eigen::MatrixXd& A,
                                                  const Eigen::MatrixXd& Q);

// The same for a covariance: unset when A is not Hurwitz (read from the Schur form the solve
// computes anyway, so no separate eigenvalue problem), else X.
Result<std::optional<Eigen::MatrixXd>> solve_stable_continuous_lyapunov(const Eigen::MatrixXd& A,
                                                                        const Eigen::MatrixXd& Q);

// Discrete (Stein): A X A^T - X + Q = 0. Fails when lambda_i lambda_j ~ 1.
Result<Eigen::MatrixXd> solve_discrete_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

Result<Eigen::MatrixXd> solve_continuous_lyapunov(const Eigen::MatrixXd& A,
                                                  const Eigen::MatrixXd& Q,
                                                  const LyapunovOptions& options);
Result<Eigen::MatrixXd> solve_discrete_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                                                const LyapunovOptions& options);

// General Sylvester equation A X + X B = C (A n x n, B m x m, C n x m) by Bartels-Stewart on
// the real Schur forms of A and B (dtrsyl). Fails when lambda_i(A) + lambda_j(B) ~ 0 or when
// ||A X + X B - C||_F / ((||A||_F + ||B||_F) ||X||_F + ||C||_F) > residual_tolerance.
Result<Eigen::MatrixXd> solve_sylvester(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::MatrixXd& C, double residual_tolerance = 1e-8);

// ||A X + X A^T + Q||_F / (2 ||A||_F ||X||_F + ||Q||_F)
double continuous_lyapunov_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& X,
                                    const Eigen::MatrixXd& Q);
// ||A X A^T - X + Q||_F / (||A||_F^2 ||X||_F + ||X||_F + ||Q||_F)
double discrete_lyapunov_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& X,
                                  const Eigen::MatrixXd& Q);

}  // namespace midaas::lti
