#include "adapt/synthesis/lqr/output_feedback_lqr.hpp"

#include <lapacke.h>

#include <cmath>
#include <memory>
#include <vector>

#include "adapt/synthesis/lqr/output_feedback_problem.hpp"
#include "adapt/synthesis/lqr/shift_continuation.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;

Eigen::MatrixXcd cauchy_matrix(const Eigen::VectorXcd& lambda, double shift) {
  const Eigen::Index n = lambda.size();
  Eigen::MatrixXcd C(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i)
      C(i, j) = 1.0 / (lambda(i) + lambda(j) - 2.0 * shift);
  }
  return C;
}

OutputFeedbackProblem dense_problem(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                    const Eigen::RowVectorXd& c, double rho) {
  OutputFeedbackProblem p;
  p.A = A;
  p.B = B;
  p.C = c;
  p.Q = c.transpose() * c;
  p.R = rho * Eigen::MatrixXd::Identity(B.cols(), B.cols());
  p.B1 = Eigen::MatrixXd::Identity(A.rows(), A.rows());
  return p;
}

double closed_loop_abscissa(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const Eigen::RowVectorXd& c, const Eigen::VectorXd& K, double shift) {
  const Eigen::MatrixXd Ac = A - shift * Eigen::MatrixXd::Identity(A.rows(), A.rows()) - B * K * c;
  return Ac.eigenvalues().real().maxCoeff();
}

}  // namespace

Result<OutputFeedbackLqr> OutputFeedbackLqr::create(const Eigen::MatrixXd& A,
                                                    const Eigen::MatrixXd& B,
                                                    const LqrOptions& options) {
  if (A.rows() == 0 || A.rows() != A.cols() || B.rows() != A.rows() || B.cols() == 0) {
    return make_error("output-feedback LQR", "A must be n x n and B n x m (n, m > 0)");
  }
  auto basis = compute_eigenbasis(A);
  if (!basis.ok())
    return make_error("output-feedback LQR", basis.error().message);
  OutputFeedbackLqr lqr;
  lqr.A_ = A;
  lqr.B_ = B;
  lqr.options_ = options;
  lqr.basis_ = std::move(basis.value());
  lqr.pairs_ = ConjugatePairs(lqr.basis_.partner);
  lqr.path_ = lqr.basis_.condition <= options.max_eigenvector_condition
                  ? LyapunovPath::eigenbasis
                  : LyapunovPath::bartels_stewart;
  const Eigenbasis& eb = lqr.basis_;
  lqr.Fb_ = eb.Y * B.cast<cd>();
  lqr.E_ = eb.Y * eb.Y.transpose();
  lqr.cauchy_ = cauchy_matrix(eb.lambda, 0.0);
  lqr.H_ = lqr.cauchy_.cwiseProduct(lqr.E_);
  lqr.pairs_.to_real(lqr.cauchy_, lqr.cauchy_real_);
  lqr.pi_real_forms(lqr.cauchy_, lqr.H_, lqr.cauchy_pi_real_, lqr.H_pi_real_);
  return lqr;
}

OutputFeedbackLqr::FastTerms OutputFeedbackLqr::fast_terms(const Eigen::RowVectorXd& c,
                                                           double shift) const {
  FastTerms t;
  t.shift = shift;
  if (shift != 0.0) {
    t.cauchy_shifted = cauchy_matrix(basis_.lambda, shift);
    t.H_shifted = t.cauchy_shifted.cwiseProduct(E_);
  }
  t.g = (c.cast<cd>() * basis_.X).transpose();
  t.Hg = (shift != 0.0 ? t.H_shifted : H_) * t.g;
  if (shift != 0.0) {
    pairs_.to_real(t.cauchy_shifted, t.cauchy_real_shifted);
    pi_real_forms(t.cauchy_shifted, t.H_shifted, t.cauchy_pi_real_shifted, t.H_pi_real_shifted);
  }
  pairs_.scale(t.g, shift != 0.0 ? t.cauchy_real_shifted : cauchy_real_, {}, t.minus_g_cauchy_real);
  t.minus_g_cauchy_real = -t.minus_g_cauchy_real;
  return t;
}

