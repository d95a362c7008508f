// Output blend and alpha (ALGORITHM.md sections 2-3).
#include <gtest/gtest.h>

#include <complex>

#include "adapt/synthesis/blend/output_blend.hpp"
#include "adapt/synthesis/model/eigenbasis.hpp"
#include "adapt/synthesis/model/rigid_body.hpp"
#include "synthetic_models.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;

struct ModeData {
  lti::StateSpace sys;
  RigidBodySplit split;
  Eigenbasis basis;  // of W'AW
  Eigen::Index k = 0;
  Eigen::RowVectorXcd y_full;  // left eigenvector in full coordinates
  Eigen::MatrixXd Br;
};

ModeData mode_data(const lti::StateSpace& sys, double hz) {
  ModeData d;
  d.sys = sys;
  d.split = split_rigid_body(sys.A, 2.0 * std::numbers::pi).value();
  const Eigen::MatrixXd Ar = d.split.W.transpose() * sys.A * d.split.W;
  d.Br = d.split.W.transpose() * sys.B.leftCols(3);
  d.basis = compute_eigenbasis(Ar).value();
  double best = 1e300;
  for (Eigen::Index i = 0; i < d.basis.lambda.size(); ++i) {
    const double dist = std::abs(d.basis.lambda(i) - cd(0, 2 * std::numbers::pi * hz));
    if (d.basis.lambda(i).imag() > 0 && dist < best) {
      best = dist;
      d.k = i;
    }
  }
  d.y_full = d.basis.Y.row(d.k) * d.split.W.transpose().cast<cd>();
  return d;
}

// Normalised blend for a given left eigenvector and input blend.
Eigen::RowVectorXd blend_for(const OutputBlend& blend, const Eigen::MatrixXd& C,
                             const Eigen::RowVectorXcd& y, const Eigen::RowVectorXcd& yB, cd pole,
                             const Eigen::VectorXd& K) {
  const cd yb = (yB * K.cast<cd>()).value();
  const cd alpha = alpha_zero_at_origin(pole, yb);
  const Eigen::RowVectorXd L = blend.fit((alpha * y).real());
  return L / (L * C).norm();
}

TEST(OutputBlend, AlphaMakesBlendInvariantToEigenvectorScaling) {
  const auto d = mode_data(test::make_aeroelastic_model({}), 8.0);
  auto blend = OutputBlend::create(d.sys.C, d.sys.D.leftCols(3), d.split.V, 1e-10);
  ASSERT_TRUE(blend.ok()) << blend.error().message;
  const Eigen::VectorXd K = Eigen::Vector3d(0.3, -0.8, 0.5);
  const Eigen::RowVectorXcd yW = d.basis.Y.row(d.k);
  const Eigen::RowVectorXd L1 =
      blend_for(*blend, d.sys.C, d.y_full, yW * d.Br, d.basis.lambda(d.k), K);
  for (cd gamma : {cd(-3.0, 0.0), cd(0.0, 2.0), cd(1e-3, -7.0), cd(-1.5, 4.2)}) {
    const Eigen::RowVectorXd L2 =
        blend_for(*blend, d.sys.C, gamma * d.y_full, gamma * yW * d.Br, d.basis.lambda(d.k), K);
    EXPECT_LT((L2 - L1).norm(), 1e-10 * L1.norm()) << "gamma " << gamma;
  }
  // Printed alpha without the conjugate (j p y B K) is NOT invariant: it rotates with gamma.
  const cd gamma{0.0, 1.0};
  const cd yb = (yW * d.Br * K.cast<cd>()).value();
  const cd printed1 = cd(0, 1) * d.basis.lambda(d.k) * yb;
  const cd printed2 = cd(0, 1) * d.basis.lambda(d.k) * gamma * yb;
  const Eigen::RowVectorXd P1 = blend->fit((printed1 * d.y_full).real());
  const Eigen::RowVectorXd P2 = blend->fit((printed2 * gamma * d.y_full).real());
  EXPECT_GT((P1 / (P1 * d.sys.C).norm() - P2 / (P2 * d.sys.C).norm()).norm(), 1e-3);
}

