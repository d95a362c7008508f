#include "tests/fault_campaign/campaign_flight.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "fcs/app/sensor_consistency_setup.hpp"
#include "fcs/config/fcs_config.hpp"
#include "fcs/health/channel_flags.hpp"
#include "fcs/loop/flight_loop.hpp"
#include "hal/can/bus_state_machine.hpp"
#include "hal/can/can_actuator_bus.hpp"
#include "hal/can/can_ecu_bus.hpp"
#include "hal/can/codec.hpp"
#include "hal/can/faulty_frame_transport.hpp"
#include "hal/can/frame_profile.hpp"
#include "hal/can/loopback_frame_bus.hpp"
#include "hal/loopback/loopback_links.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"
#include "plant_sim/node/plant_station.hpp"
#include "platform/timing/periodic_timer.hpp"
#include "platform/timing/stepped_clock.hpp"
#include "tests/fault_campaign/fault_events.hpp"
#include "tests/fault_campaign/lossy_sensor_sink.hpp"

namespace midaas::campaign {
namespace {

namespace can = hal::can;
using fcs::TelemetryRecord;

class CampaignRig {
 public:
  CampaignRig(const fcs::FcsConfig& config, plant::node::PlantStation station,
              const fcs::SensorConsistencyBasis& consistency, const std::vector<Fault>& faults,
              CampaignResult& result)
      : config_(config),
        consistency_(consistency),
        station_(std::move(station)),
        result_(result),
        period_ns_(static_cast<std::int64_t>(std::llround(config.loop.period_s * 1e9))),
        timer_(clock_, platform::Nanoseconds(period_ns_)),
        fcs_bus_(bus_.endpoint(0), can::CanBusConfig{}),
        faulty_(bus_.endpoint(1), clock_),
        ecu_(faulty_, can::CanBusConfig{}),
        tap_(bus_.endpoint(2)),
        sensors_out_(sensors_.sink()),
        slot_(std::make_unique<fcs::GainSlot>()),
        ring_(std::make_unique<fcs::TelemetryRing>()) {
    for (std::size_t i = 0; i < faults.size(); ++i) {
      const std::int64_t next =
          i + 1 < faults.size() ? faults[i + 1].step : std::numeric_limits<std::int64_t>::max();
      result_.detections.push_back({faults[i], next, -1, -1});
    }
    fcs::LoopPorts ports;
    ports.actuators = &fcs_bus_;
    ports.sensors = &sensors_.source();
    ports.pilot = &pilot_.source();
    ports.gains = slot_.get();
    ports.telemetry = ring_.get();
    ports.clock = &clock_;
    loop_ = std::make_unique<fcs::FlightLoop>(config_, ports);
    loop_->use_sensor_consistency(consistency_);
  }

  void fly(std::int64_t steps) {
    timer_.start(platform::Nanoseconds{0});
    loop_->start(0);
    publish_good_set();
    for (std::int64_t k = 0; k < steps; ++k) {
      const std::int64_t t_ns = timer_.deadline(timer_.next_step()).count();
      inject_due(k);
      station_.publish(sensors_out_, &pilot_.sink(), ecu_, t_ns);
      loop_->step(timer_.wait_next());
      const bool got = station_.receive(ecu_, t_ns);
      station_.advance();
      ring_->drain([&](const TelemetryRecord& r) { check(r, k, got); });
    }
    const fcs::LoopCounters& n = loop_->counters();
    if (n.steps.load() != static_cast<std::uint64_t>(steps) || n.missed_periods.load() != 0 ||
        n.telemetry_dropped.load() != 0) {
      fail(steps, "loop counters: " + std::to_string(n.steps.load()) + " steps, " +
                      std::to_string(n.missed_periods.load()) + " missed periods, " +
                      std::to_string(n.telemetry_dropped.load()) + " records dropped");
    }
    if (records_ != steps)
      fail(steps, "telemetry held " + std::to_string(records_) + " records");
    if (withheld_budget_ != 0)
      fail(steps, std::to_string(withheld_budget_) + " damaged command frames never withheld");
    const auto crc = [&](FaultKind kind) {
      std::uint64_t n = 0;
      for (const Detection& d : result_.detections)
        n += d.fault.kind == kind ? d.fault.frames : 0;
      return n;
    };
    if (ecu_.stats().drop_crc != crc(FaultKind::kCommandCorrupt))
      fail(steps, "ECU refused " + std::to_string(ecu_.stats().drop_crc) + " command frames");
    if (fcs_bus_.stats().drop_crc != crc(FaultKind::kFeedbackCorrupt))
      fail(steps, "flight bus refused " + std::to_string(fcs_bus_.stats().drop_crc) + " frames");
    const plant::node::FlightTruth truth = station_.truth();
    result_.flight_stable = truth.stable;
    if (!truth.stable)
      fail(steps, "flight not stable: " + truth.verdict);
  }

