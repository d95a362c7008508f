#pragma once
// Single-output MIDAAS LQR (ALGORITHM.md section 4) on the non-rigid part (W'AW, W'B):
// u = -K y_d, y_d = c x, Q = c'c, R = rho I, X0 = I, K is m x 1.
//
// Fast path: A = X Lambda X^-1 is computed once. A_c = A - (B K) c is a rank-one update, and in
// the eigenbasis each Lyapunov solve is an elementwise division plus one n x n linear solve
// (diagonal minus a scaled Cauchy matrix), with P~ = X'PX and S~ = X^-1 S X^-T:
//   P~_ij = (g_i u_j + u_i g_j - g_i g_j) / (l_i + l_j),  u = P~ f,
//   S~_ij = (f_i v_j + v_i f_j - E_ij) / (l_i + l_j),    v = S~ g,
// with f = X^-1 B K, g = (c X)', E = X^-1 X^-T. Both u and v come from the same LU (the two
// matrices are transposes). Stability: S is positive definite iff A_c is Hurwitz (inertia, X0 = I),
// tested by a Cholesky of the Hermitian form S~ Pi. Both factorizations run on the real forms of
// the conjugate-pair structured matrices (conjugate_pairs.hpp). When the eigenvectors are poorly
// conditioned the solver falls back to Bartels-Stewart on balanced states
// (output_feedback_problem.hpp).

#include <Eigen/Dense>
#include <optional>

#include "adapt/synthesis/lqr/conjugate_pairs.hpp"
#include "adapt/synthesis/lqr/descent.hpp"
#include "adapt/synthesis/model/eigenbasis.hpp"
#include "platform/core/result.hpp"

namespace midaas::synthesis {

enum class LyapunovPath { eigenbasis, bartels_stewart };

struct LqrOptions {
  DescentOptions descent;
  double max_eigenvector_condition = 1e7;  // above this the fast path is not trusted
  double shift_margin = 0.1;
  int max_shift_steps = 100;
  int intermediate_iterations = 40;
};

struct LqrSolution {
  Eigen::VectorXd K;  // m x 1
  double cost = 0.0;
  int iterations = 0;
  int evaluations = 0;
  int shift_steps = 0;
  bool converged = false;
  std::string message;
};

class OutputFeedbackLqr {
 public:
  static Result<OutputFeedbackLqr> create(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                          const LqrOptions& options);

  // From warm_start when it stabilises, else from K = 0 (shift continuation when A is unstable).
  Result<LqrSolution> solve(const Eigen::RowVectorXd& c, double rho,
                            const std::optional<Eigen::VectorXd>& warm_start = {}) const;
  Result<LqrSolution> solve(const Eigen::RowVectorXd& c, double rho,
                            const std::optional<Eigen::VectorXd>& warm_start,
                            const DescentOptions& descent) const;

  CostEvaluation evaluate(const Eigen::RowVectorXd& c, const Eigen::VectorXd& K, double rho,
                          LyapunovPath path, double shift = 0.0) const;

  LyapunovPath path() const { return path_; }
  const Eigenbasis& basis() const { return basis_; }
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  // X^-1 B (n x m): modal input matrix.
  const Eigen::MatrixXcd& modal_B() const { return Fb_; }

 private:
  // What the fast path needs of one output row at one shift; fixed during a descent.
  struct FastTerms {
    double shift = 0.0;
    Eigen::MatrixXcd cauchy_shifted, H_shifted;  // empty at shift 0 (cauchy_, H_ instead)
    Eigen::MatrixXd cauchy_real_shifted, cauchy_pi_real_shifted, H_pi_real_shifted;  // likewise
    Eigen::VectorXcd g;                                                              // (c X)'
    Eigen::VectorXcd Hg;                                                             // H g
    Eigen::MatrixXd minus_g_cauchy_real;  // real form of -diag(g) C
  };
  FastTerms fast_terms(const Eigen::RowVectorXd& c, double shift) const;
  CostEvaluation evaluate_fast(const FastTerms& t, const Eigen::VectorXd& K, double rho) const;
  // Real forms of C Pi and H Pi for one shift's Cauchy matrix C and H = C .* E.
  void pi_real_forms(const Eigen::MatrixXcd& cauchy, const Eigen::MatrixXcd& H,
                     Eigen::MatrixXd& cauchy_pi, Eigen::MatrixXd& H_pi) const;

  Eigen::MatrixXd A_, B_;
  LqrOptions options_;
  Eigenbasis basis_;
  ConjugatePairs pairs_;
  LyapunovPath path_ = LyapunovPath::eigenbasis;
  Eigen::MatrixXcd Fb_;      // X^-1 B
  Eigen::MatrixXcd E_;       // X^-1 X^-T
  Eigen::MatrixXcd cauchy_;  // 1 / (l_i + l_j)
  Eigen::MatrixXcd H_;       // cauchy .* E
  // Real forms (conjugate_pairs.hpp) of C, C Pi and H Pi (Pi: the pairing permutation).
  Eigen::MatrixXd cauchy_real_, cauchy_pi_real_, H_pi_real_;
};

}  // namespace midaas::synthesis
