// Acceptance on the reference aircraft (plant_sim, F/A-18C class, full stores): the three problem
// modes (~5.6, ~8.0, ~9.8 Hz) reach zeta >= 0.10 with the default settings, the closed loop is
// stable, rigid-body poles move < 1e-6 relative, no other structural mode loses damping, and the
// MIDAAS phase penalty at 4.5 rad/s is at most a third of the notch baseline's in every loop.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "adapt/baseline/comparison.hpp"
#include "adapt/envelope/validation.hpp"
#include "adapt/synthesis/design/mode_design.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"

namespace midaas::synthesis {
namespace {

using envelope::validate;

class ReferenceAircraft : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sys_ = new lti::StateSpace(plant::reference_aircraft().continuous);
    auto g = synthesize(*sys_, options_);
    ASSERT_TRUE(g.ok()) << g.error().message;
    gains_ = new GainSet(g.value());
    verdict_ = new Verdict(validate(*sys_, *gains_, options_));
  }
  static void TearDownTestSuite() {
    delete verdict_;
    delete gains_;
    delete sys_;
  }
  static inline lti::StateSpace* sys_ = nullptr;
  static inline GainSet* gains_ = nullptr;
  static inline Verdict* verdict_ = nullptr;
  static inline const SynthesisOptions options_{};
};

TEST_F(ReferenceAircraft, ModelHasThePaperShape) {
  EXPECT_EQ(sys_->A.rows(), 106);
  EXPECT_EQ(sys_->B.cols(), 4);
  EXPECT_EQ(sys_->C.rows(), 81);
  ASSERT_EQ(gains_->synthesis_inputs.size(), 3u);  // throttle excluded
  EXPECT_EQ(gains_->G.row(3).norm(), 0.0);
}

TEST_F(ReferenceAircraft, ProblemModesReachTargetDamping) {
  for (double f : {5.6, 8.0, 9.8}) {
    const TrackedMode* t = nullptr;
    for (const TrackedMode& s : verdict_->structural) {
      const double hz = std::abs(s.open) / (2.0 * std::numbers::pi);
      if (s.target && std::abs(hz - f) < 0.6 &&
          (!t || std::abs(hz - f) < std::abs(std::abs(t->open) / (2 * std::numbers::pi) - f))) {
        t = &s;
      }
    }
    ASSERT_NE(t, nullptr) << "no target near " << f << " Hz";
    EXPECT_GE(damping_of(t->closed), 0.10) << f << " Hz";
  }
}

TEST_F(ReferenceAircraft, ValidationPasses) {
  EXPECT_TRUE(verdict_->valid) << verdict_->failures();
  EXPECT_LT(verdict_->rigid_max_relative_change, 1e-6);
  EXPECT_LT(verdict_->closed_loop_abscissa, 0.0);
  for (const TrackedMode& s : verdict_->structural) {
    if (s.target)
      continue;
    EXPECT_GE(damping_of(s.closed), damping_of(s.open) - 1e-6)
        << std::abs(s.open) / (2 * std::numbers::pi) << " Hz";
  }
}

TEST_F(ReferenceAircraft, PhasePenaltyAtMostAThirdOfTheNotch) {
  auto cmp = baseline::compare_with_notch(*sys_, *gains_, *verdict_, {});
  ASSERT_TRUE(cmp.ok()) << cmp.error().message;
  ASSERT_EQ(cmp->loops.size(), 3u);
  for (const auto& loop : cmp->loops) {
    for (const auto& p : loop.at) {
      if (p.w != 4.5)
        continue;
      EXPECT_LT(p.notch_deg, 0.0);
      EXPECT_LE(std::abs(p.midaas_deg), std::abs(p.notch_deg) / 3.0)
          << loop.loop.name << ": MIDAAS " << p.midaas_deg << " deg, notch " << p.notch_deg;
    }
  }
}

}  // namespace
}  // namespace midaas::synthesis