TEST(OutputBlend, ConstraintsHoldAndBlendIsNormalised) {
  const auto d = mode_data(test::make_aeroelastic_model({}), 5.6);
  const Eigen::MatrixXd D = d.sys.D.leftCols(3);
  auto blend = OutputBlend::create(d.sys.C, D, d.split.V, 1e-10);
  ASSERT_TRUE(blend.ok());
  const Eigen::RowVectorXd L = blend->fit(d.y_full.real());
  const double scale = L.norm() * d.sys.C.norm();
  EXPECT_LT((L * D).norm(), 1e-12 * scale);
  EXPECT_LT((L * d.sys.C * d.split.V).norm(), 1e-12 * scale);
  const Eigen::RowVectorXd Ln = L / (L * d.sys.C).norm();
  EXPECT_NEAR((Ln * d.sys.C).norm(), 1.0, 1e-14);
}

TEST(OutputBlend, ZeroAtOriginWithPerfectIsolation) {
  // Full-state sensors without feed-through: L C = Re(alpha y) exactly, and the blended loop
  // L C (sI - A)^-1 B K must vanish at s = 0 (evaluated on the non-rigid part, as V is removed).
  test::SyntheticSpec spec;
  spec.accelerometers = false;
  lti::StateSpace sys = test::make_aeroelastic_model(spec);
  const Eigen::Index n = sys.A.rows();
  sys.C = Eigen::MatrixXd::Identity(n, n);
  sys.D = Eigen::MatrixXd::Zero(n, sys.B.cols());
  const auto d = mode_data(sys, 9.8);
  auto blend = OutputBlend::create(sys.C, sys.D.leftCols(3), d.split.V, 1e-12);
  ASSERT_TRUE(blend.ok());
  const Eigen::VectorXd K = Eigen::Vector3d(0.2, 0.9, -0.4);
  const Eigen::RowVectorXcd yW = d.basis.Y.row(d.k);
  const cd pole = d.basis.lambda(d.k);
  const Eigen::RowVectorXd L = blend_for(*blend, sys.C, d.y_full, yW * d.Br, pole, K);
  // Perfect isolation: L C is parallel to Re(alpha y).
  const cd alpha = alpha_zero_at_origin(pole, (yW * d.Br * K.cast<cd>()).value());
  const Eigen::RowVectorXd w = (alpha * d.y_full).real();
  EXPECT_LT((L * sys.C - w / w.norm()).norm(), 1e-10);
  const Eigen::MatrixXd Ar = d.split.W.transpose() * sys.A * d.split.W;
  const Eigen::RowVectorXd c = L * sys.C * d.split.W;
  const Eigen::VectorXd b = d.Br * K;
  const double dc = -(c * Ar.partialPivLu().solve(b)).value();
  const cd s = cd(0.0, std::abs(pole));
  const cd at_mode =
      (c.cast<cd>() * (s * Eigen::MatrixXcd::Identity(Ar.rows(), Ar.rows()) - Ar.cast<cd>())
                          .partialPivLu()
                          .solve(b.cast<cd>()))
          .value();
  EXPECT_LT(std::abs(dc), 1e-9 * std::abs(at_mode));
  // The same blend built with the printed alpha (no conjugate) has a DC gain.
  const cd printed = cd(0, 1) * pole * (yW * d.Br * K.cast<cd>()).value();
  const Eigen::RowVectorXd Lp = blend->fit((printed * d.y_full).real());
  const Eigen::RowVectorXd cp = Lp * sys.C * d.split.W / (Lp * sys.C).norm();
  const double dcp = -(cp * Ar.partialPivLu().solve(b)).value();
  EXPECT_GT(std::abs(dcp), 1e-4 * std::abs(at_mode));
}

TEST(OutputBlend, ExactDcAlphaKeepsSign) {
  const cd ref = alpha_zero_at_origin({-0.5, 50.0}, {0.3, -0.7});
  const cd a = alpha_exact_dc(2.0, -1.0, ref);
  EXPECT_NEAR(std::abs(a), 1.0, 1e-15);
  EXPECT_GT((a * std::conj(ref)).real(), 0.0);
  // DC of the combined blend: Re(a) g_r - Im(a) g_i = 0.
  EXPECT_NEAR(a.real() * 2.0 - a.imag() * -1.0, 0.0, 1e-15);
}