 private:
  void fail(std::int64_t step, const std::string& what) {
    if (result_.failures.size() < 40)
      result_.failures.push_back("step " + std::to_string(step) + ": " + what);
  }

  // A set shaped for the loop, under a new version, all gains zero.
  fcs::GainSet& stage_set() {
    staged_ = fcs::GainSet{};
    staged_.version = ++version_;
    staged_.inputs = static_cast<std::uint16_t>(fcs::kInputs);
    staged_.sensors = static_cast<std::uint16_t>(config_.loop.sensor_count);
    staged_.valid = true;
    return staged_;
  }

  // A zero-gain set is inside every envelope (it is the SAS the envelope judges against): the
  // loop must adopt it.
  void publish_good_set() {
    good_version_ = stage_set().version;
    ++result_.good_sets;
    slot_->publish(staged_);
  }

  // What reaches the slot when a cycle goes wrong: a set its envelope refused (marked not valid,
  // and far outside any gain bound), one with a NaN gain marked valid, one sized for another
  // sensor count.
  void publish_bad_set(FaultKind kind) {
    fcs::GainSet& g = stage_set();
    if (kind == FaultKind::kGainRefused) {
      g.valid = false;
      g.at(0, 0) = 1.0e3;
    } else if (kind == FaultKind::kGainNotFinite) {
      g.at(1, 7) = std::nan("");
    } else {
      g.sensors = static_cast<std::uint16_t>(g.sensors - 1);
    }
    ++result_.bad_sets;
    slot_->publish(g);
  }

  void inject_due(std::int64_t k) {
    for (Detection& d : result_.detections) {
      const Fault& f = d.fault;
      if (f.step == k + 100 &&
          (f.kind == FaultKind::kGainRefused || f.kind == FaultKind::kGainNotFinite ||
           f.kind == FaultKind::kGainMisShaped)) {
        publish_good_set();  // a good set before each bad one: there is something to keep
      }
      if (f.step != k)
        continue;
      before_[&d - result_.detections.data()] = {last_, ecu_.stats().drop_crc};
      const std::uint32_t fb = can::profile::feedback_id(hal::surface_at(f.target));
      switch (f.kind) {
        case FaultKind::kFeedbackLoss:
          faulty_.inject({.kind = can::FrameFaultKind::kDrop, .id = fb, .frames = f.frames});
          break;
        case FaultKind::kFeedbackCorrupt:
          faulty_.inject({.kind = can::FrameFaultKind::kCorrupt,
                          .id = fb,
                          .frames = f.frames,
                          .byte = f.byte,
                          .bit = f.bit});
          break;
        case FaultKind::kFeedbackDelay:
          faulty_.inject({.kind = can::FrameFaultKind::kDelay,
                          .id = fb,
                          .frames = 1,
                          .delay_ns = f.duration * period_ns_});
          break;
        case FaultKind::kCommandCorrupt:
        case FaultKind::kCommandLoss:
          faulty_.inject({.kind = f.kind == FaultKind::kCommandLoss ? can::FrameFaultKind::kDrop
                                                                    : can::FrameFaultKind::kCorrupt,
                          .direction = can::FrameDirection::kReceive,
                          .id = can::profile::kCommandId,
                          .frames = f.frames,
                          .byte = f.byte,
                          .bit = f.bit});
          withheld_budget_ += f.frames;
          break;
        case FaultKind::kBusOff:
          tap_.send(can::make_bus_off_frame());
          break;
        case FaultKind::kSampleDrop:
          sensors_out_.lose(f.frames);
          break;
        case FaultKind::kGainRefused:
        case FaultKind::kGainNotFinite:
        case FaultKind::kGainMisShaped:
          publish_bad_set(f.kind);
          break;
        case FaultKind::kSensorNan:
        case FaultKind::kSensorStuck:
        case FaultKind::kSensorBias:
        case FaultKind::kSurfaceFrozen:
          break;  // scenario events, in the plant
      }
    }
  }

