#include "adapt/lti/lyapunov.hpp"

#include <lapacke.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>
#include <vector>

namespace midaas::lti {
namespace {

// Real Schur form A = U T U^T (LAPACK dgees, no ordering) and the eigenvalues on T's diagonal.
struct Schur {
  Eigen::MatrixXd T;
  Eigen::MatrixXd U;
  Eigen::VectorXcd eigenvalues;
};

Result<Schur> real_schur(const Eigen::MatrixXd& A, const char* where) {
  const auto n = static_cast<lapack_int>(A.rows());
  Schur s{A, Eigen::MatrixXd(A.rows(), A.rows()), Eigen::VectorXcd(A.rows())};
  std::vector<double> wr(static_cast<size_t>(n)), wi(static_cast<size_t>(n));
  lapack_int sdim = 0;
  const lapack_int info = LAPACKE_dgees(LAPACK_COL_MAJOR, 'V', 'N', nullptr, n, s.T.data(), n,
                                        &sdim, wr.data(), wi.data(), s.U.data(), n);
  if (info != 0) {
    return make_error(where,
                      "real Schur decomposition (dgees) failed, info = " + std::to_string(info));
  }
  for (lapack_int k = 0; k < n; ++k)
    s.eigenvalues(k) = {wr[size_t(k)], wi[size_t(k)]};
  return s;
}

Status check_inputs(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, const char* where,
                    double symmetry_tolerance) {
  if (A.rows() != A.cols()) {
    return make_error(where, "A must be square, it is " + std::to_string(A.rows()) + " x " +
                                 std::to_string(A.cols()));
  }
  if (Q.rows() != A.rows() || Q.cols() != A.cols()) {
    return make_error(where, "Q is " + std::to_string(Q.rows()) + " x " + std::to_string(Q.cols()) +
                                 " but A is " + std::to_string(A.rows()) + " x " +
                                 std::to_string(A.cols()));
  }
  if (!A.allFinite())
    return make_error(where, "A has a NaN or infinite entry");
  if (!Q.allFinite())
    return make_error(where, "Q has a NaN or infinite entry");
  const double asym = (Q - Q.transpose()).norm();
  if (asym > symmetry_tolerance * std::max(Q.norm(), 1e-300)) {
    std::ostringstream s;
    s << "Q is not symmetric (||Q - Q^T||_F / ||Q||_F = " << asym / Q.norm() << ")";
    return make_error(where, s.str());
  }
  return {};
}

// dgebal-style scaling (job 'S', powers of two, so exact): A = D Ab D^-1. Both equations keep
// their form with Xb = D^-1 X D^-1 and Qb = D^-1 Q D^-1.
struct Balanced {
  Eigen::MatrixXd A;
  Eigen::VectorXd d;
};

Balanced balance(const Eigen::MatrixXd& A, bool enabled) {
  Balanced b{A, Eigen::VectorXd::Ones(A.rows())};
  if (!enabled || A.rows() == 0)
    return b;
  lapack_int ilo = 0, ihi = 0;
  const auto n = static_cast<lapack_int>(A.rows());
  if (LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', n, b.A.data(), n, &ilo, &ihi, b.d.data()) != 0) {
    return Balanced{A, Eigen::VectorXd::Ones(A.rows())};
  }
  return b;
}

std::string pole_text(std::complex<double> z) {
  std::ostringstream s;
  s << z.real();
  if (z.imag() != 0.0)
    s << (z.imag() > 0 ? " + " : " - ") << std::abs(z.imag()) << "i";
  return s.str();
}

// Unique solvability: lambda_i + lambda_j != 0 (continuous) or lambda_i lambda_j != 1
// (discrete) for every pair, measured against the scale of the problem.
Status check_separation(const Eigen::VectorXcd& eig, bool discrete, double tolerance,
                        const char* where) {
  double scale = 1.0;
  for (Eigen::Index i = 0; i < eig.size(); ++i)
    scale = std::max(scale, std::abs(eig(i)));
  for (Eigen::Index i = 0; i < eig.size(); ++i) {
    for (Eigen::Index j = i; j < eig.size(); ++j) {
      const double gap = discrete ? std::abs(1.0 - eig(i) * eig(j)) : std::abs(eig(i) + eig(j));
      const double ref = discrete ? std::max(1.0, std::abs(eig(i) * eig(j))) : scale;
      if (gap <= tolerance * ref) {
        return make_error(where, std::string("no unique solution: A has eigenvalues ") +
                                     pole_text(eig(i)) + " and " + pole_text(eig(j)) +
                                     (discrete ? " whose product is 1" : " whose sum is 0") +
                                     " (a pole on or mirrored across the stability boundary)");
      }
    }
  }
  return {};
}

// Diagonal block structure of a real quasi-triangular T: (start, size 1 or 2).
std::vector<std::pair<Eigen::Index, Eigen::Index>> schur_blocks(const Eigen::MatrixXd& T) {
  std::vector<std::pair<Eigen::Index, Eigen::Index>> blocks;
  const Eigen::Index n = T.rows();
  for (Eigen::Index k = 0; k < n;) {
    const Eigen::Index size = (k + 1 < n && T(k + 1, k) != 0.0) ? 2 : 1;
    blocks.emplace_back(k, size);
    k += size;
  }
  return blocks;
}

// Solves T Y T^T - Y + F = 0 for Y (T quasi-upper-triangular, F symmetric) column block by
// column block from the last, O(n^3). Writing Y = T Y T^T + F for column block j (rows all):
//   Y(:,j) = T Y(:,j) T_jj^T + [F(:,j) + T sum_{l>j} Y(:,l) T_jl^T],
// a Stein equation in the n x q block whose bracket uses only finished columns; it is solved by
// back substitution over row blocks i <= j, rows below j being known by symmetry.
Result<Eigen::MatrixXd> stein_quasi_triangular(const Eigen::MatrixXd& T, const Eigen::MatrixXd& F,
                                               const char* where) {
  const Eigen::Index n = T.rows();
  const auto blocks = schur_blocks(T);
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n, n);
  for (auto jb = blocks.rbegin(); jb != blocks.rend(); ++jb) {
    const auto [cj, q] = *jb;
    const Eigen::Index tail = n - cj - q;  // finished columns to the right
    const Eigen::Index rows = cj + q;      // rows solved in this column block
    Eigen::MatrixXd R = F.block(0, cj, rows, q);
    if (tail > 0) {
      const Eigen::MatrixXd W = Y.rightCols(tail) * T.block(cj, cj + q, q, tail).transpose();
      R.noalias() += T.topRows(rows) * W;
    }
    // Rows below this block are Y(j, k)^T for finished columns k > j.
    if (tail > 0)
      Y.block(rows, cj, tail, q) = Y.block(cj, rows, q, tail).transpose();
    const Eigen::MatrixXd S = T.block(cj, cj, q, q);
    for (auto ib = blocks.rbegin(); ib != blocks.rend(); ++ib) {
      const auto [ri, p] = *ib;
      if (ri > cj)
        continue;
      Eigen::MatrixXd G = R.block(ri, 0, p, q);
      const Eigen::Index below = n - ri - p;
      if (below > 0) {
        G.noalias() +=
            (T.block(ri, ri + p, p, below) * Y.block(ri + p, cj, below, q)) * S.transpose();
      }
      const Eigen::MatrixXd Tii = T.block(ri, ri, p, p);
      if (p == 1 && q == 1) {
        const double d = 1.0 - Tii(0, 0) * S(0, 0);
        if (std::abs(d) <= 1e-14 * std::max(1.0, std::abs(Tii(0, 0) * S(0, 0)))) {
          return make_error(where, "no unique solution: lambda_i lambda_j = 1 in the Schur form");
        }
        Y(ri, cj) = G(0, 0) / d;
        continue;
      }
      // (I - S kron T_ii) vec(Z) = vec(G), at most 4 x 4.
      Eigen::MatrixXd K = Eigen::MatrixXd::Identity(p * q, p * q);
      for (Eigen::Index a = 0; a < q; ++a) {
        for (Eigen::Index b = 0; b < q; ++b)
          K.block(a * p, b * p, p, p) -= S(a, b) * Tii;
      }
      Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
      lu.setThreshold(1e-14);
      if (!lu.isInvertible()) {
        return make_error(where, "no unique solution: lambda_i lambda_j = 1 in the Schur form");
      }
      const Eigen::VectorXd z = lu.solve(G.reshaped());
      Y.block(ri, cj, p, q) = z.reshaped(p, q);
    }
  }
  return Y;
}

enum class Kind { continuous, discrete };

// stable (optional): set to whether A is stable (continuous: Hurwitz, discrete: inside the unit
// circle), read from the Schur form; an unstable A then returns an empty X without solving.
Result<Eigen::MatrixXd> solve_lyapunov(Kind kind, const Eigen::MatrixXd& A,
                                       const Eigen::MatrixXd& Q, const LyapunovOptions& options,
                                       bool* stable = nullptr) {
  const bool discrete = kind == Kind::discrete;
  const char* where = discrete ? "solve_discrete_lyapunov" : "solve_continuous_lyapunov";
  if (Status s = check_inputs(A, Q, where, options.symmetry_tolerance); !s)
    return s.error();
  const Eigen::Index n = A.rows();
  if (n == 0)
    return Eigen::MatrixXd(0, 0);

  const Balanced bal = balance(A, options.balance);
  const Eigen::VectorXd dinv = bal.d.cwiseInverse();
  const Eigen::MatrixXd Qs = 0.5 * (Q + Q.transpose());
  const Eigen::MatrixXd Qb = dinv.asDiagonal() * Qs * dinv.asDiagonal();

  Result<Schur> schur = real_schur(bal.A, where);
  if (!schur)
    return schur.error();
  const Schur& s = *schur;
  if (stable) {
    *stable = std::all_of(s.eigenvalues.begin(), s.eigenvalues.end(), [&](std::complex<double> l) {
      return discrete ? std::abs(l) < 1.0 : l.real() < 0.0;
    });
    if (!*stable)
      return Eigen::MatrixXd(0, 0);
  }
  if (Status sep = check_separation(s.eigenvalues, discrete, options.singularity_tolerance, where);
      !sep) {
    return sep.error();
  }
  Eigen::MatrixXd F = s.U.transpose() * Qb * s.U;
  F = (0.5 * (F + F.transpose())).eval();  // eval: no aliasing of F with its transpose

  Eigen::MatrixXd Y;
  if (discrete) {
    Result<Eigen::MatrixXd> y = stein_quasi_triangular(s.T, F, where);
    if (!y)
      return y.error();
    Y = std::move(*y);
  } else {
    // dtrsyl: T Y + Y T^T = scale * (-F)
    Y = -F;
    double scale = 1.0;
    const auto ln = static_cast<lapack_int>(n);
    const lapack_int info = LAPACKE_dtrsyl(LAPACK_COL_MAJOR, 'N', 'T', 1, ln, ln, s.T.data(), ln,
                                           s.T.data(), ln, Y.data(), ln, &scale);
    if (info < 0)
      return make_error(where, "dtrsyl argument error " + std::to_string(info));
    if (info == 1) {
      return make_error(where,
                        "no unique solution: A and -A^T have (nearly) common eigenvalues "
                        "(dtrsyl had to perturb them)");
    }
    if (scale != 1.0)
      Y /= scale;
  }
  Eigen::MatrixXd X = bal.d.asDiagonal() * (s.U * Y * s.U.transpose()) * bal.d.asDiagonal();
  X = (0.5 * (X + X.transpose())).eval();
  if (!X.allFinite())
    return make_error(where, "the solution overflowed (A is ill-conditioned)");
  const double residual =
      discrete ? discrete_lyapunov_residual(A, X, Qs) : continuous_lyapunov_residual(A, X, Qs);
  if (!(residual <= options.residual_tolerance)) {
    std::ostringstream msg;
    msg << "relative residual " << residual << " exceeds the tolerance "
        << options.residual_tolerance << " (the equation is too ill-conditioned)";
    return make_error(where, msg.str());
  }
  return X;
}

}  // namespace

