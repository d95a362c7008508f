#include "adapt/synthesis/model/eigenbasis.hpp"

#include <lapacke.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace midaas::synthesis {

Result<Eigenbasis> compute_eigenbasis(const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  if (n != A.cols())
    return make_error("eigenbasis", "matrix is not square");
  if (!A.allFinite())
    return make_error("eigenbasis", "matrix has non-finite entries");
  Eigenbasis out;
  if (n == 0)
    return out;
  Eigen::MatrixXd a = A;  // column major, overwritten
  Eigen::VectorXd wr(n), wi(n), scale(n), rconde(n), rcondv(n);
  Eigen::MatrixXd vr(n, n);
  double vl_dummy = 0.0;
  lapack_int ilo = 0, ihi = 0;
  double abnrm = 0.0;
  const lapack_int nn = static_cast<lapack_int>(n);
  const lapack_int info = LAPACKE_dgeevx(LAPACK_COL_MAJOR, 'B', 'N', 'V', 'N', nn, a.data(), nn,
                                         wr.data(), wi.data(), &vl_dummy, 1, vr.data(), nn, &ilo,
                                         &ihi, scale.data(), &abnrm, rconde.data(), rcondv.data());
  if (info != 0) {
    return make_error("eigenbasis", "LAPACK dgeevx failed (info " + std::to_string(info) + ")");
  }
  out.lambda.resize(n);
  out.X.resize(n, n);
  out.partner.assign(static_cast<size_t>(n), 0);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (wi(j) == 0.0) {
      out.lambda(j) = {wr(j), 0.0};
      out.X.col(j) = vr.col(j).cast<std::complex<double>>();
      out.partner[static_cast<size_t>(j)] = j;
    } else if (wi(j) > 0.0 && j + 1 < n) {
      out.lambda(j) = {wr(j), wi(j)};
      out.lambda(j + 1) = {wr(j + 1), wi(j + 1)};
      for (Eigen::Index i = 0; i < n; ++i) {
        out.X(i, j) = {vr(i, j), vr(i, j + 1)};
        out.X(i, j + 1) = {vr(i, j), -vr(i, j + 1)};
      }
      out.partner[static_cast<size_t>(j)] = j + 1;
      out.partner[static_cast<size_t>(j + 1)] = j;
      ++j;
    } else {
      return make_error("eigenbasis", "unexpected eigenvalue ordering from dgeevx");
    }
  }
  // X = vr T with T = [1 1; i -i] on each pair, so Y = T^-1 vr^-1: one real inversion (a quarter
  // of the complex flops) and rows of a pair exactly conjugate.
  const Eigen::MatrixXd Z = Eigen::PartialPivLU<Eigen::MatrixXd>(vr).inverse();
  out.Y.resize(n, n);
  const std::complex<double> half_i{0.0, 0.5};
  for (Eigen::Index j = 0; j < n; ++j) {
    if (out.partner[static_cast<size_t>(j)] == j) {
      out.Y.row(j) = Z.row(j).cast<std::complex<double>>();
    } else {
      out.Y.row(j) = 0.5 * Z.row(j).cast<std::complex<double>>() - half_i * Z.row(j + 1);
      out.Y.row(j + 1) = out.Y.row(j).conjugate();
      ++j;
    }
  }
  if (!out.Y.allFinite())
    return make_error("eigenbasis", "eigenvector matrix is singular");
  out.condition = out.X.norm() * out.Y.norm() / static_cast<double>(n);
  return out;
}

Result<Eigen::VectorXcd> eigenvalues_of(const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  if (n != A.cols())
    return make_error("eigenvalues", "matrix is not square");
  if (!A.allFinite())
    return make_error("eigenvalues", "matrix has non-finite entries");
  Eigen::MatrixXd a = A;  // column major, overwritten
  Eigen::VectorXd wr(n), wi(n);
  double v_dummy = 0.0;
  const lapack_int nn = static_cast<lapack_int>(n);
  const lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', nn, a.data(), std::max(nn, 1),
                                        wr.data(), wi.data(), &v_dummy, 1, &v_dummy, 1);
  if (info != 0)
    return make_error("eigenvalues", "LAPACK dgeev failed (info " + std::to_string(info) + ")");
  Eigen::VectorXcd out(n);
  for (Eigen::Index i = 0; i < n; ++i)
    out(i) = {wr(i), wi(i)};
  return out;
}

double spectral_abscissa(const Eigen::VectorXcd& lambda) {
  double a = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    a = std::max(a, lambda(i).real());
  return a;
}

}  // namespace midaas::synthesis
