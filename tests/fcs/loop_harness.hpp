#pragma once
// A lockstep bench for the flight loop over the loopback HAL: sensor and pilot links, the real
// CAN codec on an in-process frame bus, and three actuator ECUs with second-order servos that
// answer every command with a feedback frame. One thread; SteppedClock time.

#include <array>
#include <cmath>
#include <memory>

#include "fcs/loop/flight_loop.hpp"
#include "hal/loopback/loopback_links.hpp"
#include "platform/timing/periodic_timer.hpp"
#include "platform/timing/stepped_clock.hpp"
#include "tests/fcs/servo.hpp"

namespace midaas::fcs::test {

class LoopHarness {
 public:
  explicit LoopHarness(const FcsConfig& config)
      : config_(config),
        clock_(platform::Nanoseconds{0}),
        timer_(clock_,
               platform::Nanoseconds(static_cast<std::int64_t>(config.loop.period_s * 1e9))),
        telemetry_(std::make_unique<TelemetryRing>()),
        excitation_(config.excitation, config.loop.period_s) {
    LoopPorts ports;
    ports.actuators = &actuators_.flight_side();
    ports.sensors = &sensors_.source();
    ports.pilot = &pilot_.source();
    ports.gains = &gains_;
    ports.telemetry = telemetry_.get();
    ports.clock = &clock_;
    ports.excitation = &excitation_;  // level 0 until a test sets one
    loop_ = std::make_unique<FlightLoop>(config, ports);
    sample_.count = static_cast<std::uint32_t>(config.loop.sensor_count);
    for (std::size_t i = 0; i < sample_.count; ++i) {
      sample_.valid.set(i);
    }
    timer_.start(platform::Nanoseconds{0});
    loop_->start(0);
  }

  // Sensor values for the next step; the harness publishes them stamped with the step time.
  hal::SensorSample& sample() { return sample_; }
  hal::PilotCommand& pilot() { return pilot_cmd_; }
  std::array<Servo, kSurfaces>& servos() { return servos_; }
  FlightLoop& loop() { return *loop_; }
  GainSlot& gain_slot() { return gains_; }
  TelemetryRing& telemetry() { return *telemetry_; }
  ExcitationSource& excitation() { return excitation_; }
  hal::loopback::LoopbackActuatorLink& actuator_link() { return actuators_; }
  std::array<bool, kSurfaces>& ecu_silent() { return ecu_silent_; }
  bool& publish_sensors() { return publish_sensors_; }

  // One lockstep frame: sensors published at the step time, loop step, ECUs apply and answer.
  void step() {
    const std::int64_t t = timer_.deadline(timer_.next_step()).count();
    if (publish_sensors_) {
      sample_.sequence += 1;
      sample_.publish_time_ns = t;
      sensors_.sink().publish(sample_);
    }
    pilot_cmd_.sequence += 1;
    pilot_cmd_.publish_time_ns = t;
    pilot_.sink().publish(pilot_cmd_);
    loop_->step(timer_.wait_next());
    hal::ActuatorCommand cmd;
    if (actuators_.plant_side().poll(t, cmd)) {
      last_command_ = cmd;
    }
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      servos_[i].step(last_command_.position_rad[i], config_.loop.period_s);
      if (!ecu_silent_[i]) {
        hal::SurfaceReport rep;
        rep.position_rad = servos_[i].x;
        rep.rate_rad_s = servos_[i].v;
        rep.status = hal::actuator_status::kEngaged;
        rep.time_ns = t + static_cast<std::int64_t>(config_.loop.period_s * 1e9);
        actuators_.plant_side().send_feedback(hal::surface_at(i), rep);
      }
    }
  }
  const hal::ActuatorCommand& last_command() const { return last_command_; }
  // Models a stall inside the frame (the host stopping the VM, a long step).
  void stall(std::int64_t ns) { clock_.advance(platform::Nanoseconds{ns}); }

 private:
  FcsConfig config_;
  platform::SteppedClock clock_;
  platform::PeriodicTimer timer_;
  hal::loopback::LoopbackActuatorLink actuators_;
  hal::loopback::LoopbackSensorLink sensors_;
  hal::loopback::LoopbackPilotLink pilot_;
  GainSlot gains_;
  std::unique_ptr<TelemetryRing> telemetry_;
  ExcitationSource excitation_;
  std::unique_ptr<FlightLoop> loop_;
  hal::SensorSample sample_{};
  hal::PilotCommand pilot_cmd_{};
  hal::ActuatorCommand last_command_{};
  std::array<Servo, kSurfaces> servos_{};
  std::array<bool, kSurfaces> ecu_silent_{};
  bool publish_sensors_ = true;
};

}  // namespace midaas::fcs::test