Result<Eigen::MatrixXd> solve_continuous_lyapunov(const Eigen::MatrixXd& A,
                                                  const Eigen::MatrixXd& Q,
                                                  const LyapunovOptions& options) {
  return solve_lyapunov(Kind::continuous, A, Q, options);
}

Result<Eigen::MatrixXd> solve_discrete_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                                                const LyapunovOptions& options) {
  return solve_lyapunov(Kind::discrete, A, Q, options);
}

Result<Eigen::MatrixXd> solve_continuous_lyapunov(const Eigen::MatrixXd& A,
                                                  const Eigen::MatrixXd& Q) {
  return solve_lyapunov(Kind::continuous, A, Q, LyapunovOptions{});
}

Result<std::optional<Eigen::MatrixXd>> solve_stable_continuous_lyapunov(const Eigen::MatrixXd& A,
                                                                        const Eigen::MatrixXd& Q) {
  bool stable = false;
  auto X = solve_lyapunov(Kind::continuous, A, Q, LyapunovOptions{}, &stable);
  if (!X)
    return X.error();
  if (!stable)
    return std::optional<Eigen::MatrixXd>{};
  return std::optional<Eigen::MatrixXd>{std::move(X).value()};
}

Result<Eigen::MatrixXd> solve_discrete_lyapunov(const Eigen::MatrixXd& A,
                                                const Eigen::MatrixXd& Q) {
  return solve_lyapunov(Kind::discrete, A, Q, LyapunovOptions{});
}

