#include "adapt/synthesis/lqr/conjugate_pairs.hpp"

#include <numbers>

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;
constexpr double kInvRoot2 = 1.0 / std::numbers::sqrt2;

}  // namespace

ConjugatePairs::ConjugatePairs(const std::vector<Eigen::Index>& partner)
    : n_(static_cast<Eigen::Index>(partner.size())) {
  for (Eigen::Index i = 0; i < n_; ++i) {
    const Eigen::Index p = partner[static_cast<size_t>(i)];
    if (p < i)
      continue;
    first_.push_back(i);
    pair_.push_back(p != i);
  }
}

Eigen::VectorXd ConjugatePairs::to_real(const Eigen::VectorXcd& z) const {
  Eigen::VectorXd r(n_);
  for (size_t k = 0; k < first_.size(); ++k) {
    const Eigen::Index a = first_[k];
    if (pair_[k]) {
      r(a) = std::numbers::sqrt2 * z(a).real();
      r(a + 1) = std::numbers::sqrt2 * z(a).imag();
    } else {
      r(a) = z(a).real();
    }
  }
  return r;
}

Eigen::VectorXcd ConjugatePairs::from_real(const Eigen::VectorXd& r) const {
  Eigen::VectorXcd z(n_);
  for (size_t k = 0; k < first_.size(); ++k) {
    const Eigen::Index a = first_[k];
    if (pair_[k]) {
      z(a) = kInvRoot2 * cd(r(a), r(a + 1));
      z(a + 1) = std::conj(z(a));
    } else {
      z(a) = r(a);
    }
  }
  return z;
}

void ConjugatePairs::scale_rows(const Eigen::VectorXcd& w, Eigen::MatrixXd& R) const {
  // Column by column (contiguous in column-major storage).
  for (Eigen::Index j = 0; j < R.cols(); ++j) {
    double* col = R.col(j).data();
    for (size_t k = 0; k < first_.size(); ++k) {
      const Eigen::Index a = first_[k];
      const double c = w(a).real();
      if (!pair_[k]) {
        col[a] *= c;
        continue;
      }
      const double s = w(a).imag(), x = col[a], y = col[a + 1];
      col[a] = c * x - s * y;
      col[a + 1] = s * x + c * y;
    }
  }
}

void ConjugatePairs::scale_cols(const Eigen::VectorXcd& w, Eigen::MatrixXd& R) const {
  const Eigen::Index m = R.rows();
  for (size_t k = 0; k < first_.size(); ++k) {
    const Eigen::Index a = first_[k];
    const double c = w(a).real();
    double* x = R.col(a).data();
    if (!pair_[k]) {
      for (Eigen::Index i = 0; i < m; ++i)
        x[i] *= c;
      continue;
    }
    const double s = w(a).imag();
    double* y = R.col(a + 1).data();
    for (Eigen::Index i = 0; i < m; ++i) {
      const double xi = x[i], yi = y[i];
      x[i] = c * xi + s * yi;
      y[i] = c * yi - s * xi;
    }
  }
}

void ConjugatePairs::add_diagonal(const Eigen::VectorXcd& w, Eigen::MatrixXd& R) const {
  for (size_t k = 0; k < first_.size(); ++k) {
    const Eigen::Index a = first_[k];
    R(a, a) += w(a).real();
    if (!pair_[k])
      continue;
    R(a, a + 1) -= w(a).imag();
    R(a + 1, a) += w(a).imag();
    R(a + 1, a + 1) += w(a).real();
  }
}

}  // namespace midaas::synthesis
