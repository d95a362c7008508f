// Nested closures equal the summed-gain closure, with D != 0 (ALGORITHM.md section 6).
#include <gtest/gtest.h>

#include <random>

#include "adapt/synthesis/design/synthesize.hpp"
#include "adapt/synthesis/model/closed_loop.hpp"
#include "synthetic_models.hpp"

namespace midaas::synthesis {
namespace {

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

TEST(CloseLoop, NestedEqualsSummedWithFeedThrough) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  ASSERT_GT(sys.D.norm(), 0.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0.0, 0.05);
  Eigen::MatrixXd G1(sys.B.cols(), sys.C.rows()), G2(sys.B.cols(), sys.C.rows());
  for (Eigen::Index i = 0; i < G1.size(); ++i) {
    G1.data()[i] = N(rng);
    G2.data()[i] = N(rng);
  }
  auto nested1 = close_loop(sys, G1);
  ASSERT_TRUE(nested1.ok());
  auto nested = close_loop(*nested1, G2);
  ASSERT_TRUE(nested.ok());
  auto summed = close_loop(sys, G1 + G2);
  ASSERT_TRUE(summed.ok());
  EXPECT_LT(rel(nested->A, summed->A), 1e-12);
  EXPECT_LT(rel(nested->B, summed->B), 1e-12);
  EXPECT_LT(rel(nested->C, summed->C), 1e-12);
  EXPECT_LT(rel(nested->D, summed->D), 1e-12);
  // The formulas themselves: E = (I + G D)^-1, A_cl = A - B E G C, C_cl = C - D E G C.
  const Eigen::MatrixXd E =
      (Eigen::MatrixXd::Identity(sys.B.cols(), sys.B.cols()) + G1 * sys.D).inverse();
  EXPECT_LT(rel(nested1->A, sys.A - sys.B * E * G1 * sys.C), 1e-13);
  EXPECT_LT(rel(nested1->C, sys.C - sys.D * E * G1 * sys.C), 1e-13);
  EXPECT_LT(rel(nested1->D, sys.D * E), 1e-13);
}

TEST(CloseLoop, SynthesisedModesNestToTheSummedGain) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  SynthesisOptions o;
  o.targets.frequencies_hz = {5.6, 8.0, 9.8};
  auto gains = synthesize(sys, o);
  ASSERT_TRUE(gains.ok()) << gains.error().message;
  ASSERT_EQ(gains->modes.size(), 3u);
  lti::StateSpace nested = sys;
  for (const ModeGain& m : gains->modes) {
    auto next = close_loop(nested, m.K * m.L);
    ASSERT_TRUE(next.ok());
    nested = next.value();
  }
  auto summed = close_loop(sys, gains->G);
  ASSERT_TRUE(summed.ok());
  EXPECT_LT(rel(nested.A, summed->A), 1e-12);
  EXPECT_LT(rel(nested.C, summed->C), 1e-12);
  // L_i D = 0 makes E = I: the feed-through never enters the blended loop.
  for (const ModeGain& m : gains->modes) {
    EXPECT_LT((m.L * sys.D).norm(), 1e-10 * m.L.norm() * sys.D.norm());
  }
}

TEST(CloseLoop, RejectsWrongGainShape) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  auto r = close_loop(sys, Eigen::MatrixXd::Zero(2, 2));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("gain must be 4x24"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace midaas::synthesis