double continuous_lyapunov_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& X,
                                    const Eigen::MatrixXd& Q) {
  const double denom = 2.0 * A.norm() * X.norm() + Q.norm();
  const double num = (A * X + X * A.transpose() + Q).norm();
  return denom > 0.0 ? num / denom : num;
}

double discrete_lyapunov_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& X,
                                  const Eigen::MatrixXd& Q) {
  const double a = A.norm();
  const double denom = a * a * X.norm() + X.norm() + Q.norm();
  const double num = (A * X * A.transpose() - X + Q).norm();
  return denom > 0.0 ? num / denom : num;
}

Result<Eigen::MatrixXd> solve_sylvester(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::MatrixXd& C, double residual_tolerance) {
  const char* where = "solve_sylvester";
  if (A.rows() != A.cols() || B.rows() != B.cols() || C.rows() != A.rows() ||
      C.cols() != B.rows()) {
    return make_error(where, "shapes do not fit A X + X B = C (A " + std::to_string(A.rows()) +
                                 " x " + std::to_string(A.cols()) + ", B " +
                                 std::to_string(B.rows()) + " x " + std::to_string(B.cols()) +
                                 ", C " + std::to_string(C.rows()) + " x " +
                                 std::to_string(C.cols()) + ")");
  }
  if (!A.allFinite() || !B.allFinite() || !C.allFinite()) {
    return make_error(where, "an input has a NaN or infinite entry");
  }
  if (C.size() == 0)
    return Eigen::MatrixXd(C.rows(), C.cols());
  Result<Schur> sa = real_schur(A, where);
  if (!sa)
    return sa.error();
  Result<Schur> sb = real_schur(B, where);
  if (!sb)
    return sb.error();
  Eigen::MatrixXd Y = sa->U.transpose() * C * sb->U;
  double scale = 1.0;
  const auto m = static_cast<lapack_int>(A.rows());
  const auto k = static_cast<lapack_int>(B.rows());
  const lapack_int info = LAPACKE_dtrsyl(LAPACK_COL_MAJOR, 'N', 'N', 1, m, k, sa->T.data(), m,
                                         sb->T.data(), k, Y.data(), m, &scale);
  if (info < 0)
    return make_error(where, "dtrsyl argument error " + std::to_string(info));
  if (info == 1) {
    return make_error(where, "no unique solution: A and -B have (nearly) common eigenvalues");
  }
  if (scale != 1.0)
    Y /= scale;
  Eigen::MatrixXd X = sa->U * Y * sb->U.transpose();
  const double denom = (A.norm() + B.norm()) * X.norm() + C.norm();
  const double residual = (A * X + X * B - C).norm() / (denom > 0.0 ? denom : 1.0);
  if (!X.allFinite() || !(residual <= residual_tolerance)) {
    std::ostringstream msg;
    msg << "relative residual " << residual << " exceeds the tolerance " << residual_tolerance;
    return make_error(where, msg.str());
  }
  return X;
}

}  // namespace midaas::lti