  struct Before {
    TelemetryRecord record;
    std::uint64_t ecu_drop_crc = 0;
  };

  bool shows(const Detection& d, const Before& b, const TelemetryRecord& r) const {
    const Fault& f = d.fault;
    const auto rose = [&](std::uint8_t now, std::uint8_t then, std::uint8_t bit) {
      return (now & bit) != 0 && (then & bit) == 0;
    };
    const std::size_t s = f.target < fcs::kSurfaces ? f.target : 0;
    switch (f.kind) {
      case FaultKind::kFeedbackLoss:
      case FaultKind::kFeedbackDelay:
        return rose(r.surface_flags[s], b.record.surface_flags[s],
                    fcs::surface_flag::kFeedbackTimeout);
      case FaultKind::kFeedbackCorrupt:
        return r.bus_dropped > b.record.bus_dropped;
      case FaultKind::kCommandCorrupt:
        return ecu_.stats().drop_crc > b.ecu_drop_crc;
      case FaultKind::kBusOff:
        return r.bus_state == static_cast<std::uint8_t>(hal::BusState::kBusOff) &&
               rose(r.surface_flags[0], b.record.surface_flags[0], fcs::surface_flag::kBusOff);
      case FaultKind::kSampleDrop:
        return r.sensor_sequence == last_.sensor_sequence;  // the same sample again
      case FaultKind::kSensorNan:
        return (r.sensor_flags[f.target] & fcs::sensor_flag::kNotFinite) != 0;
      case FaultKind::kCommandLoss:
        return r.commands_missed > b.record.commands_missed;
      case FaultKind::kSensorStuck:
        return (r.sensor_flags[f.target] & fcs::sensor_flag::kStuck) != 0;
      case FaultKind::kSensorBias:
        return inconsistent_near(r, f.target);
      case FaultKind::kSurfaceFrozen:
        return rose(r.surface_flags[s], b.record.surface_flags[s], fcs::surface_flag::kFrozen);
      case FaultKind::kGainRefused:
      case FaultKind::kGainNotFinite:
      case FaultKind::kGainMisShaped:
        return r.gains_rejected > b.record.gains_rejected;
    }
    return false;
  }

  // A frozen surface can be told from a healthy one only while it is frozen and its command
  // moves. Observable here: away from where it froze by twice the monitor's position threshold,
  // faster than twice its rate threshold, for its window plus the nominal actuator's lag
  // (1 / (zeta wn), the time the monitor's model needs to follow the command).
  bool freeze_observable(const Detection& d, const TelemetryRecord& before,
                         const TelemetryRecord& r, std::int64_t k) {
    const std::size_t s = d.fault.target;
    const fcs::HealthConfig& h = config_.health;
    const double rate = std::fabs(r.command[s] - last_.command[s]) / config_.loop.period_s;
    const bool moving =
        k < d.fault.step + d.fault.duration &&
        std::fabs(r.command[s] - before.measured_position[s]) > 2.0 * h.frozen_position_threshold &&
        rate > 2.0 * h.frozen_rate_threshold;
    moving_steps_[s] = moving ? moving_steps_[s] + 1 : 0;
    const double lag_s = 1.0 / (h.actuator_damping * h.actuator_bandwidth_rad_s);
    return moving_steps_[s] * config_.loop.period_s >= h.frozen_window_s + lag_s - 1e-9;
  }

