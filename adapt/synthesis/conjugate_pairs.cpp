#include "adapt/synthesis/conjugate_pairs.hpp"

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

}  // namespace midaas::synthesis
