#pragma once
// Real form of the conjugate-pair structure of an eigenbasis of a real matrix. Vectors built from
// real data in that basis satisfy z_p(i) = conj(z_i) and matrices M_p(i)p(j) = conj(M_ij)
// (p = Eigenbasis::partner). The unitary U (per pair a < b = p(a): rows (1, 1)/sqrt2 and
// (-i, i)/sqrt2; 1 on a real eigenvalue) maps them to real vectors U z and real matrices U M U^H,
// so a complex solve or Cholesky of size n becomes a real one (a quarter of the flops).

#include <Eigen/Dense>
#include <vector>

namespace midaas::synthesis {

class ConjugatePairs {
 public:
  ConjugatePairs() = default;
  explicit ConjugatePairs(const std::vector<Eigen::Index>& partner);

  Eigen::VectorXd to_real(const Eigen::VectorXcd& z) const;    // U z
  Eigen::VectorXcd from_real(const Eigen::VectorXd& r) const;  // U^H r
  // U M U^H into R (n x n, resized).
  void to_real(const Eigen::MatrixXcd& M, Eigen::MatrixXd& R) const;

 private:
  std::vector<Eigen::Index> first_;  // for each block: its first index
  std::vector<bool> pair_;           // block is a conjugate pair (first_, first_ + 1)
  Eigen::Index n_ = 0;
};

}  // namespace midaas::synthesis
