#include "adapt/synthesis/conjugate_pairs.hpp"

#include <cmath>

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;
const double kRoot2 = std::sqrt(2.0);
const double kInvRoot2 = 1.0 / std::sqrt(2.0);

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
      r(a) = kRoot2 * z(a).real();
      r(a + 1) = kRoot2 * z(a).imag();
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

void ConjugatePairs::to_real(const Eigen::MatrixXcd& M, Eigen::MatrixXd& R) const {
  R.resize(n_, n_);
  // Block (I, J) of U M U^H from the rows a (pair: a, a + 1) and columns c (pair: c, c + 1) of M;
  // only the first row and column of a pair are needed (the second are their conjugates).
  for (size_t kc = 0; kc < first_.size(); ++kc) {
    const Eigen::Index c = first_[kc];
    for (size_t kr = 0; kr < first_.size(); ++kr) {
      const Eigen::Index a = first_[kr];
      if (!pair_[kr] && !pair_[kc]) {
        R(a, c) = M(a, c).real();
      } else if (pair_[kr] && !pair_[kc]) {
        // U rows on (M_ac, conj M_ac): sqrt2 (Re, Im).
        R(a, c) = kRoot2 * M(a, c).real();
        R(a + 1, c) = kRoot2 * M(a, c).imag();
      } else if (!pair_[kr] && pair_[kc]) {
        // U^H columns on (M_ac, conj M_ac): sqrt2 (Re, -Im).
        R(a, c) = kRoot2 * M(a, c).real();
        R(a, c + 1) = -kRoot2 * M(a, c).imag();
      } else {
        // M block [[x, y], [conj y, conj x]], x = M_ac, y = M_a,c+1.
        const cd x = M(a, c), y = M(a, c + 1);
        R(a, c) = x.real() + y.real();
        R(a, c + 1) = y.imag() - x.imag();
        R(a + 1, c) = x.imag() + y.imag();
        R(a + 1, c + 1) = x.real() - y.real();
      }
    }
  }
}

}  // namespace midaas::synthesis
