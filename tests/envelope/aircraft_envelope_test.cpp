// The envelope on the reference aircraft (plant_sim): its declared activity model reproduces the
// MIL-F-8785C turbulence.
#include <gtest/gtest.h>

#include <cmath>

#include "adapt/lti/lyapunov.hpp"
#include "plant_sim/aircraft/turbulence.hpp"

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

}  // namespace
}  // namespace midaas::envelope