  // A bias shows once it is twice the smallest the consistency check flags: on a channel with
  // less redundancy than that, the nominal model's error (it is not the truth flown) can hide it.
  bool bias_observable(const Detection& d) const {
    const double bias = std::fabs(sensor_bias(station_.model(), d.fault.target, d.fault.sign));
    return bias >= 2.0 * fcs::smallest_flagged_bias(consistency_, config_.health, d.fault.target);
  }

  // A channel shows stuck only once it has repeated for the stuck check's time.
  bool stuck_observable(const Detection& d) const {
    return static_cast<double>(d.fault.duration) * config_.loop.period_s >
           config_.health.sensor_stuck_s + config_.loop.period_s;
  }

  // |cos| of the angle between two channels' parity directions: a bias on one gives the other
  // this share of its statistic.
  double parity_cosine(std::size_t i, std::size_t j) const {
    const fcs::SensorConsistencyBasis& b = consistency_;
    double q = i == j ? 1.0 : 0.0;
    for (std::size_t c = 0; c < b.rank; ++c)
      q -= b.basis[c * b.sensors + i] * b.basis[c * b.sensors + j];
    return std::fabs(q) * b.inv_parity_rms[i] * b.inv_parity_rms[j];
  }

  // The same channel, or one it can hardly be told from (parity |cos| >= 0.8: wingtip roll rate
  // and heave velocity, the two fin roll rates): the nominal model's error, not the fault,
  // decides which of the two reads worse.
  bool partners(std::size_t i, std::size_t j) const { return i == j || parity_cosine(i, j) >= 0.8; }

  // The consistency flag on `channel` or a partner of it.
  bool inconsistent_near(const TelemetryRecord& r, std::size_t channel) const {
    for (std::size_t i = 0; i < config_.loop.sensor_count; ++i) {
      if ((r.sensor_flags[i] & fcs::sensor_flag::kInconsistent) != 0 && partners(channel, i))
        return true;
    }
    return false;
  }

  // The consistency flag is reported only, but it must not cry wolf: on a channel only while the
  // campaign makes it or a partner read wrong or not at all (a bias; a stuck value before the stuck
  // check flags it; NaN: the partner left carries the pair's model error alone), or while the
  // low-pass forgets that (0.5 s after).
  bool misread_by_campaign(std::size_t channel, std::int64_t k) const {
    const auto settle = static_cast<std::int64_t>(std::ceil(0.5 / config_.loop.period_s));
    return std::any_of(result_.detections.begin(), result_.detections.end(), [&](const auto& d) {
      const bool sensor = d.fault.kind == FaultKind::kSensorBias ||
                          d.fault.kind == FaultKind::kSensorStuck ||
                          d.fault.kind == FaultKind::kSensorNan;
      return sensor && partners(d.fault.target, channel) && d.fault.step <= k &&
             k <= d.fault.step + d.fault.duration + settle;
    });
  }

  bool frozen_by_campaign(std::size_t surface, std::int64_t k) const {
    return std::any_of(result_.detections.begin(), result_.detections.end(), [&](const auto& d) {
      return d.fault.kind == FaultKind::kSurfaceFrozen && d.fault.target == surface &&
             d.fault.step <= k;
    });
  }

