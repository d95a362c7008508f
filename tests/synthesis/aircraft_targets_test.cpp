// Automatic target selection on the reference aircraft (plant_sim, F/A-18C class, full stores):
// the default rule (zeta < 0.025 in 3-12 Hz) picks exactly the three problem modes, in design
// order, and no other structural mode of the band comes close to the threshold.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>

#include "adapt/envelope/validation.hpp"
#include "adapt/synthesis/design/mode_design.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "adapt/synthesis/model/eigenbasis.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"

namespace midaas::synthesis {
namespace {

using envelope::validate;

// The three problem modes of the full-stores aircraft (plant_sim/docs/fa18c_model.md).
constexpr double kProblemHz[] = {5.576, 8.009, 9.802};
constexpr double kProblemZeta[] = {0.0244, 0.0187, 0.0179};

TEST(ReferenceAircraftTargets, DefaultSelectionPicksTheThreeProblemModes) {
  const lti::StateSpace& sys = plant::reference_aircraft().continuous;
  const SynthesisOptions options{};
  auto chosen = select_targets(sys, options);
  ASSERT_TRUE(chosen.ok()) << chosen.error().message;
  ASSERT_EQ(chosen->size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR((*chosen)[i].frequency_hz, kProblemHz[i], 0.005);
    EXPECT_NEAR((*chosen)[i].damping, kProblemZeta[i], 0.0005);
  }
}

TEST(ReferenceAircraftTargets, OtherModesInTheBandAreClearlyAboveTheThreshold) {
  const lti::StateSpace& sys = plant::reference_aircraft().continuous;
  const SynthesisOptions options{};
  auto basis = compute_eigenbasis(sys.A);
  ASSERT_TRUE(basis.ok()) << basis.error().message;
  int in_band = 0;
  for (Eigen::Index i = 0; i < basis->lambda.size(); ++i) {
    const auto p = basis->lambda(i);
    const double hz = std::abs(p) / (2.0 * std::numbers::pi);
    if (p.imag() <= 0.0 || hz < options.targets.band_min_hz || hz > options.targets.band_max_hz)
      continue;
    ++in_band;
    const bool problem = std::any_of(std::begin(kProblemHz), std::end(kProblemHz),
                                     [&](double f) { return std::abs(hz - f) < 0.01; });
    if (problem)
      EXPECT_LT(damping_of(p), options.targets.damping_threshold) << hz << " Hz";
    else
      EXPECT_GT(damping_of(p), options.targets.damping_threshold + 5e-4) << hz << " Hz";
  }
  EXPECT_GE(in_band, 7);  // 7 structural modes of the full-stores aircraft lie in 3-12 Hz
}

// The same three targets, designed in the `modal_balanced` basis: one sweep leaves 5.58 Hz at
// zeta ~0.089 (the 8.01 Hz closure pulls it down past the nesting margin); the next sweep designs
// it again with its margin raised by its shortfall plus damping_margin, and every target reaches
// the goal.
TEST(ReferenceAircraftTargets, ResweepRaisesATargetALaterClosurePulledBelowTheGoal) {
  const lti::StateSpace& sys = plant::reference_aircraft().continuous;
  SynthesisOptions o;
  o.state_basis = StateBasis::modal_balanced;
  auto least_target_damping = [&](const SynthesisOptions& options) {
    auto gains = synthesize(sys, options);
    EXPECT_TRUE(gains.ok()) << gains.error().message;
    if (!gains.ok())
      return 0.0;
    const Verdict v = validate(sys, gains.value(), options);
    double least = std::numeric_limits<double>::infinity();
    int targets = 0;
    for (const TrackedMode& t : v.structural) {
      if (t.target) {
        ++targets;
        least = std::min(least, damping_of(t.closed));
      }
    }
    EXPECT_EQ(targets, 3);  // none tracked would leave least infinite, passing the goal check
    return least;
  };
  SynthesisOptions once = o;
  once.max_nesting_sweeps = 1;
  ASSERT_LT(least_target_damping(once), o.target_damping);
  EXPECT_GE(least_target_damping(o), o.target_damping);
}

}  // namespace
}  // namespace midaas::synthesis
