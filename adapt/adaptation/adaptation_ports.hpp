#pragma once
// What the adaptation thread talks to, as small interfaces the composition root implements
// (fcs/app): the loop's gain slot, its excitation level, and a status sink (run log, ground
// station). All are called from the feeder's thread (the telemetry drain), one at a time.

#include "adapt/adaptation/cycle_report.hpp"

namespace midaas::adaptation {

class GainPublisher {
 public:
  virtual ~GainPublisher() = default;
  // A new set for the loop to fade in (a zero G is SAS only); its version is new.
  virtual void publish(const PublishedSet& set) = 0;
};

class ExcitationControl {
 public:
  virtual ~ExcitationControl() = default;
  virtual void set_excitation_rms(double rms_rad) = 0;
};

// What the guard did after a swap.
struct GuardEvent {
  double time_s = 0.0;
  std::uint64_t from_version = 0;
  std::uint64_t to_version = 0;  // the set rolled back to (0 when SAS only)
  std::uint64_t published_version = 0;
  double level_before = 0.0;  // flexible response before the swap
  double level_now = 0.0;
};

class StatusSink {
 public:
  virtual ~StatusSink() = default;
  virtual void cycle(const CycleReport& report) = 0;
  virtual void rollback(const GuardEvent& event) = 0;
};

struct AdaptationPorts {
  GainPublisher* gains = nullptr;           // required
  ExcitationControl* excitation = nullptr;  // may be null: no excitation
  StatusSink* status = nullptr;             // may be null
};

}  // namespace midaas::adaptation