  void check_command(const TelemetryRecord& r, std::int64_t k, bool got) {
    for (std::size_t i = 0; i < fcs::kInputs; ++i) {
      const fcs::InputLimit& l = config_.limits[i];
      if (!(r.command[i] >= l.min && r.command[i] <= l.max))
        fail(k, "command " + std::to_string(i) + " = " + std::to_string(r.command[i]));
    }
    if (got) {
      ++result_.commands_applied;
      const hal::ActuatorCommand& c = station_.held_command();
      for (std::size_t i = 0; i < fcs::kSurfaces; ++i) {
        if (c.position_rad[i] != can::quantize_command_position(r.command[i]))
          fail(k, "the ECU applied a command the loop did not send");
      }
      if (c.throttle != can::quantize_throttle(r.command[fcs::kThrottle]))
        fail(k, "the ECU applied a throttle the loop did not send");
      return;
    }
    ++result_.commands_withheld;
    if (r.send_result != static_cast<std::uint8_t>(hal::SendResult::kSent))
      return;  // not sent (bus-off): nothing to apply
    if (withheld_budget_ == 0) {
      fail(k, "a command sent was not applied and no fault explains it");
      return;
    }
    --withheld_budget_;
  }

  void check(const TelemetryRecord& r, std::int64_t k, bool got) {
    ++records_;
    if (r.step != static_cast<std::uint64_t>(k) || r.lateness_ns != 0 || r.missed_periods != 0)
      fail(k, "step " + std::to_string(r.step) + " late or out of order");
    check_command(r, k, got);
    if (r.gain_version != good_version_ && r.gain_version != 0)
      fail(k, "gain version " + std::to_string(r.gain_version) + " in force is not a good set");
    else if (r.gain_version != good_version_)
      fail(k, "good set " + std::to_string(good_version_) + " not adopted");
    // A frozen flag latches and takes the surface out of the control laws: it may rise only on a
    // surface the campaign froze.
    for (std::size_t i = 0; i < fcs::kSurfaces; ++i) {
      const bool rose = (r.surface_flags[i] & fcs::surface_flag::kFrozen) != 0 &&
                        (last_.surface_flags[i] & fcs::surface_flag::kFrozen) == 0;
      if (rose && !frozen_by_campaign(i, k))
        fail(k, "surface " + std::to_string(i) + " flagged frozen, none was frozen");
    }
    for (std::size_t i = 0; i < config_.loop.sensor_count; ++i) {
      if ((r.sensor_flags[i] & fcs::sensor_flag::kInconsistent) != 0 && !misread_by_campaign(i, k))
        fail(k, "sensor " + std::to_string(i) + " flagged inconsistent, it read right");
    }
    for (std::size_t i = 0; i < result_.detections.size(); ++i) {
      Detection& d = result_.detections[i];
      // Evidence counts until the next fault starts, or its bound has run out.
      const std::int64_t bound =
          result_.expectations[static_cast<std::size_t>(d.fault.kind)].bound_steps;
      const std::int64_t end =
          std::max(d.until_step, d.observable_step >= 0 ? d.observable_step + bound + 1 : 0);
      if (d.fault.step > k || k >= end || d.detected_step >= 0)
        continue;
      const auto b = before_.find(i);
      if (d.observable_step < 0 && b != before_.end() &&
          (d.fault.kind != FaultKind::kSurfaceFrozen ||
           freeze_observable(d, b->second.record, r, k)) &&
          (d.fault.kind != FaultKind::kSensorBias || bias_observable(d)) &&
          (d.fault.kind != FaultKind::kSensorStuck || stuck_observable(d)))
        d.observable_step = k;
      if (b != before_.end() && shows(d, b->second, r))
        d.detected_step = k;
    }
    last_ = r;
  }

