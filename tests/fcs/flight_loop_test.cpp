// The flight loop over the loopback HAL (real CAN codec, in-process frame bus) in lockstep:
// no allocation over 10 000 steps with the HAL calls, bit-for-bit repeatability, flagged channels
// out of G y, gain adoption at a step boundary with a fade, frozen-surface and silent-ECU
// detection with the surface held out of the allocation, stale sensors, missed periods, refused
// sets and damaged frames counted in the record.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include "fcs/health/channel_flags.hpp"
#include "hal/can/bus_state_machine.hpp"
#include "hal/can/codec.hpp"
#include "platform/testing/allocation_counter.hpp"
#include "tests/fcs/loop_harness.hpp"

namespace midaas::fcs {
namespace {

using test::LoopHarness;

constexpr std::size_t kP = 12;

FcsConfig test_config() {
  FcsConfig c;
  c.loop.period_s = 0.004;
  c.loop.sensor_count = kP;
  c.sas.roll = {.stick_to_rate = 1.0, .stick_to_surface = 0.05, .kp = 0.2, .ki = 0.5};
  c.sas.pitch = {.stick_to_rate = 0.3, .stick_to_surface = -0.05, .kp = -0.5, .ki = -1.0};
  c.sas.yaw_damper_gain = 0.5;
  c.sas.throttle_kp = 0.01;
  c.sas.throttle_trim = 0.5;
  for (auto& l : c.limits) {
    l = {.min = -0.4, .max = 0.4, .rate = 2.0};
  }
  c.limits[kThrottle] = {.min = 0.0, .max = 1.0, .rate = 1.0};
  c.gains.fade_time_s = 0.2;
  return c;
}

GainSet test_gains(std::uint64_t version) {
  GainSet g;
  g.version = version;
  g.inputs = kInputs;
  g.sensors = kP;
  g.valid = true;
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    for (std::size_t j = 4; j < kP; ++j) {
      g.at(i, j) = 0.01 * static_cast<double>((i + 1) * (j % 5)) - 0.02;
    }
  }
  return g;
}

// Sensors and sticks that keep every path busy: rates, speed and "structural" channels.
void drive(LoopHarness& h, int k) {
  const double t = k * 0.004;
  hal::SensorSample& s = h.sample();
  for (std::size_t j = 0; j < kP; ++j) {
    s.values[j] = 0.1 * std::sin(0.7 * t * static_cast<double>(j + 1)) +
                  0.02 * std::sin(40.0 * t + static_cast<double>(j));
  }
  h.pilot().stick_roll = 0.5 * std::sin(2.0 * t);
  h.pilot().stick_pitch = 0.3 * std::sin(1.3 * t);
  h.pilot().pedal = 0.1 * std::sin(0.9 * t);
}

TEST(FlightLoop, NoAllocationOverTenThousandStepsWithHal) {
  LoopHarness h(test_config());
  h.gain_slot().publish(test_gains(1));
  for (int k = 0; k < 100; ++k) {
    drive(h, k);
    h.step();
  }
  std::uint64_t drained = 0;
  platform::ScopedAllocationCheck check;
  for (int k = 100; k < 10'100; ++k) {
    drive(h, k);
    h.step();
    if (k % 64 == 0) {
      drained += h.telemetry().drain([](const TelemetryRecord&) {});
    }
    if (k == 5000) {
      h.gain_slot().publish(test_gains(2));  // an adoption + fade inside the checked region
    }
  }
  EXPECT_TRUE(check.clean()) << check.allocations() << " allocations, " << check.bytes()
                             << " bytes";
  // The clean region above only means something if the guard sees allocations in this binary:
  // one operator new, and where malloc is interposed (not under ASan/TSan) one malloc.
  {
    const platform::ScopedAllocationCheck probe;
    int* volatile object = new int(0);  // volatile: neither call can be elided
    delete object;
    EXPECT_EQ(probe.allocations(), 1u) << "the allocation guard does not see operator new";
  }
  if (platform::AllocationCounter::counts_malloc()) {
    const platform::ScopedAllocationCheck probe;
    void* volatile block = std::malloc(64);
    std::free(block);
    EXPECT_EQ(probe.allocations(), 1u) << "the allocation guard does not see malloc";
  }
  EXPECT_GT(drained, 9000u);
  EXPECT_EQ(h.loop().counters().steps.load(), 10'100u);
  EXPECT_EQ(h.loop().gains().version(), 2u);
  EXPECT_EQ(h.loop().counters().send_failures.load(), 0u);
}

std::vector<TelemetryRecord> fly(int steps) {
  LoopHarness h(test_config());
  h.gain_slot().publish(test_gains(1));
  std::vector<TelemetryRecord> out;
  for (int k = 0; k < steps; ++k) {
    drive(h, k);
    h.step();
    h.telemetry().drain([&](const TelemetryRecord& r) { out.push_back(r); });
  }
  return out;
}

TEST(FlightLoop, LockstepIsBitForBitRepeatable) {
  const auto a = fly(1500);
  const auto b = fly(1500);
  ASSERT_EQ(a.size(), 1500u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(std::memcmp(a[k].command.data(), b[k].command.data(), sizeof(a[k].command)), 0)
        << "step " << k;
    ASSERT_EQ(std::memcmp(a[k].measured_position.data(), b[k].measured_position.data(),
                          sizeof(a[k].measured_position)),
              0);
  }
  // And the run is not trivially constant: the surfaces moved.
  EXPECT_GT(std::fabs(a[700].command[kAileron] - a[300].command[kAileron]), 1e-3);
}

TEST(FlightLoop, FlaggedChannelContributesNothingToGy) {
  FcsConfig c = test_config();
  c.sas.enabled = false;
  c.gains.fade_time_s = 0.0;
  LoopHarness h(c);
  GainSet g;
  g.version = 1;
  g.inputs = kInputs;
  g.sensors = kP;
  g.valid = true;
  g.at(kAileron, 5) = 0.1;
  g.at(kRudder, 6) = 0.2;
  h.gain_slot().publish(g);
  h.sample().values[5] = 2.0;
  h.sample().values[6] = 1.0;
  h.step();
  EXPECT_DOUBLE_EQ(h.loop().last_record().midaas[kAileron], -0.2);
  EXPECT_DOUBLE_EQ(h.loop().last_record().midaas[kRudder], -0.2);
  h.sample().values[5] = std::numeric_limits<double>::quiet_NaN();
  h.sample().values[6] = 5000.0;  // beyond sensor_abs_limit
  h.step();
  const TelemetryRecord& r = h.loop().last_record();
  EXPECT_EQ(r.midaas[kAileron], 0.0);
  EXPECT_EQ(r.midaas[kRudder], 0.0);
  EXPECT_EQ(r.sensor_flags[5], sensor_flag::kNotFinite);
  EXPECT_EQ(r.sensor_flags[6], sensor_flag::kOutOfRange);
  EXPECT_EQ(r.sensors_flagged, 2);
  h.sample().values[5] = 2.0;
  h.sample().values[6] = 1.0;
  h.sample().valid.reset(5);  // the sensor unit withdraws channel 5
  h.step();
  EXPECT_EQ(h.loop().last_record().midaas[kAileron], 0.0);
  EXPECT_DOUBLE_EQ(h.loop().last_record().midaas[kRudder], -0.2);
}

TEST(FlightLoop, GainAdoptedAtStepBoundaryThenFaded) {
  LoopHarness h(test_config());  // fade 0.2 s = 50 steps
  for (int k = 0; k < 10; ++k) {
    drive(h, k);
    h.step();
  }
  EXPECT_EQ(h.loop().last_record().gain_version, 0u);
  EXPECT_EQ(h.loop().last_record().gain_mode, static_cast<std::uint8_t>(GainMode::kSasOnly));
  h.gain_slot().publish(test_gains(7));
  drive(h, 10);
  h.step();
  EXPECT_EQ(h.loop().last_record().gain_version, 7u);
  EXPECT_EQ(h.loop().last_record().gain_mode, static_cast<std::uint8_t>(GainMode::kFading));
  for (int k = 11; k < 70; ++k) {
    drive(h, k);
    h.step();
  }
  EXPECT_EQ(h.loop().last_record().gain_mode, static_cast<std::uint8_t>(GainMode::kMidaas));
  h.loop().request_sas_only(true);
  for (int k = 70; k < 130; ++k) {
    drive(h, k);
    h.step();
  }
  EXPECT_EQ(h.loop().last_record().gain_mode, static_cast<std::uint8_t>(GainMode::kSasOnly));
  for (double m : h.loop().last_record().midaas) {
    EXPECT_EQ(m, 0.0);
  }
}

// A refused set and a damaged feedback frame show in the record of the step they happen in; the
// gains in force stay those of the last good set.
TEST(FlightLoop, RefusedSetsAndDroppedFramesAreCountedInTheRecord) {
  LoopHarness h(test_config());
  h.gain_slot().publish(test_gains(3));
  for (int k = 0; k < 5; ++k) {
    drive(h, k);
    h.step();
  }
  EXPECT_EQ(h.loop().last_record().gains_rejected, 0u);
  EXPECT_EQ(h.loop().last_record().bus_dropped, 0u);
  GainSet nan = test_gains(4);
  nan.at(1, 5) = std::numeric_limits<double>::quiet_NaN();
  h.gain_slot().publish(nan);
  hal::can::CanFrame bad = hal::can::encode_feedback({});
  bad.data[2] ^= 0x04;  // the CRC no longer matches
  ASSERT_EQ(h.actuator_link().tap().send(bad), hal::can::TxStatus::kOk);
  drive(h, 5);
  h.step();
  EXPECT_EQ(h.loop().last_record().gains_rejected, 1u);
  EXPECT_EQ(h.loop().last_record().gain_version, 3u);
  EXPECT_EQ(h.loop().last_record().bus_dropped, 1u);
  for (double c : h.loop().last_record().command) {
    EXPECT_TRUE(std::isfinite(c));
  }
}

TEST(FlightLoop, FrozenSurfaceDetectedWithin100msAndHeldOutOfAllocation) {
  LoopHarness h(test_config());
  h.gain_slot().publish(test_gains(1));
  const int freeze = 1250;  // t = 5 s
  int detected = -1;
  for (int k = 0; k < 1600; ++k) {
    drive(h, k);
    if (k == freeze) {
      h.servos()[kAileron].frozen = true;
    }
    h.step();
    const TelemetryRecord& r = h.loop().last_record();
    if (k < freeze) {
      ASSERT_EQ(r.surface_flags[kAileron], 0) << "false alarm at step " << k;
    } else if (detected < 0 && (r.surface_flags[kAileron] & surface_flag::kFrozen) != 0) {
      detected = k;
    }
  }
  ASSERT_GE(detected, 0) << "frozen aileron never detected";
  EXPECT_LE((detected - freeze) * 0.004, 0.1);
  const TelemetryRecord& r = h.loop().last_record();
  EXPECT_EQ(r.midaas[kAileron], 0.0);  // its row of G is out
  EXPECT_EQ(r.sas[kAileron], 0.0);     // and its SAS loop
  EXPECT_NE(r.midaas[kRudder], 0.0);   // the others keep flying
  EXPECT_EQ(r.surface_flags[kRudder], 0);
  EXPECT_EQ(r.surface_flags[kStabilator], 0);
  EXPECT_EQ(h.loop().counters().first_flag_step[kAileron].load(),
            static_cast<std::uint64_t>(detected));
}

// The identification excitation stops at a flagged surface only: the others keep exciting, so
// the aircraft as it now is can be identified without it.
TEST(FlightLoop, ExcitationStopsAtAFlaggedSurfaceOnly) {
  LoopHarness h(test_config());
  h.excitation().set_rms(0.001);  // small: the bench servo is not the model the monitor holds
  const int freeze = 500;
  for (int k = 0; k < 1000; ++k) {
    drive(h, k);
    if (k == freeze)
      h.servos()[kAileron].frozen = true;
    h.step();
    const TelemetryRecord& r = h.loop().last_record();
    if (k < freeze) {
      ASSERT_NE(r.excitation[kAileron], 0.0) << "step " << k;
    } else if (r.surface_flags[kAileron] != 0) {
      ASSERT_EQ(r.excitation[kAileron], 0.0) << "step " << k;
      ASSERT_NE(r.excitation[kRudder], 0.0) << "step " << k;
      ASSERT_NE(r.excitation[kStabilator], 0.0) << "step " << k;
    }
  }
  EXPECT_NE(h.loop().last_record().surface_flags[kAileron], 0);
}

// While the bus is off no command reaches an ECU (it holds the last one it got): the frozen
// monitor must not judge the surfaces against commands that never left, or every healthy surface
// is latched frozen when the feedback returns; and the first command after the outage must be
// within one rate step of the held one, not a jump by everything computed meanwhile.
TEST(FlightLoop, BusOffDoesNotMakeHealthySurfacesLookFrozenNorJump) {
  LoopHarness h(test_config());
  for (int k = 0; k < 50; ++k) {
    drive(h, k);
    h.step();
  }
  ASSERT_EQ(h.actuator_link().tap().send(hal::can::make_bus_off_frame()), hal::can::TxStatus::kOk);
  bool was_off = false;
  hal::ActuatorCommand held = h.last_command();
  const double quantum = 1e-4;      // the wire's position step
  for (int k = 50; k < 250; ++k) {  // 100 ms bus-off, then 700 ms of flight
    drive(h, k);
    h.step();
    was_off = was_off || (h.loop().surface_flags(0) & surface_flag::kBusOff) != 0;
    // What the ECUs get never moves faster than the rate limit, across the outage too.
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      EXPECT_LE(std::fabs(h.last_command().position_rad[i] - held.position_rad[i]),
                test_config().limits[i].rate * 0.004 + quantum)
          << "surface " << i << " step " << k;
    }
    held = h.last_command();
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      EXPECT_EQ(h.loop().surface_flags(i) & surface_flag::kFrozen, 0)
          << "surface " << i << " step " << k;
    }
  }
  EXPECT_TRUE(was_off);
  EXPECT_EQ(h.loop().surface_flags(0), 0);
}

