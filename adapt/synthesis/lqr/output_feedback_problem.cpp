#include "adapt/synthesis/lqr/output_feedback_problem.hpp"

#include <lapacke.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "adapt/lti/lyapunov.hpp"
#include "adapt/synthesis/lqr/shift_continuation.hpp"

namespace midaas::synthesis {
namespace {

// Problem expressed in diagonally balanced states x = T x_b (LAPACK dgebal, scaling only): J and
// dJ/dK are invariant, the Lyapunov solves are not when ||A|| is large.
struct Balanced {
  Eigen::MatrixXd A, B, C, Q, R, N, B1, D21;
};

Balanced balance(const OutputFeedbackProblem& p) {
  Balanced b;
  const Eigen::Index n = p.A.rows();
  Eigen::MatrixXd a = p.A;
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(n);
  lapack_int ilo = 0, ihi = 0;
  const lapack_int nn = static_cast<lapack_int>(n);
  if (n > 0 &&
      LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', nn, a.data(), nn, &ilo, &ihi, scale.data()) != 0) {
    scale.setOnes();
  }
  const Eigen::VectorXd inv = scale.cwiseInverse();
  b.A = inv.asDiagonal() * p.A * scale.asDiagonal();
  b.B = inv.asDiagonal() * p.B;
  b.C = p.C * scale.asDiagonal();
  b.Q = scale.asDiagonal() * p.Q * scale.asDiagonal();
  b.R = p.R;
  b.N = p.N.size() ? Eigen::MatrixXd(scale.asDiagonal() * p.N) : Eigen::MatrixXd();
  b.B1 = inv.asDiagonal() * p.B1;
  b.D21 = p.D21;
  return b;
}

double abscissa(const Eigen::MatrixXd& M) {
  if (M.rows() == 0)
    return -std::numeric_limits<double>::infinity();
  return M.eigenvalues().real().maxCoeff();
}

CostEvaluation evaluate_balanced(const Balanced& b, const Eigen::MatrixXd& K, double shift) {
  CostEvaluation e;
  const Eigen::Index n = b.A.rows();
  const Eigen::MatrixXd KC = K * b.C;
  const Eigen::MatrixXd Ac = b.A - shift * Eigen::MatrixXd::Identity(n, n) - b.B * KC;
  if (!Ac.allFinite() || abscissa(Ac) >= 0.0)
    return e;
  Eigen::MatrixXd Qk = b.Q + KC.transpose() * b.R * KC;
  if (b.N.size()) {
    const Eigen::MatrixXd NKC = b.N * KC;
    Qk -= NKC + NKC.transpose();
  }
  const Eigen::MatrixXd BF = b.D21.size() ? Eigen::MatrixXd(b.B1 - b.B * K * b.D21) : b.B1;
  const Eigen::MatrixXd X0 = BF * BF.transpose();
  auto P = lti::solve_continuous_lyapunov(Ac.transpose(), 0.5 * (Qk + Qk.transpose()));
  auto S = lti::solve_continuous_lyapunov(Ac, X0);
  if (!P.ok() || !S.ok())
    return e;
  const Eigen::MatrixXd& Pm = P.value();
  const Eigen::MatrixXd& Sm = S.value();
  e.stable = true;
  e.cost = (Pm * X0).trace();
  const Eigen::MatrixXd SCt = Sm * b.C.transpose();
  const Eigen::MatrixXd CSCt = b.C * SCt;
  Eigen::MatrixXd half = b.R * K * CSCt - b.B.transpose() * Pm * SCt;
  if (b.N.size())
    half -= b.N.transpose() * SCt;
  if (b.D21.size())
    half -= b.B.transpose() * Pm * BF * b.D21.transpose();
  e.gradient = 2.0 * half;
  const Eigen::MatrixXd Rinv_half = b.R.ldlt().solve(half);
  e.direction = -CSCt.transpose().ldlt().solve(Rinv_half.transpose()).transpose();
  return e;
}

Result<OutputFeedbackSolution> descend_from(const Balanced& b, const Eigen::MatrixXd& K0,
                                            const OutputFeedbackOptions& options, bool shifted) {
  OutputFeedbackSolution sol;
  Eigen::MatrixXd K = K0;
  if (shifted) {
    auto path = continue_shift(
        [&](double sigma, const Eigen::MatrixXd& Kstart,
            int max_iterations) -> Result<std::pair<Eigen::MatrixXd, double>> {
          DescentOptions d = options.descent;
          d.max_iterations = max_iterations;
          auto r = moerder_calise_descent(
              [&](const Eigen::MatrixXd& k) { return evaluate_balanced(b, k, sigma); }, Kstart, d);
          if (!r.ok())
            return r.error();
          const double margin = abscissa(
              b.A - sigma * Eigen::MatrixXd::Identity(b.A.rows(), b.A.rows()) - b.B * r->K * b.C);
          return std::make_pair(r->K, margin);
        },
        abscissa(b.A), K, options.shift_margin, options.max_shift_steps,
        options.intermediate_iterations);
    if (!path.ok())
      return path.error();
    K = path->K;
    sol.shift_steps = path->steps;
  }
  auto r = moerder_calise_descent(
      [&](const Eigen::MatrixXd& k) { return evaluate_balanced(b, k, 0.0); }, K, options.descent);
  if (!r.ok())
    return r.error();
  sol.K = r->K;
  sol.cost = r->cost;
  sol.iterations = r->iterations;
  sol.converged = r->converged;
  sol.message = r->message;
  return sol;
}

}  // namespace

OutputFeedbackProblem OutputFeedbackProblem::from_h2(
    const Eigen::MatrixXd& A, const Eigen::MatrixXd& B1, const Eigen::MatrixXd& B,
    const Eigen::MatrixXd& C1, const Eigen::MatrixXd& D12, const Eigen::MatrixXd& C,
    const Eigen::MatrixXd& D21) {
  OutputFeedbackProblem p;
  p.A = A;
  p.B = B;
  p.C = C;
  p.Q = C1.transpose() * C1;
  p.R = D12.transpose() * D12;
  p.N = C1.transpose() * D12;
  if (p.N.isZero(0.0))
    p.N.resize(0, 0);
  p.B1 = B1;
  p.D21 = D21;
  if (p.D21.isZero(0.0))
    p.D21.resize(0, 0);
  return p;
}

Result<OutputFeedbackProblem> OutputFeedbackProblem::from_lqr(
    const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
    const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R, const Eigen::MatrixXd& X0) {
  if (X0.rows() != A.rows() || X0.cols() != A.rows()) {
    return make_error("output-feedback problem", "X0 must be n x n");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (X0 + X0.transpose()));
  if (es.eigenvalues().minCoeff() < -1e-12 * std::max(1.0, es.eigenvalues().maxCoeff())) {
    return make_error("output-feedback problem", "X0 is not positive semidefinite");
  }
  OutputFeedbackProblem p;
  p.A = A;
  p.B = B;
  p.C = C;
  p.Q = Q;
  p.R = R;
  p.B1 = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  return p;
}

Status check_problem(const OutputFeedbackProblem& p) {
  const Eigen::Index n = p.A.rows(), m = p.B.cols(), q = p.C.rows();
  const std::string where = "output-feedback problem";
  if (n == 0 || p.A.cols() != n)
    return make_error(where, "A must be square and non-empty");
  if (p.B.rows() != n || m == 0)
    return make_error(where, "B must be n x m");
  if (p.C.cols() != n || q == 0)
    return make_error(where, "C must be q x n");
  if (p.Q.rows() != n || p.Q.cols() != n)
    return make_error(where, "Q must be n x n");
  if (p.R.rows() != m || p.R.cols() != m)
    return make_error(where, "R must be m x m");
  if (p.N.size() && (p.N.rows() != n || p.N.cols() != m)) {
    return make_error(where, "N must be n x m");
  }
  if (p.B1.rows() != n || p.B1.cols() == 0)
    return make_error(where, "B1 must be n x nw");
  if (p.D21.size() && (p.D21.rows() != q || p.D21.cols() != p.B1.cols())) {
    return make_error(where, "D21 must be q x nw");
  }
  if (p.R.ldlt().vectorD().minCoeff() <= 0.0) {
    return make_error(where, "R must be positive definite");
  }
  return {};
}

CostEvaluation evaluate_dense(const OutputFeedbackProblem& problem, const Eigen::MatrixXd& K,
                              double shift) {
  return evaluate_balanced(balance(problem), K, shift);
}

Result<OutputFeedbackSolution> solve_output_feedback(const OutputFeedbackProblem& problem,
                                                     const OutputFeedbackOptions& options,
                                                     const std::optional<Eigen::MatrixXd>& K0) {
  if (auto s = check_problem(problem); !s.ok())
    return s.error();
  const Balanced b = balance(problem);
  const Eigen::Index m = problem.B.cols(), q = problem.C.rows();
  Result<OutputFeedbackSolution> best = make_error("output-feedback LQR", "no start tried");
  if (K0) {
    if (K0->rows() != m || K0->cols() != q) {
      return make_error("output-feedback LQR", "starting gain has the wrong shape");
    }
    best = descend_from(b, *K0, options, false);
  } else {
    best = descend_from(b, Eigen::MatrixXd::Zero(m, q), options, abscissa(b.A) >= 0.0);
  }
  std::mt19937 rng(options.random_seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int s = 0; s < options.random_starts; ++s) {
    Eigen::MatrixXd K(m, q);
    for (Eigen::Index i = 0; i < K.size(); ++i) {
      K.data()[i] = options.random_start_scale * normal(rng);
    }
    if (!evaluate_balanced(b, K, 0.0).stable)
      continue;
    auto r = descend_from(b, K, options, false);
    if (r.ok() && (!best.ok() || r->cost < best->cost))
      best = std::move(r);
  }
  return best;
}

}  // namespace midaas::synthesis
