// The identification excitation: the RMS asked for, band-limited, repeatable from its seed,
// independent streams per surface, clamped to the budget, nothing on the throttle.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "fcs/excitation/excitation_source.hpp"

namespace midaas::fcs {
namespace {

constexpr double kDt = 0.004;

std::vector<std::array<double, kInputs>> run(ExcitationSource& s, int n) {
  std::vector<std::array<double, kInputs>> out(static_cast<std::size_t>(n));
  for (auto& o : out)
    s.next(o);
  return out;
}

TEST(ExcitationSource, GivesTheRmsAskedForBandLimitedAndRepeatable) {
  ExcitationConfig c;  // 12 Hz, budget 0.02 rad
  ExcitationSource a(c, kDt), b(c, kDt);
  a.set_rms(0.01);
  b.set_rms(0.01);
  const int n = 50000;
  const auto x = run(a, n), y = run(b, n);
  double sum2 = 0.0, cross = 0.0, high = 0.0;
  // Power above 30 Hz, by a single-frequency DFT probe, against the power at 3 Hz.
  auto power_at = [&](double hz) {
    double re = 0.0, im = 0.0;
    for (int k = 0; k < n; ++k) {
      const double w = 2.0 * std::numbers::pi * hz * k * kDt;
      re += x[static_cast<std::size_t>(k)][0] * std::cos(w);
      im += x[static_cast<std::size_t>(k)][0] * std::sin(w);
    }
    return re * re + im * im;
  };
  for (int k = 0; k < n; ++k) {
    const auto& v = x[static_cast<std::size_t>(k)];
    EXPECT_EQ(v, y[static_cast<std::size_t>(k)]);  // same seed, same stream
    EXPECT_EQ(v[kThrottle], 0.0);
    sum2 += v[0] * v[0];
    cross += v[0] * v[1];
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.0005);
  EXPECT_LT(std::fabs(cross / sum2), 0.05);  // surfaces excited independently
  high = power_at(60.0);
  EXPECT_LT(high, 0.02 * power_at(3.0));
}

TEST(ExcitationSource, ClampsToTheBudgetAndIsSilentAtZero) {
  ExcitationConfig c;
  c.max_rms_rad = 0.005;
  ExcitationSource s(c, kDt);
  s.set_rms(1.0);
  EXPECT_DOUBLE_EQ(s.rms(), 0.005);
  s.set_rms(std::nan(""));
  EXPECT_DOUBLE_EQ(s.rms(), 0.0);
  for (const auto& v : run(s, 100))
    EXPECT_EQ(v, (std::array<double, kInputs>{}));
}

}  // namespace
}  // namespace midaas::fcs
