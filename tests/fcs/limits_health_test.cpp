// Input limits, sensor validity and actuator health against hand-computed cases, and the
// frozen-surface monitor against a simulated healthy actuator (no false alarm) and a frozen one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "fcs/health/channel_flags.hpp"
#include "fcs/health/feedback_timeout_monitor.hpp"
#include "fcs/health/frozen_surface_monitor.hpp"
#include "fcs/health/sensor_validator.hpp"
#include "fcs/health/stuck_sensor_monitor.hpp"
#include "fcs/limits/input_limiter.hpp"
#include "tests/fcs/servo.hpp"

namespace midaas::fcs {
namespace {

// Every input within +-0.5, at most 0.1 per step.
InputLimiter limiter_of_0_1_per_step() {
  std::array<InputLimit, kInputs> lim{};
  for (auto& l : lim) {
    l = {.min = -0.5, .max = 0.5, .rate = 10.0};
  }
  InputLimiter limiter;
  limiter.configure(lim, 0.01);
  return limiter;
}

TEST(InputLimiter, RateThenPositionLimitWithSaturationSide) {
  InputLimiter limiter = limiter_of_0_1_per_step();
  std::array<double, kInputs> u = {0.05, 1.0, -1.0, 0.0};
  limiter.apply(u);
  EXPECT_DOUBLE_EQ(u[0], 0.05);
  EXPECT_DOUBLE_EQ(u[1], 0.1);
  EXPECT_DOUBLE_EQ(u[2], -0.1);
  EXPECT_EQ(limiter.saturation()[0], Saturation::kNone);
  EXPECT_EQ(limiter.saturation()[1], Saturation::kUpper);
  EXPECT_EQ(limiter.saturation()[2], Saturation::kLower);
  for (int k = 0; k < 10; ++k) {
    u = {0.05, 1.0, -1.0, 0.0};
    limiter.apply(u);
  }
  EXPECT_DOUBLE_EQ(u[1], 0.5);
  EXPECT_DOUBLE_EQ(u[2], -0.5);
  EXPECT_EQ(limiter.saturation()[1], Saturation::kUpper);
}

// Commands that never left (bus off) do not move the rate limit's memory: the first one sent
// after the outage is one rate step from the last one the actuators got.
TEST(InputLimiter, RateCountsFromTheLastCommandSent) {
  InputLimiter limiter = limiter_of_0_1_per_step();
  std::array<double, kInputs> u = {0.1, 0.0, 0.0, 0.0};
  limiter.apply(u);
  limiter.sent(true);
  for (int k = 0; k < 5; ++k) {  // not sent: the command wants -0.5
    u = {-0.5, 0.0, 0.0, 0.0};
    limiter.apply(u);
    limiter.sent(false);
    EXPECT_DOUBLE_EQ(u[0], 0.0);
    EXPECT_DOUBLE_EQ(limiter.previous()[0], 0.1);
  }
  u = {-0.5, 0.0, 0.0, 0.0};
  limiter.apply(u);
  limiter.sent(true);
  EXPECT_DOUBLE_EQ(u[0], 0.0);  // 0.1 - one rate step, not -0.4
  EXPECT_DOUBLE_EQ(limiter.previous()[0], 0.0);
}

TEST(SensorValidator, FlagsEachFaultKindAndZeroesTheChannel) {
  HealthConfig hc;
  hc.sensor_stale_s = 0.01;
  hc.sensor_abs_limit = 100.0;
  SensorValidator v;
  v.configure(hc, 5);
  const double raw[5] = {1.0, std::numeric_limits<double>::quiet_NaN(), 200.0,
                         std::numeric_limits<double>::infinity(), -3.0};
  bool src[5] = {true, true, true, true, false};
  ValidatedSensors out;
  v.check(raw, src, 1'000'000, out);
  EXPECT_EQ(out.flags[0], 0);
  EXPECT_EQ(out.y[0], 1.0);
  EXPECT_EQ(out.flags[1], sensor_flag::kNotFinite);
  EXPECT_EQ(out.flags[2], sensor_flag::kOutOfRange);
  EXPECT_EQ(out.flags[3], sensor_flag::kNotFinite);
  EXPECT_EQ(out.flags[4], sensor_flag::kSourceInvalid);
  for (int i = 1; i < 5; ++i) {
    EXPECT_EQ(out.y[i], 0.0);
    EXPECT_FALSE(out.usable[i]);
  }
  EXPECT_EQ(out.flagged, 4);
  v.check(raw, src, 20'000'000, out);  // 20 ms old
  EXPECT_EQ(out.flags[0], sensor_flag::kStale);
  EXPECT_EQ(out.flagged, 5);
}

// sensor_stuck_s 0.1 s at a 10 ms step: the 10th exact repeat of a new sample flags the channel,
// the same sample seen again does not count, a moving value clears it, 0 switches it off.
TEST(StuckSensorMonitor, FlagsAnExactRepeatOverNewSamplesOnly) {
  HealthConfig hc;
  hc.sensor_stuck_s = 0.1;
  StuckSensorMonitor m;
  m.configure(hc, 0.01, 2);
  ValidatedSensors out;
  const auto step = [&](double held, double moving, bool new_sample) {
    out = {};
    out.y = {held, moving};
    out.usable = {true, true};
    const double raw[2] = {held, moving};
    m.apply(raw, new_sample, out);
  };
  step(0.5, 0.0, true);
  for (int k = 1; k < 10; ++k) {
    step(0.5, 0.01 * k, true);
    ASSERT_EQ(out.flags[0], 0) << "repeat " << k;
  }
  for (int k = 0; k < 50; ++k)  // the same sample again: staleness, not stuck
    step(0.5, 0.09, false);
  EXPECT_EQ(out.flags[0], 0);
  step(0.5, 0.1, true);  // the 10th repeat
  EXPECT_EQ(out.flags[0], sensor_flag::kStuck);
  EXPECT_EQ(out.y[0], 0.0);
  EXPECT_FALSE(out.usable[0]);
  EXPECT_EQ(out.flagged, 1);
  EXPECT_EQ(out.flags[1], 0);
  EXPECT_EQ(out.y[1], 0.1);
  step(0.51, 0.11, true);  // moves again
  EXPECT_EQ(out.flags[0], 0);
  EXPECT_EQ(out.y[0], 0.51);

  hc.sensor_stuck_s = 0.0;
  StuckSensorMonitor off;
  off.configure(hc, 0.01, 1);
  const double raw[1] = {0.5};
  for (int k = 0; k < 100; ++k) {
    out = {};
    off.apply(raw, true, out);
  }
  EXPECT_EQ(out.flags[0], 0);
}

TEST(FeedbackTimeoutMonitor, FlagsASilentNodeAndRecovers) {
  FeedbackTimeoutMonitor m;
  m.configure(0.05);
  m.start(0);
  EXPECT_FALSE(m.timed_out(0, 50'000'000));
  EXPECT_TRUE(m.timed_out(0, 50'000'001));
  m.feedback_received(0, 60'000'000);
  EXPECT_FALSE(m.timed_out(0, 100'000'000));
  EXPECT_TRUE(m.timed_out(1, 100'000'000));
}

// Second-order actuators (wn, zeta) as the plant has, a little off the monitor's nominal model
// (68 rad/s, 0.75 against 75, 0.7).
std::array<test::Servo, kSurfaces> actuators_off_nominal() {
  std::array<test::Servo, kSurfaces> act;
  for (auto& a : act) {
    a.wn = 68.0;
    a.zeta = 0.75;
  }
  return act;
}

// No false alarm with the default thresholds on actuators off the nominal model.
TEST(FrozenSurfaceMonitor, NoFalseAlarmOnAHealthyActuatorThenDetectsAFreeze) {
  HealthConfig hc;  // defaults: thresholds 0.005 rad / 0.05 rad/s, window 20 ms, model 75 rad/s
  hc.frozen_feedback_lag_s = 0.0;  // frames on time: judged on the model's newest state alone
  const double dt = 0.004;
  FrozenSurfaceMonitor m;
  m.configure(hc, dt);
  std::array<test::Servo, kSurfaces> act = actuators_off_nominal();
  std::array<double, kSurfaces> cmd{};
  std::array<double, kSurfaces> sent{};
  const int freeze_step = 1250;  // t = 5 s
  int detected = -1;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    // Tracking-task-like command: 0.1 rad at 0.5 Hz plus 0.02 rad at 3 Hz on every surface,
    // switched on at t = 0 (a step) and rate limited at 1.7 rad/s as the loop's limiter does.
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      const double want =
          0.1 * std::sin(2 * M_PI * 0.5 * t + i) + 0.02 * std::sin(2 * M_PI * 3.0 * t);
      const double step = 1.7 * dt;
      cmd[i] = std::clamp(want, sent[i] - step, sent[i] + step);
    }
    if (k == freeze_step) {
      act[1].frozen = true;
    }
    // The loop's order: last step's command has acted for one step, then it is measured.
    std::array<double, kSurfaces> pos{};
    std::array<double, kSurfaces> rate{};
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      act[i].step(sent[i], dt);
      pos[i] = act[i].x;
      rate[i] = act[i].v;
    }
    m.update(sent, pos, rate, {true, true, true});
    sent = cmd;
    if (k < freeze_step) {
      ASSERT_FALSE(m.frozen(0) || m.frozen(1) || m.frozen(2)) << "false alarm at step " << k;
    } else if (detected < 0 && m.frozen(1)) {
      detected = k;
    }
  }
  ASSERT_GE(detected, 0);
  EXPECT_LE((detected - freeze_step) * dt, 0.1);  // within 100 ms
  EXPECT_FALSE(m.frozen(0));
  EXPECT_FALSE(m.frozen(2));
}

