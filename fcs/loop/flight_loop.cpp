#include "fcs/loop/flight_loop.hpp"

#include <limits>

#include "fcs/health/channel_flags.hpp"

namespace midaas::fcs {

FlightLoop::FlightLoop(const FcsConfig& config, const LoopPorts& ports)
    : config_(config),
      ports_(ports),
      dt_(config.loop.period_s),
      compute_(platform::Nanoseconds(static_cast<std::int64_t>(config.loop.period_s * 0.5e9))) {
  sas_.configure(config.sas, dt_);
  blender_.configure(config.gains.fade_time_s, dt_, config.loop.sensor_count);
  limiter_.configure(config.limits, dt_);
  validator_.configure(config.health, config.loop.sensor_count);
  stuck_.configure(config.health, config.loop.period_s, config.loop.sensor_count);
  consistency_.configure(config.health, dt_);
  frozen_.configure(config.health, dt_);
  feedback_timeout_.configure(config.health.feedback_timeout_s);
}

void FlightLoop::start(std::int64_t now_ns) {
  feedback_timeout_.start(now_ns);
  std::array<double, kInputs> trim{};
  trim[kThrottle] = config_.sas.throttle_trim;
  limiter_.reset(trim);
  sas_.reset();
  surface_flags_.fill(0);
  held_.fill(false);
  consistency_.reset();
  for (auto& s : counters_.first_flag_step) {
    s.store(std::numeric_limits<std::uint64_t>::max(), std::memory_order_relaxed);
  }
}

void FlightLoop::read_actuator_health(std::int64_t now_ns) {
  hal::ActuatorBus& bus = *ports_.actuators;
  bus.poll(now_ns);
  const bool bus_off = bus.stats().state == hal::BusState::kBusOff || bus.stats().link_down;
  std::array<double, kSurfaces> pos{};
  std::array<double, kSurfaces> rate{};
  std::array<bool, kSurfaces> fresh{};
  std::array<double, kSurfaces> sent{};
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    const hal::SurfaceFeedback& fb = bus.feedback(hal::surface_at(i));
    fresh[i] = fb.frames != feedback_frames_[i];
    if (fresh[i]) {
      feedback_frames_[i] = fb.frames;
      feedback_timeout_.feedback_received(i, now_ns);
    }
    pos[i] = fb.position_rad;
    rate[i] = fb.rate_rad_s;
    // The last command sent: what the ECU holds (InputLimiter::sent()).
    sent[i] = limiter_.previous()[i];
    record_.measured_position[i] = pos[i];
    record_.measured_rate[i] = rate[i];
  }
  frozen_.update(sent, pos, rate, fresh);
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    const hal::SurfaceFeedback& fb = bus.feedback(hal::surface_at(i));
    std::uint8_t f = 0;
    if (frozen_.frozen(i)) {
      f |= surface_flag::kFrozen;
    }
    if (feedback_timeout_.timed_out(i, now_ns)) {
      f |= surface_flag::kFeedbackTimeout;
    }
    if ((fb.status & hal::actuator_status::kFault) != 0) {
      f |= surface_flag::kEcuFault;
    }
    if (bus_off) {
      f |= surface_flag::kBusOff;
    }
    surface_flags_[i] = f;
    held_[i] = f != 0;
  }
}

