#pragma once
// Real form of the conjugate-pair structure of an eigenbasis of a real matrix. Vectors built from
// real data in that basis satisfy z_p(i) = conj(z_i) and matrices M_p(i)p(j) = conj(M_ij)
// (p = Eigenbasis::partner). The unitary U (per pair a < b = p(a): rows (1, 1)/sqrt2 and
// (-i, i)/sqrt2; 1 on a real eigenvalue) maps them to real vectors U z and real matrices U M U^H,
// so a complex solve or Cholesky of size n becomes a real one (a quarter of the flops).

#include <Eigen/Dense>
#include <complex>
#include <numbers>
#include <vector>

namespace midaas::synthesis {

class ConjugatePairs {
 public:
  ConjugatePairs() = default;
  explicit ConjugatePairs(const std::vector<Eigen::Index>& partner);

  Eigen::VectorXd to_real(const Eigen::VectorXcd& z) const;    // U z
  Eigen::VectorXcd from_real(const Eigen::VectorXd& r) const;  // U^H r
  // U M U^H into R (n x n, resized), M given by its entries entry(i, j) (only the first row of
  // each pair is read).
  template <class Entry>
  void to_real(const Entry& entry, Eigen::MatrixXd& R) const;
  void to_real(const Eigen::MatrixXcd& M, Eigen::MatrixXd& R) const {
    to_real([&M](Eigen::Index i, Eigen::Index j) { return M(i, j); }, R);
  }
  // Products with the real form D_w = U diag(w) U^H of a pair-structured diagonal (per pair the
  // block [[Re w, -Im w], [Im w, Re w]], Re w on a real eigenvalue): the real form of
  // diag(x) M diag(y) is D_x (U M U^H) D_y, O(n^2) real work on a real form computed once.
  // out <- D_x R D_y in one pass over R (x or y empty: no scaling on that side); out is resized
  // and must not be R.
  void scale(const Eigen::VectorXcd& x, const Eigen::MatrixXd& R, const Eigen::VectorXcd& y,
             Eigen::MatrixXd& out) const;
  void add_diagonal(const Eigen::VectorXcd& w, Eigen::MatrixXd& R) const;  // R <- R + D_w

 private:
  std::vector<Eigen::Index> first_;  // for each block: its first index
  std::vector<char> pair_;           // block is a conjugate pair (first_, first_ + 1); not
                                     // vector<bool>: read per entry in the fast path
  Eigen::Index n_ = 0;
};

template <class Entry>
void ConjugatePairs::to_real(const Entry& entry, Eigen::MatrixXd& R) const {
  R.resize(n_, n_);
  // Block (I, J) of U M U^H from the rows a (pair: a, a + 1) and columns c (pair: c, c + 1) of M;
  // only the first row and column of a pair are needed (the second are their conjugates).
  for (size_t kc = 0; kc < first_.size(); ++kc) {
    const Eigen::Index c = first_[kc];
    for (size_t kr = 0; kr < first_.size(); ++kr) {
      const Eigen::Index a = first_[kr];
      if (!pair_[kr] && !pair_[kc]) {
        R(a, c) = entry(a, c).real();
      } else if (pair_[kr] && !pair_[kc]) {
        // U rows on (M_ac, conj M_ac): sqrt2 (Re, Im).
        const std::complex<double> x = entry(a, c);
        R(a, c) = std::numbers::sqrt2 * x.real();
        R(a + 1, c) = std::numbers::sqrt2 * x.imag();
      } else if (!pair_[kr] && pair_[kc]) {
        // U^H columns on (M_ac, conj M_ac): sqrt2 (Re, -Im).
        const std::complex<double> x = entry(a, c);
        R(a, c) = std::numbers::sqrt2 * x.real();
        R(a, c + 1) = -std::numbers::sqrt2 * x.imag();
      } else {
        // M block [[x, y], [conj y, conj x]], x = M_ac, y = M_a,c+1.
        const std::complex<double> x = entry(a, c), y = entry(a, c + 1);
        R(a, c) = x.real() + y.real();
        R(a, c + 1) = y.imag() - x.imag();
        R(a + 1, c) = x.imag() + y.imag();
        R(a + 1, c + 1) = x.real() - y.real();
      }
    }
  }
}

}  // namespace midaas::synthesis
