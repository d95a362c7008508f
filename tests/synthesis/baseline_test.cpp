// Notch + roll-off baseline: filter known answers, and the side-by-side metrics.
#include <gtest/gtest.h>

#include <numbers>

#include "adapt/baseline/comparison.hpp"
#include "adapt/envelope/validation.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "synthetic_models.hpp"

namespace midaas::baseline {
namespace {

TEST(SensorFilter, NotchDepthAndRollOffKnownAnswers) {
  NotchOptions o;
  o.rolloff_hz = 1e6;  // push the roll-off out of the way
  const SensorFilter notch({8.0}, o);
  const double w = 2 * std::numbers::pi * 8.0;
  EXPECT_NEAR(std::abs(notch.response(w)), o.zeta_zero / o.zeta_pole, 1e-9);
  // At the notch only the far roll-off lags (~6e-4 deg).
  const double wr_far = 2 * std::numbers::pi * o.rolloff_hz;
  auto rolloff_deg = [&](double x) {
    return -std::atan2(2 * o.rolloff_zeta * wr_far * x, wr_far * wr_far - x * x) * 180.0 /
           std::numbers::pi;
  };
  EXPECT_NEAR(notch.phase_deg(w), rolloff_deg(w), 1e-9);
  // Below the notch the filter lags: phase = atan(2 zz w x/(w^2-x^2)) - atan(2 zp w x/(w^2-x^2)),
  // plus the (tiny, ~6e-5 deg) lag of the far roll-off.
  const double x = 4.5;
  const double expect = (std::atan2(2 * o.zeta_zero * w * x, w * w - x * x) -
                         std::atan2(2 * o.zeta_pole * w * x, w * w - x * x)) *
                            180.0 / std::numbers::pi +
                        rolloff_deg(x);
  EXPECT_NEAR(notch.phase_deg(x), expect, 1e-6);
  EXPECT_LT(notch.phase_deg(x), 0.0);
  NotchOptions r;
  const SensorFilter rolloff({}, r);
  const double wr = 2 * std::numbers::pi * r.rolloff_hz;
  EXPECT_NEAR(rolloff.phase_deg(wr), -90.0, 1e-9);
  EXPECT_NEAR(std::abs(rolloff.response(wr)), 1.0 / (2 * r.rolloff_zeta), 1e-9);
}

TEST(NotchComparison, MidaasBarelyTouchesRigidLoopsWhileNotchLags) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  synthesis::SynthesisOptions o;
  o.targets.frequencies_hz = {5.6, 8.0, 9.8};
  auto gains = synthesis::synthesize(sys, o);
  ASSERT_TRUE(gains.ok()) << gains.error().message;
  const synthesis::Verdict v = envelope::validate(sys, gains.value(), o);
  ComparisonOptions c;
  c.loops = {{"pitch", "s0", "stabilator_cmd"}, {"roll", "s2", "aileron_cmd"}};
  auto cmp = compare_with_notch(sys, gains.value(), v, c);
  ASSERT_TRUE(cmp.ok()) << cmp.error().message;
  ASSERT_EQ(cmp->modes.size(), 3u);
  for (const auto& m : cmp->modes) {
    EXPECT_EQ(m.damping_notch, m.damping_open);
    EXPECT_GE(m.damping_midaas, 0.10);
  }
  ASSERT_EQ(cmp->loops.size(), 2u);
  for (const auto& loop : cmp->loops) {
    ASSERT_EQ(loop.at.size(), 2u);
    for (const auto& p : loop.at) {
      EXPECT_LT(p.notch_deg, -1.0);
      EXPECT_NEAR(p.notch_delay_s, -p.notch_deg * std::numbers::pi / 180.0 / p.w, 1e-12);
      EXPECT_LT(std::abs(p.midaas_deg), std::abs(p.notch_deg));
    }
  }
  c.loops = {{"pitch", "cg_q", "stabilator_cmd"}};
  auto missing = compare_with_notch(sys, gains.value(), v, c);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("'cg_q' not in the model"), std::string::npos);
}

}  // namespace
}  // namespace midaas::baseline
