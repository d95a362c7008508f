// Output-feedback LQR: eigenbasis fast path against Bartels-Stewart, necessary conditions at the
// optimum, flutter start by shift continuation.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "adapt/synthesis/lqr/descent.hpp"
#include "adapt/synthesis/lqr/output_feedback_lqr.hpp"
#include "adapt/synthesis/lqr/output_feedback_problem.hpp"
#include "adapt/synthesis/model/rigid_body.hpp"
#include "synthetic_models.hpp"

namespace midaas::synthesis {
namespace {

struct Reduced {
  Eigen::MatrixXd A, B;
  Eigen::RowVectorXd c;
};

Reduced reduced(const test::SyntheticSpec& spec) {
  const lti::StateSpace sys = test::make_aeroelastic_model(spec);
  const auto split = split_rigid_body(sys.A, 2.0 * std::numbers::pi).value();
  Reduced r;
  r.A = split.W.transpose() * sys.A * split.W;
  r.B = split.W.transpose() * sys.B.leftCols(3);
  r.c = sys.C.row(2) * split.W;
  r.c /= r.c.norm();
  return r;
}

TEST(OutputFeedbackLqr, FastPathAgreesWithBartelsStewart) {
  for (unsigned seed : {1u, 2u, 3u}) {
    test::SyntheticSpec spec;
    spec.seed = seed;
    const Reduced r = reduced(spec);
    auto lqr = OutputFeedbackLqr::create(r.A, r.B, LqrOptions{});
    ASSERT_TRUE(lqr.ok());
    ASSERT_EQ(lqr->path(), LyapunovPath::eigenbasis) << "condition " << lqr->basis().condition;
    std::mt19937 rng(seed);
    std::normal_distribution<double> N(0.0, 1.0);
    for (double scale : {0.0, 1e-3, 1e-2}) {
      const Eigen::VectorXd K = scale * Eigen::Vector3d(N(rng), N(rng), N(rng));
      for (double shift : {0.0, -0.5}) {
        const CostEvaluation fast = lqr->evaluate(r.c, K, 0.7, LyapunovPath::eigenbasis, shift);
        const CostEvaluation bs = lqr->evaluate(r.c, K, 0.7, LyapunovPath::bartels_stewart, shift);
        ASSERT_EQ(fast.stable, bs.stable) << "seed " << seed << " scale " << scale;
        if (!bs.stable)
          continue;
        EXPECT_NEAR(fast.cost, bs.cost, 1e-9 * bs.cost);
        EXPECT_LT((fast.gradient - bs.gradient).norm(), 1e-7 * bs.gradient.norm() + 1e-12);
        EXPECT_LT((fast.direction - bs.direction).norm(), 1e-7 * bs.direction.norm() + 1e-12);
      }
    }
  }
}

TEST(OutputFeedbackLqr, FastPathDetectsInstability) {
  const Reduced r = reduced({});
  auto lqr = OutputFeedbackLqr::create(r.A, r.B, LqrOptions{});
  ASSERT_TRUE(lqr.ok());
  // A large gain along the worst direction destabilises; both paths must say so.
  bool found = false;
  const std::vector<Eigen::Vector3d> dirs{{1.0, -1.0, 1.0}, {-1.0, 1.0, -1.0}, {1.0, 0.0, 0.0},
                                          {-1.0, 0.0, 0.0}, {0.0, 1.0, 0.0},   {0.0, -1.0, 0.0}};
  for (size_t k = 0; k < dirs.size() * 13 && !found; ++k) {
    const double g = std::pow(3.0, static_cast<double>(k % 13));
    const Eigen::VectorXd K = g * dirs[k / 13];
    const Eigen::MatrixXd Ac = r.A - r.B * K * r.c;
    const bool stable = Ac.eigenvalues().real().maxCoeff() < 0.0;
    const CostEvaluation e = lqr->evaluate(r.c, K, 1.0, LyapunovPath::eigenbasis);
    EXPECT_EQ(e.stable, stable) << "gain " << g;
    found = !stable;
  }
  EXPECT_TRUE(found);
}

TEST(OutputFeedbackLqr, OptimumSatisfiesNecessaryConditions) {
  const Reduced r = reduced({});
  auto lqr = OutputFeedbackLqr::create(r.A, r.B, LqrOptions{});
  ASSERT_TRUE(lqr.ok());
  auto sol = lqr->solve(r.c, 0.05);
  ASSERT_TRUE(sol.ok()) << sol.error().message;
  EXPECT_TRUE(sol->converged) << sol->message;
  const CostEvaluation bs = lqr->evaluate(r.c, sol->K, 0.05, LyapunovPath::bartels_stewart);
  ASSERT_TRUE(bs.stable);
  // K = R^-1 B'PSc'(cSc')^-1 at the optimum: the Moerder-Calise step vanishes.
  EXPECT_LT(bs.direction.norm(), 1e-7 * sol->K.norm());
  EXPECT_GT(sol->K.norm(), 0.0);
  // And it beats nearby gains.
  for (int i = 0; i < 3; ++i) {
    Eigen::VectorXd K = sol->K;
    K(i) *= 1.01;
    EXPECT_GT(lqr->evaluate(r.c, K, 0.05, LyapunovPath::eigenbasis).cost, sol->cost);
  }
}

TEST(OutputFeedbackLqr, FlutterModeStabilisedByShiftContinuation) {
  test::SyntheticSpec spec;
  spec.modes[1].zeta = -0.03;  // 8 Hz mode unstable: flutter
  const lti::StateSpace sys = test::make_aeroelastic_model(spec);
  const auto split = split_rigid_body(sys.A, 2.0 * std::numbers::pi).value();
  const Eigen::MatrixXd A = split.W.transpose() * sys.A * split.W;
  const Eigen::MatrixXd B = split.W.transpose() * sys.B.leftCols(3);
  ASSERT_GT(A.eigenvalues().real().maxCoeff(), 0.0);
  Eigen::RowVectorXd c = sys.C.row(0) * split.W;
  c /= c.norm();
  auto lqr = OutputFeedbackLqr::create(A, B, LqrOptions{});
  ASSERT_TRUE(lqr.ok());
  auto sol = lqr->solve(c, 1e-3);
  ASSERT_TRUE(sol.ok()) << sol.error().message;
  EXPECT_GT(sol->shift_steps, 0);
  const Eigen::MatrixXd Ac = A - B * sol->K * c;
  EXPECT_LT(Ac.eigenvalues().real().maxCoeff(), 0.0);
}

TEST(OutputFeedbackProblem, DenseShiftContinuationStabilisesUnstablePlant) {
  // Unstable double pole pair, full measurement: K = 0 is not a start.
  Eigen::MatrixXd A(2, 2);
  A << 0.3, 1.0, -1.0, 0.3;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2, 2);
  auto p = OutputFeedbackProblem::from_lqr(A, I, I, I, I, I);
  ASSERT_TRUE(p.ok());
  auto sol = solve_output_feedback(*p, {});
  ASSERT_TRUE(sol.ok()) << sol.error().message;
  EXPECT_GT(sol->shift_steps, 0);
  // Full-state feedback: the optimum is the Riccati gain K = B'P with A'P + PA - PP + I = 0.
  // For this A (normal, A + A' = 0.6 I) P = (0.3 + sqrt(1.09)) I.
  EXPECT_NEAR(sol->K(0, 0), 0.3 + std::sqrt(1.09), 1e-7);
  EXPECT_NEAR(sol->K(0, 1), 0.0, 1e-7);
  EXPECT_NEAR(sol->cost, 2.0 * (0.3 + std::sqrt(1.09)), 1e-7);
}

// The "step no longer shrinking at the cost resolution" stop compares consecutive steps at the
// resolution only: a resolved step in between starts the comparison afresh, so a later, larger
// step at the resolution is taken and the descent goes on to step_tolerance.
TEST(OutputFeedbackLqr, DescentAtResolutionComparesOnlyConsecutiveSteps) {
  auto eval = [](double cost, double gradient, double direction) {
    CostEvaluation e;
    e.stable = true;
    e.cost = cost;
    e.gradient = Eigen::MatrixXd::Constant(1, 1, gradient);
    e.direction = Eigen::MatrixXd::Constant(1, 1, direction);
    return e;
  };
  // Each evaluation is the trial of one iteration and then its successor's current point:
  // at the resolution (slope -1e-15), resolved (slope -1e-4), at the resolution with a step twice
  // the first one, then the necessary conditions (zero step).
  const std::vector<CostEvaluation> script = {eval(1.0, 1e-12, -1e-3), eval(1.0, 1.0, -1e-4),
                                              eval(1.0 - 1e-4, 1e-12, -2e-3),
                                              eval(1.0 - 1e-4, 1e-12, 0.0)};
  size_t calls = 0;
  const CostFunction cost = [&](const Eigen::MatrixXd&) {
    return script[std::min(calls++, script.size() - 1)];
  };
  DescentOptions o;
  o.quadratic_refinement = false;
  o.quasi_newton = false;
  auto r = moerder_calise_descent(cost, Eigen::MatrixXd::Zero(1, 1), o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->converged);
  EXPECT_EQ(r->message, "converged (step below tolerance)");
  EXPECT_EQ(r->iterations, 3);
  EXPECT_NEAR(r->K(0, 0), -1e-3 - 1e-4 - 2e-3, 1e-15);
}

}  // namespace
}  // namespace midaas::synthesis
