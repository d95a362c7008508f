#pragma once
// Surface activity of many partial sets G = G0 + K L on one base G0 (one target's search), each
// in O(n^2) plus one n x n LU instead of a Bartels-Stewart solve (ALGORITHM.md section 4
// "Speed", applied to the activity covariance of section 10).
//
// With M = (I + G D)^-1 G a rank-one change of G is a rank-one change of M,
//   M = M0 + k l,  k = E0 K / (1 + L D E0 K),  l = L - L D M0,  E0 = (I + G0 D)^-1,
// so in the loop of surface_activity.hpp only the plant block changes: with x = [plant; filter],
//   A = [[Ap0 - b cp', F0 - b cf'], [0, Af]],  B = [[Bp0 - b z], [Bf]],
// b = Bu k, [cp', cf'] = l C, z = l Z. The covariance blocks follow in turn: the filter's Pff is
// fixed; Ppf solves a Sylvester equation whose rank-one term leaves an nf x nf system; Ppp solves
// Ap0 P + P Ap0' + N - b u' - u b' = 0 with u = P cp. In the eigenbasis of the base's plant block
// Ap0 = X diag(lambda) Y (once per base) P~ = Y P Y^H is an elementwise product with the Cauchy
// matrix -1 / (lambda_i + conj lambda_j), so u~ = Y u solves one n x n system, and the actuator
// variances are quadratic forms in P~. Stability by inertia: the same equation with N = I (same
// system matrix) has a positive definite solution iff the plant block is Hurwitz. The filter
// stays out of the eigenbasis: a Dryden filter's double pole is defective.

#include <Eigen/Dense>

#include <optional>
#include <vector>

#include "adapt/envelope/surface_activity.hpp"
#include "adapt/synthesis/lqr/conjugate_pairs.hpp"
#include "platform/core/result.hpp"

namespace midaas::envelope {

class RankOneActivity {
 public:
  // activity must outlive the result. Unset when the fast path is not to be trusted on this base:
  // the plant block's eigenvectors conditioned worse than max_condition (non-normal), or poles
  // mirrored across the imaginary axis (no unique solution).
  static Result<std::optional<RankOneActivity>> create(const SurfaceActivity& activity,
                                                       const Eigen::MatrixXd& G0,
                                                       double max_condition);

  // What activity.evaluate(G0 + K L) gives, to roundoff.
  Result<std::vector<synthesis::SurfaceActivityFigure>> evaluate(const Eigen::VectorXd& K,
                                                                 const Eigen::RowVectorXd& L) const;

 private:
  const SurfaceActivity* activity_ = nullptr;
  Eigen::MatrixXd M0_, E0_;
  Eigen::Index np_ = 0;  // plant states of the quotient (the filter's follow)
  std::vector<Eigen::Index> partner_;
  synthesis::ConjugatePairs pairs_;
  Eigen::MatrixXcd cauchy_;          // -1 / (lambda_i + conj lambda_j)
  Eigen::MatrixXcd YBu_;             // Y Bu (plant rows)
  Eigen::MatrixXcd XtCp_;            // X^T Cp' (cp' X = (X^T cp)^T)
  Eigen::MatrixXcd YF0_;             // Y F0
  Eigen::MatrixXd Cf_;               // the sensors' filter columns
  Eigen::MatrixXd Rl_;               // Cf Pff + Z W Bf' (r' = l Rl)
  Eigen::MatrixXcd hZ_;              // Y Bp0 W Z' (h~ = hZ_ l')
  Eigen::MatrixXd ZWZt_;             // Z W Z'
  Eigen::MatrixXcd X0_;              // Y Ppf at b = 0: rows -(Y R0)_i H_i
  std::vector<Eigen::MatrixXcd> H_;  // (lambda_i I + Af')^-1
  Eigen::MatrixXcd P0_, S0_;         // Cauchy .* (Y Bp0 W Bp0' Y^H), Cauchy .* (Y Y^H)
  Eigen::MatrixXcd Xhe_;             // X^H e for each actuator row e (columns)
};

}  // namespace midaas::envelope