TEST(FlightLoop, SilentEcuTimesOutAndIsHeldOut) {
  LoopHarness h(test_config());  // feedback timeout 50 ms
  h.gain_slot().publish(test_gains(1));
  int detected = -1;
  for (int k = 0; k < 700; ++k) {
    drive(h, k);
    if (k == 500) {
      h.ecu_silent()[kRudder] = true;  // the rudder ECU is unplugged
    }
    h.step();
    const TelemetryRecord& r = h.loop().last_record();
    if (k < 500) {
      ASSERT_EQ(r.surface_flags[kRudder], 0);
    } else if (detected < 0 && (r.surface_flags[kRudder] & surface_flag::kFeedbackTimeout)) {
      detected = k;
    }
  }
  ASSERT_GE(detected, 0);
  // Last frame at step 499 (received at 500); timeout after 50 ms -> flagged by step 513.
  EXPECT_LE(detected - 500, 14);
  EXPECT_GE(detected - 500, 12);
  EXPECT_EQ(h.loop().last_record().midaas[kRudder], 0.0);
  EXPECT_EQ(h.loop().last_record().surface_flags[kAileron], 0);
}

TEST(FlightLoop, StaleSensorsFlagEveryChannel) {
  LoopHarness h(test_config());  // stale after 20 ms
  h.gain_slot().publish(test_gains(1));
  for (int k = 0; k < 100; ++k) {
    drive(h, k);
    h.step();
  }
  EXPECT_EQ(h.loop().last_record().sensors_flagged, 0);
  h.publish_sensors() = false;
  for (int k = 100; k < 106; ++k) {
    h.step();
  }
  EXPECT_EQ(h.loop().last_record().sensors_flagged, kP);
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    EXPECT_EQ(h.loop().last_record().midaas[i], 0.0);
  }
}

TEST(FlightLoop, MissedPeriodsAreCountedAndTheGridHolds) {
  LoopHarness h(test_config());
  for (int k = 0; k < 10; ++k) {
    h.step();
  }
  h.stall(10'000'000);  // 10 ms stall: 2.5 periods
  h.step();
  const TelemetryRecord& r = h.loop().last_record();
  EXPECT_EQ(r.missed_periods, 2u);
  EXPECT_EQ(r.step, 12u);                    // grid index skips the missed periods
  EXPECT_EQ(r.deadline_ns, 12 * 4'000'000);  // on the grid, no drift
  h.step();
  EXPECT_EQ(h.loop().last_record().step, 13u);  // no catch-up burst
  EXPECT_EQ(h.loop().counters().missed_periods.load(), 2u);
}

}  // namespace
}  // namespace midaas::fcs
