// Automatic target selection on the reference aircraft (plant_sim, F/A-18C class, full stores):
// the default rule (zeta < 0.025 in 3-12 Hz) picks exactly the three problem modes, in design
// order, and no other structural mode of the band comes close to the threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "adapt/synthesis/eigenbasis.hpp"
#include "adapt/synthesis/mode_design.hpp"
#include "adapt/synthesis/synthesize.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"

namespace midaas::synthesis {
namespace {

TEST(ReferenceAircraftTargets, DefaultSelectionPicksTheThreeProblemModes) {
  const lti::StateSpace& sys = plant::reference_aircraft().continuous;
  const SynthesisOptions options{};
  auto chosen = select_targets(sys, options);
  ASSERT_TRUE(chosen.ok()) << chosen.error().message;
  ASSERT_EQ(chosen->size(), 3u);
  const double want_hz[] = {5.576, 8.009, 9.802};
  const double want_zeta[] = {0.0244, 0.0187, 0.0179};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR((*chosen)[i].frequency_hz, want_hz[i], 0.005);
    EXPECT_NEAR((*chosen)[i].damping, want_zeta[i], 0.0005);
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
    const bool problem =
        std::abs(hz - 5.576) < 0.01 || std::abs(hz - 8.009) < 0.01 || std::abs(hz - 9.802) < 0.01;
    if (problem)
      EXPECT_LT(damping_of(p), options.targets.damping_threshold) << hz << " Hz";
    else
      EXPECT_GT(damping_of(p), options.targets.damping_threshold + 5e-4) << hz << " Hz";
  }
  EXPECT_GE(in_band, 7);  // 7 structural modes of the full-stores aircraft lie in 3-12 Hz
}

}  // namespace
}  // namespace midaas::synthesis