void OutputFeedbackLqr::pi_real_forms(const Eigen::MatrixXcd& cauchy, const Eigen::MatrixXcd& H,
                                      Eigen::MatrixXd& cauchy_pi, Eigen::MatrixXd& H_pi) const {
  const std::vector<Eigen::Index>& p = basis_.partner;
  pairs_.to_real([&](Eigen::Index i, Eigen::Index j) { return cauchy(i, p[size_t(j)]); },
                 cauchy_pi);
  pairs_.to_real([&](Eigen::Index i, Eigen::Index j) { return H(i, p[size_t(j)]); }, H_pi);
}

CostEvaluation OutputFeedbackLqr::evaluate_fast(const FastTerms& t, const Eigen::VectorXd& K,
                                                double rho) const {
  CostEvaluation e;
  const Eigen::VectorXcd& g = t.g;
  const Eigen::VectorXcd& Hg = t.Hg;
  const Eigen::Index n = g.size();
  // C z for pair-structured z (all three products below) through the real form: U^H C_r U z.
  const Eigen::MatrixXd& Cr = t.shift != 0.0 ? t.cauchy_real_shifted : cauchy_real_;
  auto cauchy_times = [&](const Eigen::VectorXcd& z) {
    const Eigen::VectorXd r = Cr * pairs_.to_real(z);
    return pairs_.from_real(r);
  };
  const Eigen::VectorXcd f = Fb_ * K.cast<cd>();
  const Eigen::VectorXcd gf = g.cwiseProduct(f);
  const Eigen::VectorXcd d = Eigen::VectorXcd::Ones(n) - cauchy_times(gf);
  // M = diag(d) - diag(g) C diag(f) and the right-hand sides have the conjugate-pair structure:
  // solve in the real form R = U M U^H (M^T v = b is R^T (U conj(v)) = U conj(b)), here
  // D_d - (D_g C_r) D_f with D_g C_r fixed during the descent (FastTerms).
  Eigen::MatrixXd R;
  pairs_.scale({}, t.minus_g_cauchy_real, f, R);
  pairs_.add_diagonal(d, R);
  const lapack_int nn = static_cast<lapack_int>(n);
  std::vector<lapack_int> pivots(static_cast<size_t>(n));
  if (LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, nn, nn, R.data(), nn, pivots.data()) != 0)
    return e;
  Eigen::VectorXd ur = pairs_.to_real(g.cwiseProduct(d - Eigen::VectorXcd::Ones(n)));
  Eigen::VectorXd vr = pairs_.to_real(Hg.conjugate());
  LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', nn, 1, R.data(), nn, pivots.data(), ur.data(), nn);
  LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'T', nn, 1, R.data(), nn, pivots.data(), vr.data(), nn);
  const Eigen::VectorXcd u = pairs_.from_real(ur);
  const Eigen::VectorXcd v = -pairs_.from_real(vr).conjugate();
  if (!u.allFinite() || !v.allFinite())
    return e;

  // Stability by inertia: S^ = X^-1 S X^-H = S~ Pi (conj(X) = X Pi) must be positive definite.
  // Hermitian with the pair structure: its real form U S^ U^H is real symmetric, same inertia.
  // S^ = T + T^H - H Pi with T = diag(f) (C Pi) diag(conj v) (Pi v = conj v; C Pi is Hermitian),
  // so the real form is D_f (C Pi)_r D_conj(v) plus its transpose minus (H Pi)_r.
  const Eigen::MatrixXd& CPi = t.shift != 0.0 ? t.cauchy_pi_real_shifted : cauchy_pi_real_;
  const Eigen::MatrixXd& HPi = t.shift != 0.0 ? t.H_pi_real_shifted : H_pi_real_;
  Eigen::MatrixXd T;
  pairs_.scale(f, CPi, v.conjugate(), T);
  // The lower triangle only: all that the Cholesky reads.
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i)
      R(i, j) = T(i, j) + T(j, i) - HPi(i, j);
  }
  if (LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', nn, R.data(), nn) != 0)
    return e;

  const double scale = 1.0 + rho * K.squaredNorm();
  const double J1 = (2.0 * Hg.transpose() * u - g.transpose() * Hg).value().real();
  const double cSc = (g.transpose() * v).value().real();
  if (!(J1 > 0.0) || !(cSc > 0.0))
    return e;
  const Eigen::VectorXcd Cgv = cauchy_times(g.cwiseProduct(v));
  const Eigen::VectorXcd w =
      g.cwiseProduct(cauchy_times(u.cwiseProduct(v))) + u.cwiseProduct(Cgv) - g.cwiseProduct(Cgv);
  const Eigen::VectorXd BPSc = scale * (Fb_.transpose() * w).real();
  e.stable = true;
  e.cost = scale * J1;
  e.direction = BPSc / (rho * cSc) - K;
  e.gradient = -2.0 * rho * cSc * e.direction;
  return e;
}