// Over a bus the ECU samples on its own clock: for stretches its frame lands a step late (the
// loop then sees one frame twice, not fresh, and skips one when it catches up). Commands ramp
// at the rate limit, back and forth, so the surface is always accelerating or moving at
// 1.7 rad/s. Returns the step at which each surface was first latched frozen (-1: never).
std::array<int, kSurfaces> fly_with_late_frames(const HealthConfig& hc, int freeze_step,
                                                int steps) {
  const double dt = 0.004;
  FrozenSurfaceMonitor m;
  m.configure(hc, dt);
  std::array<test::Servo, kSurfaces> act = actuators_off_nominal();
  std::array<double, kSurfaces> sent{};
  std::array<double, kSurfaces> pos_now{}, rate_now{}, pos_before{}, rate_before{};
  std::array<int, kSurfaces> detected{-1, -1, -1};
  long last_frame = -1;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    if (k == freeze_step) {
      act[1].frozen = true;
    }
    pos_before = pos_now;
    rate_before = rate_now;
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      act[i].step(sent[i], dt);
      pos_now[i] = act[i].x;
      rate_now[i] = act[i].v;
    }
    const bool late = std::fmod(t, 0.7) > 0.4;  // late 0.3 s of every 0.7
    const long frame = late ? k - 1 : k;
    const bool fresh = frame != last_frame;
    last_frame = frame;
    m.update(sent, late ? pos_before : pos_now, late ? rate_before : rate_now,
             {fresh, fresh, fresh});
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      if (detected[i] < 0 && m.frozen(i)) {
        detected[i] = k;
      }
      const double want = std::sin(2 * M_PI * (1.3 + 0.4 * i) * t) > 0 ? 0.15 : -0.15;
      const double step = 1.7 * dt;
      sent[i] = std::clamp(want, sent[i] - step, sent[i] + step);
    }
  }
  return detected;
}

TEST(FrozenSurfaceMonitor, AFrameAStepLateIsNoFreeze) {
  HealthConfig hc;               // defaults: 4 ms of feedback lag allowed
  const int freeze_step = 1250;  // t = 5 s
  const std::array<int, kSurfaces> detected = fly_with_late_frames(hc, freeze_step, 2000);
  EXPECT_EQ(detected[0], -1);
  EXPECT_EQ(detected[2], -1);
  ASSERT_GE(detected[1], freeze_step) << "false alarm before the freeze";
  EXPECT_LE((detected[1] - freeze_step) * 0.004, 0.1);  // within 100 ms

  // The same flight judged against the model's newest state only: the healthy surfaces are
  // latched frozen, as the aileron was over vcan.
  hc.frozen_feedback_lag_s = 0.0;
  const std::array<int, kSurfaces> strict = fly_with_late_frames(hc, freeze_step, freeze_step);
  EXPECT_TRUE(strict[0] >= 0 || strict[1] >= 0 || strict[2] >= 0);
}

}  // namespace
}  // namespace midaas::fcs
