// The adaptation window: time order after the ring wraps, flags and non-finite values counted,
// surfaces flagged anywhere in the window; the flexible-response monitor's blocks.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "adapt/adaptation/flexible_response_monitor.hpp"
#include "adapt/adaptation/loop_data_window.hpp"

namespace midaas::adaptation {
namespace {

struct Sample {
  std::array<double, 2> r{}, u{};
  std::array<double, 3> y{};
  std::array<std::uint8_t, 3> flags{};
  LoopSample view(std::int64_t t, std::uint32_t surface_flags = 0) const {
    LoopSample s;
    s.time_ns = t;
    s.excitation = r;
    s.command = u;
    s.y = y;
    s.sensor_flags = flags;
    s.surface_flags = surface_flags;
    return s;
  }
};

TEST(LoopDataWindow, CopiesTheLastSamplesInTimeOrderAfterWrapping) {
  LoopDataWindow w(4, 2, 3);
  WindowSnapshot snap(4, 2, 3);
  for (int k = 0; k < 7; ++k) {
    Sample s;
    s.r = {0.1 * k, -0.1 * k};
    s.u = {1.0 * k, 2.0 * k};
    s.y = {10.0 * k, 20.0 * k, 30.0 * k};
    w.push(s.view(k * 1000));
  }
  EXPECT_EQ(w.size(), 4);
  EXPECT_EQ(w.fresh(), 7u);
  w.copy_to(snap);
  EXPECT_EQ(w.fresh(), 0u);
  for (int t = 0; t < 4; ++t) {
    const int k = t + 3;  // samples 3..6, the oldest first
    EXPECT_DOUBLE_EQ(snap.command(t, 1), 2.0 * k);
    EXPECT_DOUBLE_EQ(snap.excitation(t, 0), 0.1 * k);
    EXPECT_DOUBLE_EQ(snap.y(t, 2), 30.0 * k);
  }
  EXPECT_EQ(snap.end_time_ns, 6000);
}

TEST(LoopDataWindow, CountsFlaggedAndNonFiniteSamplesAndSurfaceFlags) {
  LoopDataWindow w(5, 2, 3);
  WindowSnapshot snap(5, 2, 3);
  for (int k = 0; k < 5; ++k) {
    Sample s;
    s.y = {1.0, 2.0, 3.0};
    if (k == 1)
      s.y[0] = std::numeric_limits<double>::quiet_NaN();  // unflagged NaN still counts
    if (k >= 3)
      s.flags[2] = 1;
    w.push(s.view(k, k == 2 ? 0b10u : 0u));
  }
  w.copy_to(snap);
  EXPECT_EQ(snap.flagged_samples(0), 1);
  EXPECT_EQ(snap.flagged_samples(1), 0);
  EXPECT_EQ(snap.flagged_samples(2), 2);
  EXPECT_EQ(snap.surface_flags, 0b10u);
  EXPECT_EQ(snap.surface_flags_now, 0u);
}

TEST(FlexibleResponseMonitor, SeesOscillationAndNotARamp) {
  FlexibleResponseMonitor ramp(1, 50), wobble(1, 50);
  bool ramp_block = false, wobble_block = false;
  for (int k = 0; k < 52; ++k) {
    const std::array<double, 1> a{0.3 * k};  // quasi-static motion: no second difference
    const std::array<double, 1> b{std::sin(2.0 * 3.14159265358979 * 8.0 * k * 0.004)};
    ramp_block = ramp.add(a);
    wobble_block = wobble.add(b);
  }
  ASSERT_TRUE(ramp_block);
  ASSERT_TRUE(wobble_block);
  EXPECT_NEAR(ramp.block_level(), 0.0, 1e-12);
  // Second difference of sin(w t k): amplitude 4 sin^2(w T / 2); RMS / sqrt 2.
  const double expected =
      4.0 * std::pow(std::sin(3.14159265358979 * 8.0 * 0.004), 2) / std::sqrt(2.0);
  EXPECT_NEAR(wobble.block_level(), expected, 0.05 * expected);
}

}  // namespace
}  // namespace midaas::adaptation
