// Bounded spill-over (ALGORITHM.md section 10): two thirds of the open-loop damping, and the
// MIL-A-8870C floor for a mode that met it.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "adapt/envelope/spill_over.hpp"

namespace midaas::envelope {
namespace {

using synthesis::TrackedMode;

std::complex<double> pole(double hz, double zeta) {
  const double w = 2.0 * M_PI * hz;
  return {-zeta * w, w * std::sqrt(1.0 - zeta * zeta)};
}

TrackedMode moved(double hz, double from, double to, bool target = false) {
  return {pole(hz, from), pole(hz, to), target};
}

TEST(SpillOver, TwoThirdsOfTheOpenLoopDamping) {
  const SpillOverRule rule;
  EXPECT_NEAR(required_damping(0.03, rule), 0.02, 1e-15);
  EXPECT_GE(spill_over({moved(12.6, 0.03, 0.0201)}, rule).worst_margin, 0.0);
  const SpillOver lost = spill_over({moved(12.6, 0.03, 0.0199)}, rule);
  EXPECT_LT(lost.worst_margin, 0.0);
  EXPECT_NE(lost.worst.find("12.6 Hz"), std::string::npos) << lost.worst;
}

TEST(SpillOver, AModeThatMetTheFloorKeepsIt) {
  const SpillOverRule rule;
  // 0.02 -> 0.014 keeps more than two thirds (0.0133) but falls below the floor.
  EXPECT_NEAR(required_damping(0.02, rule), 0.015, 1e-15);
  EXPECT_LT(spill_over({moved(11.2, 0.02, 0.014)}, rule).worst_margin, 0.0);
  // One below the floor in open loop only keeps its two thirds.
  EXPECT_NEAR(required_damping(0.012, rule), 0.008, 1e-15);
  EXPECT_GE(spill_over({moved(11.2, 0.012, 0.0081)}, rule).worst_margin, 0.0);
}

TEST(SpillOver, TheWorstModeIsNamedAndTargetsAreNotJudged) {
  const SpillOverRule rule;
  const SpillOver s = spill_over(
      {moved(5.6, 0.02, 0.001, true), moved(13.0, 0.026, 0.0175), moved(11.2, 0.03, 0.019)}, rule);
  EXPECT_EQ(s.judged, 2);
  EXPECT_NEAR(s.worst_margin, 0.019 - 0.02 + synthesis::kDampingRoundoff, 1e-12);
  EXPECT_NE(s.worst.find("11.2 Hz"), std::string::npos) << s.worst;
  EXPECT_LT(spill_over({moved(5.6, 0.02, 0.001, true)}, rule, true).worst_margin, 0.0);
}

// A mode the set leaves where it was, exactly at the floor, passes whatever the last bit of its
// closed-loop damping (the search's judge refused such a set under qemu-aarch64: margin -4e-16).
TEST(SpillOver, AModeLeftAtTheFloorPassesDespiteRoundoff) {
  const SpillOverRule rule;
  EXPECT_GE(spill_over({moved(8.0, 0.015, 0.015 - 4e-16)}, rule).worst_margin, 0.0);
  EXPECT_LT(spill_over({moved(8.0, 0.015, 0.015 - 1e-6)}, rule).worst_margin, 0.0);
}

TEST(SpillOver, BothNumbersAreOptions) {
  EXPECT_GE(spill_over({moved(12.6, 0.03, 0.016)}, {0.5, 0.015}).worst_margin, 0.0);
  EXPECT_LT(spill_over({moved(12.6, 0.03, 0.016)}, {0.5, 0.02}).worst_margin, 0.0);
}

}  // namespace
}  // namespace midaas::envelope