  fcs::FcsConfig config_;
  fcs::SensorConsistencyBasis consistency_;
  plant::node::PlantStation station_;
  CampaignResult& result_;
  std::int64_t period_ns_;
  platform::SteppedClock clock_;
  platform::PeriodicTimer timer_;
  can::LoopbackFrameBus bus_;
  can::CanActuatorBus fcs_bus_;
  can::FaultyFrameTransport faulty_;
  can::CanEcuBus ecu_;
  can::FrameTransport& tap_;
  hal::loopback::LoopbackSensorLink sensors_;
  LossySensorSink sensors_out_;
  hal::loopback::LoopbackPilotLink pilot_;
  std::unique_ptr<fcs::GainSlot> slot_;
  std::unique_ptr<fcs::TelemetryRing> ring_;
  std::unique_ptr<fcs::FlightLoop> loop_;
  fcs::GainSet staged_{};
  std::uint64_t version_ = 0;
  std::uint64_t good_version_ = 0;
  std::uint64_t withheld_budget_ = 0;  // command frames damaged on the way, not yet withheld
  std::int64_t records_ = 0;
  std::array<int, fcs::kSurfaces> moving_steps_{};
  TelemetryRecord last_{};
  std::map<std::size_t, Before> before_;
};

}  // namespace

CampaignResult fly_campaign(const CampaignOptions& o) {
  CampaignResult result;
  auto config = fcs::load_fcs_config(MIDAAS_FCS_DEFAULT_CONFIG);
  auto scenario = plant::load_scenario(MIDAAS_PLANT_SCENARIO_DIR "/tracking_task.json");
  if (!config.ok() || !scenario.ok()) {
    result.failures.push_back(config.ok() ? scenario.error().message : config.error().message);
    return result;
  }
  const double period = config->loop.period_s;
  result.period_s = period;
  result.steps = static_cast<std::int64_t>(std::llround(o.seconds / period));
  result.expectations = expectations(config.value());
  ScheduleOptions so;
  so.seed = o.seed;
  so.steps = result.steps;
  so.channels = config->loop.sensor_count;
  const std::vector<Fault> faults = make_schedule(so);
  scenario->options.rate_hz = 1.0 / period;
  // Pedal steps too: a frozen surface shows only when its command moves, and the tracking task
  // moves the rudder with one doublet.
  plant::PilotSegment pedal;
  pedal.type = plant::PilotSegment::Type::tracking;
  pedal.axis = plant::PilotAxis::yaw;
  pedal.start_s = 3.0;
  pedal.end_s = o.seconds;
  pedal.amplitude = 0.1;
  pedal.hold_min_s = 0.4;
  pedal.hold_max_s = 1.0;
  scenario->pilot.push_back(pedal);
  const plant::AircraftConfig aircraft = plant::reference_aircraft_config();
  add_plant_events(scenario.value(), faults, plant::reference_aircraft(), period);
  plant::node::StationOptions st;
  st.throttle_trim = config->sas.throttle_trim;
  st.roll_rate_per_stick = config->sas.roll.stick_to_rate;
  st.pitch_rate_per_stick = config->sas.pitch.stick_to_rate;
  auto station =
      plant::node::PlantStation::create(aircraft, std::move(scenario).value(), "", "", st);
  if (!station.ok()) {
    result.failures.push_back(station.error().message);
    return result;
  }
  // The consistency check is designed on a nominal model that is not the truth flown (full
  // stores): the clean aircraft at the same condition. (Clean and asymmetric store together
  // span 29 directions and flag fewer biases: 508 of 571 over seeds 1-100, against 543.)
  auto nominal = plant::build_aircraft(aircraft, "clean", "");
  if (!nominal.ok()) {
    result.failures.push_back(nominal.error().message);
    return result;
  }
  auto consistency =
      fcs::sensor_consistency_basis({{nominal->continuous, nominal->gust_disturbances()}},
                                    nominal->activity_model().sensor_noise, config->health);
  if (!consistency.ok()) {
    result.failures.push_back(consistency.error().message);
    return result;
  }
  result.consistency = fcs::describe(consistency.value(), config->health, {});
  auto rig = std::make_unique<CampaignRig>(config.value(), std::move(station).value(),
                                           consistency.value(), faults, result);
  rig->fly(result.steps);
  return result;
}

}  // namespace midaas::campaign
