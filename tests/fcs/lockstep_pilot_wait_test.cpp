// A lockstep flight computer's wait for its frame's stick: a wait that ends when the frame's
// sample lands, a bounded one when it does not (longer before the first stick), and none again
// until a newer sample comes.
#include "fcs/app/lockstep_pilot_wait.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <tuple>
#include <utility>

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

// How long arrived(sequence) took, and what it said.
std::pair<bool, Clock::duration> timed(LockstepPilotWait& wait, std::uint64_t sequence) {
  const auto t0 = Clock::now();
  const bool ok = wait.arrived(sequence);
  return {ok, Clock::now() - t0};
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
  EXPECT_EQ(wait.missed(), 0u);
  listener.join();
}

TEST(LockstepPilotWait, AStalledStreamCostsOneWaitUntilANewerStickLands) {
  SettablePilot pilot;
  pilot.set(6);
  LockstepPilotWait wait(pilot);
  auto [ok, waited] = timed(wait, 7);
  EXPECT_FALSE(ok);
  EXPECT_GE(waited, LockstepPilotWait::kLimit);
  EXPECT_LT(waited, std::chrono::seconds(5));
  std::tie(ok, waited) = timed(wait, 8);  // still 6: no wait again
  EXPECT_FALSE(ok);
  EXPECT_LT(waited, LockstepPilotWait::kLimit);
  pilot.set(9);
  EXPECT_TRUE(wait.arrived(9));
  EXPECT_EQ(wait.missed(), 2u);  // frames 7 and 8 flew without their stick
}

TEST(LockstepPilotWait, NoPilotStreamCostsOneLongerWaitAndIsCounted) {
  SettablePilot pilot;
  LockstepPilotWait wait(pilot);
  auto [ok, waited] = timed(wait, 1);
  EXPECT_FALSE(ok);
  EXPECT_GE(waited, LockstepPilotWait::kFirstLimit);
  std::tie(ok, waited) = timed(wait, 2);
  EXPECT_FALSE(ok);
  EXPECT_LT(waited, LockstepPilotWait::kLimit);
  pilot.set(3);
  EXPECT_TRUE(wait.arrived(3));
  EXPECT_EQ(wait.missed(), 2u);
}

}  // namespace
}  // namespace midaas::fcs
