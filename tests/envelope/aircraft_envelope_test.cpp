// The envelope on the reference aircraft (plant_sim): its declared activity model reproduces the
// MIL-F-8785C turbulence; the search's rank-one activity path gives the dense solve's figures, on
// the design model and on a nominal model alike.
#include <gtest/gtest.h>

#include <cmath>

#include "adapt/envelope/candidate_envelope.hpp"
#include "adapt/envelope/rank_one_activity.hpp"
#include "adapt/lti/lyapunov.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"
#include "plant_sim/aircraft/turbulence.hpp"
#include "tests/support/reordered_inputs.hpp"

namespace midaas::envelope {
namespace {

// Driven by unit-intensity white noise, each Dryden component has RMS sigma (one Lyapunov solve).
TEST(AircraftEnvelope, TheDrydenFilterHasTheRmsItIsGiven) {
  const lti::ShapingFilter f =
      plant::dryden_shaping_filter(2.0, plant::kDrydenScaleLength_m, 220.0);
  auto P = lti::solve_continuous_lyapunov(f.A, f.B * f.B.transpose());
  ASSERT_TRUE(P.ok()) << P.error().message;
  const Eigen::MatrixXd out = f.C * (*P) * f.C.transpose();
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(std::sqrt(out(k, k)), 2.0, 1e-9) << "component " << k;
  // MIL-F-8785C Figure 7, 1e-3 (moderate): 10.1 ft/s at 7,500 ft, 8.0 at 15,000, linear between.
  EXPECT_NEAR(plant::moderate_turbulence_sigma(3048.0), (10.1 - 2.1 / 3.0) * 0.3048, 1e-12);
  EXPECT_NEAR(plant::moderate_turbulence_sigma(0.0), 8.6 * 0.3048, 1e-12);
}

// On the aircraft with its Dryden filter (whose double poles are defective), as the search meets
// them: the first target's partial sets on the open loop, the second's on the loop of the first
// (the designs are nested: a later mode's gain is stable on the loop it was designed on, not
// necessarily without the modes before it). Each L also reads a little feed-through (L D != 0);
// judged by the rank-one path and by the dense Bartels-Stewart solve; an unstable one by neither.
TEST(AircraftEnvelope, TheRankOneActivityPathGivesTheDenseFigures) {
  const plant::AircraftModel& aircraft = plant::reference_aircraft();
  const lti::StateSpace& sys = aircraft.continuous;
  auto activity = SurfaceActivity::create(sys, aircraft.gust_disturbances(),
                                          aircraft.activity_model(), 2.0 * M_PI);
  ASSERT_TRUE(activity.ok()) << activity.error().message;
  synthesis::SynthesisOptions o;
  o.targets.frequencies_hz = {5.6, 8.0};
  auto g = synthesis::synthesize(sys, o);
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_EQ(g->modes.size(), 2u);
  // The designs keep L D = 0; a little of the largest feed-through column read besides.
  Eigen::Index fed = 0;
  sys.D.colwise().norm().maxCoeff(&fed);
  const Eigen::RowVectorXd feed_through = sys.D.col(fed).transpose() / sys.D.col(fed).norm();
  Eigen::MatrixXd base = Eigen::MatrixXd::Zero(sys.inputs(), sys.outputs());
  for (const auto& mode : g->modes) {
    const Eigen::RowVectorXd L = mode.L + 1e-4 * mode.L.norm() * feed_through;
    ASSERT_GT((L * sys.D).norm(), 1e-6 * sys.D.col(fed).norm());
    auto fast = RankOneActivity::create(*activity, base, 1e7);
    ASSERT_TRUE(fast.ok()) << fast.error().message;
    ASSERT_TRUE(fast->has_value());
    for (double scale : {0.5, 1.0, 2.0}) {
      SCOPED_TRACE("mode " + std::to_string(mode.target.frequency_hz) + " Hz, K scaled by " +
                   std::to_string(scale));
      const Eigen::VectorXd K = scale * mode.K;
      auto dense = activity->evaluate(base + K * L);
      auto quick = (*fast)->evaluate(K, L);
      ASSERT_TRUE(dense.ok()) << dense.error().message;
      ASSERT_TRUE(quick.ok()) << quick.error().message;
      ASSERT_EQ(quick->size(), dense->size());
      for (size_t k = 0; k < dense->size(); ++k) {
        const auto &a = (*quick)[k], &b = (*dense)[k];
        EXPECT_NEAR(a.position_rms, b.position_rms, 1e-9 * b.position_authority) << b.surface;
        EXPECT_NEAR(a.rate_rms, b.rate_rms, 1e-9 * b.rate_authority) << b.surface;
      }
    }
    // Positive feedback through the surfaces: unstable, an error either way.
    const Eigen::VectorXd K = -1e3 * mode.K;
    EXPECT_FALSE(activity->evaluate(base + K * mode.L).ok());
    auto unstable = (*fast)->evaluate(K, mode.L);
    ASSERT_FALSE(unstable.ok());
    EXPECT_NE(unstable.error().message.find("not stable"), std::string::npos)
        << unstable.error().message;
    base += mode.K * mode.L;
  }
}

// The search's judge keeps a rank-one path per model and base, built once a candidate on the base
// has dense figures (the first is often unstable on some model: it has none). Over one base's
// candidates, the first unstable, the judge gives the dense judge's activity on the design model
// and on a nominal model (the same airframe with its inputs in another order, mapped by name).
TEST(AircraftEnvelope, TheJudgesRankOnePathsGiveTheDenseActivityOnEveryModel) {
  const plant::AircraftModel& aircraft = plant::reference_aircraft();
  const lti::StateSpace& sys = aircraft.continuous;
  synthesis::SynthesisOptions o;
  o.targets.frequencies_hz = {5.6};
  auto g = synthesis::synthesize(sys, o);
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_EQ(g->modes.size(), 1u);
  const lti::StateSpace permuted = test::with_inputs_reordered(sys, {2, 0, 3, 1});
  auto envelope = CandidateEnvelope::create(
      sys, aircraft.gust_disturbances(), aircraft.activity_model(),
      {{permuted, aircraft.gust_disturbances(), aircraft.activity_model(), "permuted"}}, o);
  ASSERT_TRUE(envelope.ok()) << envelope.error().message;
  const synthesis::CandidateJudge judge = envelope->judge();
  const Eigen::MatrixXd none = Eigen::MatrixXd::Zero(sys.inputs(), sys.outputs());
  const auto& mode = g->modes[0];
  for (double scale : {-1e3, 0.25, 0.5, 1.0, 2.0}) {
    SCOPED_TRACE("K scaled by " + std::to_string(scale));
    const synthesis::PartialSet set{none, scale * mode.K, mode.L};
    const synthesis::CandidateJudgement quick = judge(set, {});
    const synthesis::CandidateJudgement dense = (*envelope)(set.gain(), {});
    EXPECT_EQ(quick.safe, dense.safe) << quick.binding << " / " << dense.binding;
    EXPECT_EQ(quick.binding, dense.binding);
    EXPECT_NEAR(quick.activity_share, dense.activity_share, 1e-8);
  }
}

}  // namespace
}  // namespace midaas::envelope
