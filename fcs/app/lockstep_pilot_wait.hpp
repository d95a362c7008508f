#pragma once
// A lockstep flight computer's wait for the pilot's sample of the frame it is about to step. A
// lockstep plant node publishes the stick with every frame, before the sensors, but the DDS
// listener may hand it over a little after the sensor sample: stepping without it made the stick
// history depend on thread timing (two HIL runs flew different flights from the 20th step).
// The wait is bounded, below the plant's own wait for the command (200 ms), and after a wait
// that timed out there is no other until a newer stick lands, so a stalled or absent pilot stream
// costs one wait, not one per step. Every step flown without its frame's stick is counted
// (missed()).

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>
#include <thread>

#include "hal/api/sample_link.hpp"

namespace midaas::fcs {

class LockstepPilotWait {
 public:
  static constexpr std::chrono::milliseconds kLimit{100};
  // Before the first stick: DDS discovery matches the pilot topic on its own, and until the
  // first command the plant republishes frame 0 only every 200 ms.
  static constexpr std::chrono::milliseconds kFirstLimit{1000};

  explicit LockstepPilotWait(hal::PilotSource& pilot) : pilot_(pilot) {}

  // Waits until the newest pilot sample is that of frame `sequence` (from 1) or later; false when
  // it did not come within kLimit, or, after such a miss, while no newer sample has landed (the
  // step then flies the last stick, or a centred one).
  bool arrived(std::uint64_t sequence) {
    hal::PilotCommand p;
    std::uint64_t newest = pilot_.latest(p) ? p.sequence : 0;
    if (newest >= sequence) {
      stalled_at_.reset();
      return true;
    }
    if (stalled_at_ == newest) {
      ++missed_;
      return false;
    }
    const auto deadline =
        std::chrono::steady_clock::now() + (newest > 0 || stalled_at_ ? kLimit : kFirstLimit);
    int backoff_us = 50;
    while (newest < sequence) {
      if (std::chrono::steady_clock::now() > deadline) {
        stalled_at_ = newest;
        ++missed_;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(backoff_us));
      backoff_us = std::min(2 * backoff_us, 1000);
      newest = pilot_.latest(p) ? p.sequence : 0;
    }
    stalled_at_.reset();
    return true;
  }

  // Calls of arrived() that returned false: steps flown without their frame's stick.
  std::uint64_t missed() const { return missed_; }

 private:
  hal::PilotSource& pilot_;
  // The newest sequence (0: none yet) when the last wait timed out; unset since a stick came.
  std::optional<std::uint64_t> stalled_at_;
  std::uint64_t missed_ = 0;
};

}  // namespace midaas::fcs