// Weighted leakage sum_j |y_j B|^2 |c x_j|^2 over the non-rigid modes other than k and partner.
double leakage(const Eigen::RowVectorXd& LC, const Eigen::MatrixXcd& X, const Eigen::VectorXd& w,
               Eigen::Index k, Eigen::Index partner) {
  const Eigen::RowVectorXcd cx = LC.cast<cd>() * X;
  double s = 0.0;
  for (Eigen::Index j = 0; j < cx.size(); ++j) {
    if (j != k && j != partner)
      s += w(j) * w(j) * std::norm(cx(j));
  }
  return s;
}

TEST(OutputBlend, ModalFilterFixesTheTargetAndLeaksLeast) {
  // Few sensors: the least-squares fit cannot isolate the 8 Hz mode.
  test::SyntheticSpec spec;
  spec.sensors = 16;
  const auto d = mode_data(test::make_aeroelastic_model(spec), 8.0);
  const Eigen::MatrixXd D = d.sys.D;
  auto blend = OutputBlend::create(d.sys.C, D, d.split.V, 1e-10);
  ASSERT_TRUE(blend.ok()) << blend.error().message;
  const Eigen::MatrixXcd X = d.split.W.cast<cd>() * d.basis.X;
  const Eigen::VectorXd w = (d.basis.Y * d.Br.cast<cd>()).rowwise().norm();
  const Eigen::Index partner = d.basis.partner[size_t(d.k)];
  auto pair = blend->isolate(X, d.k, partner, w, 1e-12);
  ASSERT_TRUE(pair.ok()) << pair.error().message;
  for (const Eigen::RowVectorXd* L : {&pair->for_one, &pair->for_j}) {
    const double scale = L->norm() * d.sys.C.norm();
    EXPECT_LT((*L * D).norm(), 1e-10 * scale);
    EXPECT_LT((*L * d.sys.C * d.split.V).norm(), 1e-10 * scale);
  }
  // Target content: alpha = a + j b gives L C x_k = alpha / 2.
  const cd one = ((pair->for_one * d.sys.C).cast<cd>() * X.col(d.k)).value();
  const cd jay = ((pair->for_j * d.sys.C).cast<cd>() * X.col(d.k)).value();
  EXPECT_LT(std::abs(one - 0.5), 1e-9);
  EXPECT_LT(std::abs(jay - cd(0.0, 0.5)), 1e-9);
  // A competitor with the same target content, built from the least-squares fits of Re y and
  // Im y (c = a Re-fit - b Im-fit, (a, b) solving c x_k = 1/2), leaks at least as much.
  const Eigen::RowVectorXd Fr = blend->fit(d.y_full.real()) * d.sys.C;
  const Eigen::RowVectorXd Fi = blend->fit(d.y_full.imag()) * d.sys.C;
  const cd gr = (Fr.cast<cd>() * X.col(d.k)).value(), gi = (Fi.cast<cd>() * X.col(d.k)).value();
  Eigen::Matrix2d M;
  M << gr.real(), -gi.real(), gr.imag(), -gi.imag();
  const Eigen::Vector2d ab = M.fullPivLu().solve(Eigen::Vector2d(0.5, 0.0));
  const Eigen::RowVectorXd competitor = ab(0) * Fr - ab(1) * Fi;
  ASSERT_LT(std::abs((competitor.cast<cd>() * X.col(d.k)).value() - 0.5), 1e-9);
  const Eigen::RowVectorXd mine_LC = pair->for_one * d.sys.C;
  const double mine = leakage(mine_LC, X, w, d.k, partner);
  const double theirs = leakage(competitor, X, w, d.k, partner);
  EXPECT_LT(mine, theirs) << "modal filter " << mine << ", fit " << theirs;
  // Minimum along the feasible line through both (same target content everywhere on it).
  for (double eps : {-0.5, -0.01, 0.01, 0.5}) {
    const Eigen::RowVectorXd mix = mine_LC + eps * (competitor - mine_LC);
    EXPECT_GE(leakage(mix, X, w, d.k, partner), mine * (1.0 - 1e-9)) << "eps " << eps;
  }
}

TEST(OutputBlend, RejectsWhenConstraintsUseEverySensor) {
  const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(2, 4);
  const Eigen::MatrixXd D = Eigen::MatrixXd::Identity(2, 2);
  auto blend = OutputBlend::create(C, D, Eigen::MatrixXd::Zero(4, 0), 1e-10);
  ASSERT_FALSE(blend.ok());
  EXPECT_NE(blend.error().message.find("no sensor combination"), std::string::npos);
}

}  // namespace
}  // namespace midaas::synthesis
