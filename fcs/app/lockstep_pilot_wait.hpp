#pragma once
// A lockstep flight computer's wait for the pilot's sample of the frame it is about to step. A
// lockstep plant node publishes the stick with every frame, before the sensors, but the DDS
// listener may hand it over a little after the sensor sample: stepping without it made the stick
// history depend on thread timing (two HIL runs flew different flights from the 20th step). The
// wait is bounded, and a source that never sent a stick is not waited for.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <thread>

#include "hal/api/sample_link.hpp"

namespace midaas::fcs {

class LockstepPilotWait {
 public:
  explicit LockstepPilotWait(hal::PilotSource& pilot) : pilot_(pilot) {}

  // Waits until the newest pilot sample is that of frame `sequence` or later; false when it did
  // not come within kLimit (the step then flies the last stick). True at once while no pilot
  // sample has arrived at all.
  bool arrived(std::uint64_t sequence) {
    hal::PilotCommand p;
    if (!pilot_.latest(p))
      return true;
    const auto deadline = std::chrono::steady_clock::now() + kLimit;
    int backoff_us = 50;
    while (p.sequence < sequence) {
      if (std::chrono::steady_clock::now() > deadline)
        return false;
      std::this_thread::sleep_for(std::chrono::microseconds(backoff_us));
      backoff_us = std::min(2 * backoff_us, 1000);
      pilot_.latest(p);
    }
    return true;
  }

 private:
  static constexpr std::chrono::milliseconds kLimit{200};
  hal::PilotSource& pilot_;
};

}  // namespace midaas::fcs