void FlightLoop::step(const platform::PeriodicTimer::Tick& tick) {
  const std::int64_t now_ns = tick.woke.count();

  // Gains are adopted here and only here: at the frame boundary, before anything uses them.
  if (ports_.gains != nullptr) {
    ports_.gains->refresh();
    if (ports_.gains->version() != gain_slot_version_) {
      gain_slot_version_ = ports_.gains->version();
      blender_.offer(ports_.gains->value());
    }
  }
  const bool sas_only = sas_only_request_.load(std::memory_order_relaxed);
  if (sas_only && !sas_only_active_) {
    blender_.command_sas_only();
  }
  sas_only_active_ = sas_only;

  // Sensors: newest sample; its age decides staleness, its bits the source validity.
  if (ports_.sensors->latest(sample_)) {
    have_sample_ = true;
  }
  const std::size_t p = config_.loop.sensor_count;
  const bool count_ok = have_sample_ && sample_.count == p;
  const std::int64_t age_ns =
      count_ok ? now_ns - sample_.publish_time_ns : std::numeric_limits<std::int64_t>::max();
  for (std::size_t i = 0; i < p; ++i) {
    source_valid_[i] = count_ok && sample_.valid.test(i);
  }
  validator_.check(sample_.values.data(), source_valid_.data(), age_ns, validated_);
  stuck_.apply(sample_.values.data(), count_ok && sample_.sequence != checked_sequence_,
               validated_);
  checked_sequence_ = sample_.sequence;
  consistency_.apply(validated_);

  Stick stick;
  if (ports_.pilot != nullptr && ports_.pilot->latest(pilot_)) {
    stick.roll = pilot_.stick_roll;
    stick.pitch = pilot_.stick_pitch;
    stick.yaw = pilot_.pedal;
  }

  read_actuator_health(now_ns);
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    if (surface_flags_[i] != 0) {
      std::uint64_t unset = std::numeric_limits<std::uint64_t>::max();
      counters_.first_flag_step[i].compare_exchange_strong(unset, tick.step,
                                                           std::memory_order_relaxed);
      if (config_.health.sas_only_on_fault && blender_.mode() != GainMode::kSasOnly) {
        blender_.fault_sas_only();
      }
    }
  }

  sas_.step(stick, validated_.y.data(), validated_.usable.data(), limiter_.saturation(), held_,
            sas_out_);
  blender_.apply(validated_.y.data(), held_, midaas_);
  // Excitation only at healthy surfaces: a flagged one is being held. The others keep exciting,
  // so the aircraft as it now is can be identified without it.
  excitation_.fill(0.0);
  if (ports_.excitation != nullptr) {
    ports_.excitation->next(excitation_);
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      if (surface_flags_[i] != 0)
        excitation_[i] = 0.0;
    }
  }
  for (std::size_t i = 0; i < kInputs; ++i) {
    command_[i] = sas_out_.shaped_pilot[i] + sas_out_.feedback[i] + midaas_[i] + excitation_[i];
  }
  limiter_.apply(command_);

  out_.step = tick.step;
  out_.time_ns = now_ns;
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    out_.position_rad[i] = command_[i];
  }
  out_.throttle = command_[kThrottle];
  const hal::SendResult sent = ports_.actuators->send(out_);
  limiter_.sent(sent == hal::SendResult::kSent);
  if (sent != hal::SendResult::kSent) {
    counters_.send_failures.fetch_add(1, std::memory_order_relaxed);
  }

  const platform::Nanoseconds compute = ports_.clock->now() - tick.woke;
  compute_.record(compute);

  TelemetryRecord& r = record_;
  r.step = tick.step;
  r.deadline_ns = tick.deadline.count();
  r.lateness_ns = tick.lateness.count();
  r.compute_ns = compute.count();
  r.missed_periods = tick.missed_periods;
  r.sensor_sequence = sample_.sequence;
  r.sensor_age_ns = age_ns;
  r.sensor_count = static_cast<std::uint16_t>(p);
  r.sensors_flagged = validated_.flagged;
  r.gain_mode = static_cast<std::uint8_t>(blender_.mode());
  r.bus_state = static_cast<std::uint8_t>(ports_.actuators->stats().state);
  r.send_result = static_cast<std::uint8_t>(sent);
  r.bus_dropped = ports_.actuators->stats().dropped();
  r.commands_missed = 0;
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    const std::uint64_t missed = ports_.actuators->feedback(hal::surface_at(i)).commands_missed;
    r.commands_missed = missed > r.commands_missed ? missed : r.commands_missed;
  }
  r.gain_version = blender_.version();
  r.gains_rejected = blender_.rejected();
  r.gain_fade = blender_.fade_fraction();
  r.stick = {stick.roll, stick.pitch, stick.yaw};
  r.shaped_pilot = sas_out_.shaped_pilot;
  r.sas = sas_out_.feedback;
  r.midaas = midaas_;
  r.excitation = excitation_;
  r.command = command_;
  r.surface_flags = surface_flags_;
  for (std::size_t i = 0; i < p; ++i) {
    r.y[i] = sample_.values[i];
    r.sensor_flags[i] = validated_.flags[i];
  }
  if (ports_.telemetry != nullptr && !ports_.telemetry->try_push(r)) {
    counters_.telemetry_dropped.fetch_add(1, std::memory_order_relaxed);
  }

  std::uint32_t packed = 0;
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    packed |= static_cast<std::uint32_t>(surface_flags_[i]) << (8 * i);
  }
  counters_.surface_flags.store(packed, std::memory_order_relaxed);
  counters_.gain_version.store(blender_.version(), std::memory_order_relaxed);
  counters_.missed_periods.fetch_add(tick.missed_periods, std::memory_order_relaxed);
  counters_.last_step.store(tick.step, std::memory_order_relaxed);
  counters_.steps.fetch_add(1, std::memory_order_relaxed);
}

void FlightLoop::run(platform::PeriodicTimer& timer, const std::atomic<bool>& stop,
                     std::uint64_t max_steps) {
  std::uint64_t done = 0;
  while (!stop.load(std::memory_order_relaxed) && (max_steps == 0 || done < max_steps)) {
    step(timer.wait_next());
    ++done;
  }
}

}  // namespace midaas::fcs
