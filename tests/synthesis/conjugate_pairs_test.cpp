// ConjugatePairs: the real forms the LQR fast path factorises (conjugate_pairs.hpp).
#include "adapt/synthesis/lqr/conjugate_pairs.hpp"

#include <gtest/gtest.h>

#include <complex>
#include <vector>

#include "adapt/synthesis/model/eigenbasis.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;

// Eigenbasis of a random real matrix: pairs and real eigenvalues mixed.
Eigenbasis random_basis(Eigen::Index n) {
  std::srand(7);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
  auto eb = compute_eigenbasis(A);
  EXPECT_TRUE(eb.ok());
  return eb.value();
}

Eigen::MatrixXcd unitary(const std::vector<Eigen::Index>& partner) {
  const Eigen::Index n = static_cast<Eigen::Index>(partner.size());
  Eigen::MatrixXcd U = Eigen::MatrixXcd::Zero(n, n);
  const double r = 1.0 / std::sqrt(2.0);
  for (Eigen::Index a = 0; a < n; ++a) {
    const Eigen::Index b = partner[static_cast<size_t>(a)];
    if (b == a) {
      U(a, a) = 1.0;
    } else if (b > a) {
      U(a, a) = r;
      U(a, b) = r;
      U(b, a) = cd(0.0, -r);
      U(b, b) = cd(0.0, r);
    }
  }
  return U;
}

TEST(ConjugatePairs, RealFormsAreTheUnitaryTransformAndRoundTrip) {
  const Eigenbasis eb = random_basis(9);
  int pairs = 0;
  for (size_t i = 0; i < eb.partner.size(); ++i)
    pairs += eb.partner[i] != static_cast<Eigen::Index>(i) ? 1 : 0;
  ASSERT_GT(pairs, 0);
  ASSERT_LT(pairs, 9);  // real eigenvalues too
  const ConjugatePairs cp(eb.partner);
  const Eigen::MatrixXcd U = unitary(eb.partner);
  // Structured data: z = (c X)' for a real c, M = Y N Y' for a real N.
  const Eigen::VectorXcd z = (Eigen::RowVectorXd::Random(9).cast<cd>() * eb.X).transpose();
  const Eigen::MatrixXcd M = eb.Y * Eigen::MatrixXd::Random(9, 9).cast<cd>() * eb.Y.transpose();
  const Eigen::VectorXcd Uz = U * z;
  EXPECT_LT(Uz.imag().norm(), 1e-12 * z.norm());
  EXPECT_LT((cp.to_real(z) - Uz.real()).norm(), 1e-12 * z.norm());
  EXPECT_LT((cp.from_real(cp.to_real(z)) - z).norm(), 1e-12 * z.norm());
  Eigen::MatrixXd R;
  cp.to_real(M, R);
  const Eigen::MatrixXcd UMU = U * M * U.adjoint();
  EXPECT_LT(UMU.imag().norm(), 1e-10 * M.norm());
  EXPECT_LT((R - UMU.real()).norm(), 1e-10 * M.norm());
  // The real solve of the real form equals the complex solve.
  const Eigen::VectorXcd u = M.partialPivLu().solve(z);
  const Eigen::VectorXd ur = R.partialPivLu().solve(cp.to_real(z));
  EXPECT_LT((cp.from_real(ur) - u).norm(), 1e-9 * u.norm());
}

// D_w products on a real form equal the real forms of the complex products with diag(w).
TEST(ConjugatePairs, DiagonalProductsOnTheRealFormAreTheRealFormsOfTheComplexProducts) {
  const Eigenbasis eb = random_basis(9);
  const ConjugatePairs cp(eb.partner);
  const Eigen::MatrixXcd M = eb.Y * Eigen::MatrixXd::Random(9, 9).cast<cd>() * eb.Y.transpose();
  // A pair-structured diagonal: w = (c X)' for a real c.
  const Eigen::VectorXcd w = (Eigen::RowVectorXd::Random(9).cast<cd>() * eb.X).transpose();
  Eigen::MatrixXd R, expected;
  cp.to_real(M, R);

  const Eigen::VectorXcd none;
  Eigen::MatrixXd rows;
  cp.scale(w, R, none, rows);
  cp.to_real(Eigen::MatrixXcd(w.asDiagonal() * M), expected);
  EXPECT_LT((rows - expected).norm(), 1e-10 * expected.norm());

  Eigen::MatrixXd cols;
  cp.scale(none, R, w, cols);
  cp.to_real(Eigen::MatrixXcd(M * w.asDiagonal()), expected);
  EXPECT_LT((cols - expected).norm(), 1e-10 * expected.norm());

  const Eigen::VectorXcd v = (Eigen::RowVectorXd::Random(9).cast<cd>() * eb.X).transpose();
  Eigen::MatrixXd both;
  cp.scale(w, R, v, both);
  cp.to_real(Eigen::MatrixXcd(w.asDiagonal() * M * v.asDiagonal()), expected);
  EXPECT_LT((both - expected).norm(), 1e-10 * expected.norm());

  Eigen::MatrixXd sum = R;
  cp.add_diagonal(w, sum);
  cp.to_real(Eigen::MatrixXcd(M + Eigen::MatrixXcd(w.asDiagonal())), expected);
  EXPECT_LT((sum - expected).norm(), 1e-10 * expected.norm());
}

}  // namespace
}  // namespace midaas::synthesis
