// Band-limited excitation: each channel has its RMS target, the optional low band is an
// independent component added on top (the broadband part is unchanged by it) whose energy lies
// below its own cut-off, and bad designs are errors.
#include <gtest/gtest.h>

#include <cmath>

#include "adapt/ssid/excitation.hpp"

namespace midaas::ssid {
namespace {

constexpr double kTs = 1.0 / 250.0;
constexpr Eigen::Index kSamples = 5000;

double rms(const Eigen::VectorXd& x) {
  return std::sqrt(x.squaredNorm() / static_cast<double>(x.size()));
}

// RMS of the first difference relative to the RMS: about 2 pi f Ts for a signal near f.
double roughness(const Eigen::VectorXd& x) {
  return rms(x.tail(x.size() - 1) - x.head(x.size() - 1)) / rms(x);
}

TEST(Excitation, LowBandAddsAnIndependentSlowComponent) {
  ExcitationDesign d;
  d.rms = {0.01, 0.02};
  d.bandwidth_hz = 10.0;
  d.seed = 3;
  const auto broad = band_limited_excitation(d, kSamples, kTs);
  ASSERT_TRUE(broad.ok()) << broad.error().message;
  EXPECT_NEAR(rms(broad->col(0)), 0.01, 1e-12);
  EXPECT_NEAR(rms(broad->col(1)), 0.02, 1e-12);

  d.low_rms = {0.03, 0.0};
  d.low_bandwidth_hz = 1.0;
  const auto both = band_limited_excitation(d, kSamples, kTs);
  ASSERT_TRUE(both.ok()) << both.error().message;
  const Eigen::MatrixXd low = *both - *broad;
  EXPECT_NEAR(rms(low.col(0)), 0.03, 1e-12);
  EXPECT_EQ(low.col(1).norm(), 0.0);
  // Ten times lower cut-off: the low component is several times smoother.
  EXPECT_LT(roughness(low.col(0)), 0.3 * roughness(broad->col(0)));
}

TEST(Excitation, BadLowBandIsAnError) {
  ExcitationDesign d;
  d.rms = {0.01, 0.01};
  d.low_rms = {0.01};
  EXPECT_FALSE(band_limited_excitation(d, kSamples, kTs).ok());
  d.low_rms = {0.01, -0.01};
  EXPECT_FALSE(band_limited_excitation(d, kSamples, kTs).ok());
  d.low_rms = {0.01, 0.01};
  d.low_bandwidth_hz = 200.0;
  EXPECT_FALSE(band_limited_excitation(d, kSamples, kTs).ok());
  EXPECT_FALSE(excitation_from_json(R"({"low_rms": [0.01, -1]})", "test").ok());
  const auto j = excitation_from_json(R"({"low_rms": [0.01, 0.02], "low_bandwidth_hz": 2})", "t");
  ASSERT_TRUE(j.ok()) << j.error().message;
  EXPECT_EQ(j->low_rms.size(), 2u);
  EXPECT_EQ(j->low_bandwidth_hz, 2.0);
}

}  // namespace
}  // namespace midaas::ssid
