#pragma once
// The inner loop. step() is one frame: newest sensor sample and pilot command -> validity ->
// u = shaped_pilot + SAS(y) - G y -> limits -> send -> telemetry record. run() drives step() from
// the platform PeriodicTimer. Everything is sized in the constructor; after that no allocation,
// no lock, no formatting, no blocking call other than the timer's sleep and the HAL's
// non-blocking I/O (the HAL interfaces promise that).

#include <array>
#include <atomic>
#include <cstdint>

#include "fcs/config/dimensions.hpp"
#include "fcs/config/fcs_config.hpp"
#include "fcs/excitation/excitation_source.hpp"
#include "fcs/gains/gain_blender.hpp"
#include "fcs/gains/gain_set.hpp"
#include "fcs/health/feedback_timeout_monitor.hpp"
#include "fcs/health/frozen_surface_monitor.hpp"
#include "fcs/health/sensor_consistency_monitor.hpp"
#include "fcs/health/sensor_validator.hpp"
#include "fcs/health/stuck_sensor_monitor.hpp"
#include "fcs/limits/input_limiter.hpp"
#include "fcs/sas/stability_augmentation.hpp"
#include "fcs/telemetry/telemetry_record.hpp"
#include "hal/api/actuator_bus.hpp"
#include "hal/api/sample_link.hpp"
#include "platform/sync/triple_buffer.hpp"
#include "platform/timing/clock.hpp"
#include "platform/timing/compute_time.hpp"
#include "platform/timing/periodic_timer.hpp"

namespace midaas::fcs {

static_assert(kMaxSensors == hal::kMaxSensors, "fcs and hal disagree on the sensor capacity");
static_assert(kSurfaces == hal::kSurfaces, "fcs and hal disagree on the surface count");

using GainSlot = platform::TripleBuffer<GainSet>;

// What the composition root connects the loop to. All must outlive the loop.
struct LoopPorts {
  hal::ActuatorBus* actuators = nullptr;
  hal::SensorSource* sensors = nullptr;
  hal::PilotSource* pilot = nullptr;       // may be null: sticks centred
  GainSlot* gains = nullptr;               // may be null: SAS only
  TelemetryRing* telemetry = nullptr;      // may be null: no telemetry
  platform::Clock* clock = nullptr;        // for compute time (and run()'s timer)
  ExcitationSource* excitation = nullptr;  // may be null: no identification excitation
};

// Counters readable from other threads while the loop runs (relaxed atomics).
struct LoopCounters {
  std::atomic<std::uint64_t> steps{0};
  std::atomic<std::uint64_t> last_step{0};
  std::atomic<std::uint64_t> missed_periods{0};
  std::atomic<std::uint64_t> send_failures{0};
  std::atomic<std::uint64_t> telemetry_dropped{0};
  std::atomic<std::uint64_t> gain_version{0};
  std::atomic<std::uint32_t> surface_flags{0};  // kSurfaces bytes of surface_flag bits
  std::atomic<std::uint64_t> first_flag_step[kSurfaces] = {};  // step a surface was first flagged
};

class FlightLoop {
 public:
  FlightLoop(const FcsConfig& config, const LoopPorts& ports);

  // The sensor consistency check's basis (none: no check); before start().
  void use_sensor_consistency(const SensorConsistencyBasis& basis) { consistency_.use(basis); }
  // Arms the health monitors and the command memory; call once before the first step.
  void start(std::int64_t now_ns);
  // One frame for a timer tick (lockstep callers build the tick themselves or use a timer on a
  // SteppedClock).
  void step(const platform::PeriodicTimer::Tick& tick);
  // Runs on `timer` until stop is set or max_steps steps ran (0: no limit).
  void run(platform::PeriodicTimer& timer, const std::atomic<bool>& stop, std::uint64_t max_steps);

  // Any thread: ask for SAS only (fade out), or allow MIDAAS again.
  void request_sas_only(bool on) { sas_only_request_.store(on, std::memory_order_relaxed); }

  const LoopCounters& counters() const { return counters_; }
  const platform::ComputeTimeStats& compute_time() const { return compute_; }
  const TelemetryRecord& last_record() const { return record_; }
  std::uint8_t surface_flags(std::size_t surface) const { return surface_flags_[surface]; }
  const GainBlender& gains() const { return blender_; }

 private:
  void read_actuator_health(std::int64_t now_ns);

  FcsConfig config_;
  LoopPorts ports_;
  double dt_ = 0.0;

  StabilityAugmentation sas_;
  GainBlender blender_;
  InputLimiter limiter_;
  SensorValidator validator_;
  StuckSensorMonitor stuck_;
  std::uint64_t checked_sequence_ = 0;  // the sensor sample the stuck monitor saw last
  SensorConsistencyMonitor consistency_;
  FrozenSurfaceMonitor frozen_;
  FeedbackTimeoutMonitor feedback_timeout_;
  platform::ComputeTimeStats compute_;

  // Working storage, members so that nothing lives on the heap or grows.
  hal::SensorSample sample_{};
  hal::PilotCommand pilot_{};
  GainSet candidate_{};
  ValidatedSensors validated_{};
  std::array<bool, kMaxSensors> source_valid_{};
  SasOutput sas_out_{};
  std::array<double, kInputs> midaas_{};
  std::array<double, kInputs> excitation_{};
  std::array<double, kInputs> command_{};
  std::array<bool, kInputs> held_{};
  std::array<std::uint8_t, kSurfaces> surface_flags_{};
  std::array<std::uint64_t, kSurfaces> feedback_frames_{};
  std::uint64_t gain_slot_version_ = 0;
  bool sas_only_active_ = false;
  bool have_sample_ = false;
  TelemetryRecord record_{};
  hal::ActuatorCommand out_{};

  std::atomic<bool> sas_only_request_{false};
  LoopCounters counters_;
};

}  // namespace midaas::fcs