CostEvaluation OutputFeedbackLqr::evaluate(const Eigen::RowVectorXd& c, const Eigen::VectorXd& K,
                                           double rho, LyapunovPath path, double shift) const {
  if (path == LyapunovPath::bartels_stewart) {
    return evaluate_dense(dense_problem(A_, B_, c, rho), K, shift);
  }
  return evaluate_fast(fast_terms(c, shift), K, rho);
}

Result<LqrSolution> OutputFeedbackLqr::solve(const Eigen::RowVectorXd& c, double rho,
                                             const std::optional<Eigen::VectorXd>& warm) const {
  return solve(c, rho, warm, options_.descent);
}

Result<LqrSolution> OutputFeedbackLqr::solve(const Eigen::RowVectorXd& c, double rho,
                                             const std::optional<Eigen::VectorXd>& warm,
                                             const DescentOptions& descent) const {
  if (c.size() != A_.rows())
    return make_error("output-feedback LQR", "output row has wrong size");
  if (!(rho > 0.0) || !std::isfinite(rho)) {
    return make_error("output-feedback LQR", "rho must be positive and finite");
  }
  const Eigen::Index m = B_.cols();
  // The dense problem (n x n Q, X0) only for the Bartels-Stewart path.
  const OutputFeedbackProblem dense = path_ == LyapunovPath::bartels_stewart
                                          ? dense_problem(A_, B_, c, rho)
                                          : OutputFeedbackProblem{};
  auto cost_at = [&](double shift) -> CostFunction {
    if (path_ == LyapunovPath::bartels_stewart) {
      return [&dense, shift](const Eigen::MatrixXd& K) { return evaluate_dense(dense, K, shift); };
    }
    auto terms = std::make_shared<const FastTerms>(fast_terms(c, shift));
    return [this, terms, rho](const Eigen::MatrixXd& K) {
      return evaluate_fast(*terms, K.col(0), rho);
    };
  };
  LqrSolution sol;
  Eigen::VectorXd start = Eigen::VectorXd::Zero(m);
  bool have_start = false;
  CostEvaluation at_warm;
  if (warm && warm->size() == m) {
    at_warm = cost_at(0.0)(*warm);
    if (at_warm.stable) {
      start = *warm;
      have_start = true;
    }
  }
  const double open_abscissa = spectral_abscissa(basis_.lambda);
  if (!have_start && open_abscissa >= 0.0) {
    auto path = continue_shift(
        [&](double sigma, const Eigen::MatrixXd& K0,
            int iterations) -> Result<std::pair<Eigen::MatrixXd, double>> {
          DescentOptions d = descent;
          d.max_iterations = iterations;
          auto r = moerder_calise_descent(cost_at(sigma), K0, d);
          if (!r.ok())
            return r.error();
          return std::make_pair(r->K, closed_loop_abscissa(A_, B_, c, r->K.col(0), sigma));
        },
        open_abscissa, Eigen::MatrixXd::Zero(m, 1), options_.shift_margin, options_.max_shift_steps,
        options_.intermediate_iterations);
    if (!path.ok())
      return path.error();
    start = path->K.col(0);
    sol.shift_steps = path->steps;
  }
  auto r = moerder_calise_descent(cost_at(0.0), start, descent, have_start ? &at_warm : nullptr);
  if (!r.ok())
    return r.error();
  sol.K = r->K.col(0);
  sol.cost = r->cost;
  sol.iterations = r->iterations;
  sol.evaluations = r->evaluations;
  sol.converged = r->converged;
  sol.message = r->message;
  return sol;
}

}  // namespace midaas::synthesis
