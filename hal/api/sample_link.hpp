#pragma once
// Newest-value links: a source hands the loop the newest sample (wait-free), a sink publishes.
// The loop checks a sample's age itself from publish_time_ns; a source never blocks or waits.

#include <cstdint>

#include "hal/api/adaptation_status.hpp"
#include "hal/api/pilot_command.hpp"
#include "hal/api/sensor_sample.hpp"

namespace midaas::hal {

struct LinkStatistics {
  std::uint64_t published = 0;  // sink: samples handed to the transport
  std::uint64_t publish_failures = 0;
  std::uint64_t received = 0;  // source: samples that reached the slot
  std::uint64_t rejected = 0;  // source: malformed (count > capacity, non-monotonic sequence)
  std::uint64_t last_sequence = 0;
  std::int64_t last_receive_time_ns =
      0;  // source: CLOCK_MONOTONIC when the newest reached the slot
};

template <class Sample>
class Source {
 public:
  virtual ~Source() = default;
  // Copies the newest sample into `out`; false if none has arrived yet. Wait-free.
  virtual bool latest(Sample& out) = 0;
  virtual LinkStatistics stats() const = 0;
};

template <class Sample>
class Sink {
 public:
  virtual ~Sink() = default;
  // Publishes one sample; false (and counted) if the transport refused it. Never blocks long.
  virtual bool publish(const Sample& sample) = 0;
  virtual LinkStatistics stats() const = 0;
};

using SensorSource = Source<SensorSample>;
using SensorSink = Sink<SensorSample>;
using PilotSource = Source<PilotCommand>;
using PilotSink = Sink<PilotCommand>;
// In-order delivery, each sample once, oldest first: for what a reader must not miss (a ground
// station's status), where a newest-value slot would drop all but the last of a burst.
template <class Sample>
class Queue {
 public:
  virtual ~Queue() = default;
  // Takes the oldest sample not yet taken into `out`; false if none. Wait-free.
  virtual bool next(Sample& out) = 0;
  virtual LinkStatistics stats()
      const = 0;  // rejected also counts samples the queue had no room for
};

using AdaptationStatusSink = Sink<AdaptationStatus>;
using AdaptationStatusQueue = Queue<AdaptationStatus>;

}  // namespace midaas::hal
