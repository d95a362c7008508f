// A lockstep flight computer's wait for its frame's stick: no wait without a pilot stream, a wait
// that ends when the frame's sample lands, and a bounded one when it never does.
#include "fcs/app/lockstep_pilot_wait.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace midaas::fcs {
namespace {

// A pilot source whose newest sample another thread sets (as the DDS listener does).
class SettablePilot : public hal::PilotSource {
 public:
  bool latest(hal::PilotCommand& out) override {
    const std::uint64_t seq = sequence_.load();
    if (seq == 0)
      return false;
    out = {};
    out.sequence = seq;
    return true;
  }
  hal::LinkStatistics stats() const override { return {}; }
  void set(std::uint64_t sequence) { sequence_.store(sequence); }

 private:
  std::atomic<std::uint64_t> sequence_{0};
};

using Clock = std::chrono::steady_clock;

TEST(LockstepPilotWait, NoPilotStreamIsNotWaitedFor) {
  SettablePilot pilot;
  LockstepPilotWait wait(pilot);
  const auto t0 = Clock::now();
  EXPECT_TRUE(wait.arrived(7));
  EXPECT_LT(Clock::now() - t0, std::chrono::milliseconds(100));
}

TEST(LockstepPilotWait, WaitsForTheFramesStick) {
  SettablePilot pilot;
  pilot.set(6);
  LockstepPilotWait wait(pilot);
  EXPECT_TRUE(wait.arrived(6));  // already there
  std::atomic<bool> landed{false};
  std::thread listener([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    landed.store(true);
    pilot.set(7);
  });
  EXPECT_TRUE(wait.arrived(7));
  EXPECT_TRUE(landed.load()) << "returned before frame 7's stick landed";
  listener.join();
}

TEST(LockstepPilotWait, GivesUpOnAStickThatNeverComes) {
  SettablePilot pilot;
  pilot.set(6);
  LockstepPilotWait wait(pilot);
  const auto t0 = Clock::now();
  EXPECT_FALSE(wait.arrived(7));
  const auto waited = Clock::now() - t0;
  EXPECT_GE(waited, std::chrono::milliseconds(200));
  EXPECT_LT(waited, std::chrono::seconds(5));
}

}  // namespace
}  // namespace midaas::fcs
