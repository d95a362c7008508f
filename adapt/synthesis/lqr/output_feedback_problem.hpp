#pragma once
// The generalised static output-feedback LQR / H2 problem (Lewis & Syrmos conditions), solved by
// Moerder & Calise descent with Bartels-Stewart Lyapunov solves on balanced states:
//   x' = A x + B1 w + B u,  y = C x + D21 w,  u = -K y,
//   J(K) = trace(P X0),  X0 = (B1 - B K D21)(B1 - B K D21)',
//   0 = A_c' P + P A_c + Q - N K C - C'K'N' + C'K'R K C,   A_c = A - B K C,
//   0 = A_c S + S A_c' + X0,
//   dJ/dK = 2 [R K C S C' - N' S C' - B' P S C' - B' P (B1 - B K D21) D21'].
// For H2 data (C1, D12): Q = C1'C1, R = D12'D12, N = C1'D12, and J = ||T_zw||_2^2.
// COMPleib writes u = F y, i.e. F = -K.

#include <Eigen/Dense>
#include <optional>

#include "adapt/synthesis/lqr/descent.hpp"
#include "platform/core/result.hpp"

namespace midaas::synthesis {

struct OutputFeedbackProblem {
  Eigen::MatrixXd A, B, C;  // n x n, n x m, q x n
  Eigen::MatrixXd Q, R;     // n x n (>= 0), m x m (> 0)
  Eigen::MatrixXd N;        // n x m cross weight; empty means zero
  Eigen::MatrixXd B1;       // n x nw; X0 = B1 B1' when D21 is empty
  Eigen::MatrixXd D21;      // q x nw; empty means zero

  static OutputFeedbackProblem from_h2(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B1,
                                       const Eigen::MatrixXd& B, const Eigen::MatrixXd& C1,
                                       const Eigen::MatrixXd& D12, const Eigen::MatrixXd& C,
                                       const Eigen::MatrixXd& D21);
  // Plain LQR weights with a fixed X0 (factored as B1 B1').
  static Result<OutputFeedbackProblem> from_lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                                                const Eigen::MatrixXd& R,
                                                const Eigen::MatrixXd& X0);
};

struct OutputFeedbackOptions {
  DescentOptions descent;
  // Shift continuation for an unstable open loop: start at A - sigma I with
  // sigma = abscissa + shift_margin * max(1, |abscissa|), then lower sigma by half the closed
  // loop's stability margin per step.
  double shift_margin = 0.1;
  int max_shift_steps = 200;
  int intermediate_iterations = 60;  // descent iterations at each sigma > 0
  // Extra deterministic random starts (entries N(0, 1) * random_start_scale); best kept.
  int random_starts = 0;
  double random_start_scale = 1.0;
  unsigned random_seed = 1;
};

struct OutputFeedbackSolution {
  Eigen::MatrixXd K;  // u = -K y
  double cost = 0.0;  // J = trace(P X0)
  int iterations = 0;
  int shift_steps = 0;
  bool converged = false;
  std::string message;
};

Status check_problem(const OutputFeedbackProblem& problem);

// Cost, gradient, Moerder-Calise direction and stability at K for A - shift I (Bartels-Stewart).
CostEvaluation evaluate_dense(const OutputFeedbackProblem& problem, const Eigen::MatrixXd& K,
                              double shift = 0.0);

// From K0 when given (must be stabilising), else from K = 0 with shift continuation.
Result<OutputFeedbackSolution> solve_output_feedback(const OutputFeedbackProblem& problem,
                                                     const OutputFeedbackOptions& options,
                                                     const std::optional<Eigen::MatrixXd>& K0 = {});

}  // namespace midaas::synthesis
