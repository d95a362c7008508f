// PeriodicTimer and the bare loop on the real CLOCK_MONOTONIC (label `timing`: these sleep in real
// time, ~0.6 s). The test thread asks for SCHED_FIFO (allow_non_rt, so it still runs unprivileged)
// so the machine's other load does not turn a 10 ms budget into a flaky result.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <thread>

#include "platform/rt/rt_thread.hpp"
#include "platform/timing/bare_loop.hpp"
#include "platform/timing/monotonic_clock.hpp"
#include "platform/timing/periodic_timer.hpp"

namespace midaas::platform {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;

RtConfig test_rt_config() {
  RtConfig config;
  config.fifo_priority = 50;
  config.lock_memory = false;  // process-wide; not needed for a short test
  config.prefault_stack_kib = 64;
  config.allow_non_rt = true;
  return config;
}

// Runs body on a thread set up with test_rt_config(); prints any refusal so a reader of the log
// knows the timing ran without real-time priority.
template <class Body>
void run_rt(Body body) {
  Result<RtThread> started = start_rt_thread(test_rt_config(), body);
  ASSERT_TRUE(started.ok()) << started.error().message;
  for (const std::string& warning : started->report.warnings)
    std::printf("%s\n", warning.c_str());
  started->thread.join();
}

TEST(MonotonicClock, SleepUntilNeverReturnsEarlyAndPastDeadlinesReturnAtOnce) {
  MonotonicClock clock;
  const Nanoseconds begin = clock.now();
  const Nanoseconds deadline = begin + milliseconds{2};
  EXPECT_GE(clock.sleep_until(deadline), deadline);
  const Nanoseconds before = clock.now();
  clock.sleep_until(begin);  // long passed
  EXPECT_LT(clock.now() - before, milliseconds{1});
  EXPECT_GE(clock.sleep_until(Nanoseconds{-5}).count(), 0);
}

TEST(PeriodicTimerMonotonic, DeadlinesAreExactlyOnTheGrid) {
  run_rt([] {
    MonotonicClock clock;
    const Nanoseconds period = microseconds{1000};
    PeriodicTimer timer(clock, period);
    timer.start();
    const Nanoseconds t0 = timer.origin();
    for (std::uint64_t k = 0; k < 200; ++k) {
      const PeriodicTimer::Tick tick = timer.wait_next();
      if (tick.missed_periods != 0)
        continue;  // a preempted wake; grid checked below anyway
      EXPECT_EQ(tick.deadline, t0 + period * static_cast<std::int64_t>(tick.step));
      EXPECT_GE(tick.woke, tick.deadline);
      EXPECT_EQ(tick.lateness, tick.woke - tick.deadline);
    }
    // However the wakes went, step k's deadline is t0 + k * period with no accumulated error,
    // and every step is accounted for: run or missed.
    EXPECT_EQ(timer.deadline(200), t0 + milliseconds{200});
    EXPECT_EQ(timer.ticks() + timer.missed_periods(), timer.next_step());
  });
}

TEST(PeriodicTimerMonotonic, SleepingTwoAndAHalfPeriodsMissesTwoAndResumesWithoutBurst) {
  run_rt([] {
    MonotonicClock clock;
    const Nanoseconds period = milliseconds{10};
    PeriodicTimer timer(clock, period);
    timer.start();
    const Nanoseconds t0 = timer.origin();
    for (int k = 0; k < 5; ++k)
      timer.wait_next();
    const PeriodicTimer::Tick five = timer.wait_next();
    ASSERT_EQ(five.step, 5u);
    ASSERT_EQ(timer.overruns(), 0u) << "machine too loaded for a 10 ms grid";
    clock.sleep_until(five.woke + period * 5 / 2);  // the step runs 25 ms
    const PeriodicTimer::Tick resumed = timer.wait_next();
    EXPECT_EQ(resumed.step, 8u);  // deadlines 6 and 7 passed; 8 (80 ms) still ahead at ~75 ms
    EXPECT_EQ(resumed.missed_periods, 2u);
    EXPECT_EQ(timer.overruns(), 1u);
    EXPECT_EQ(timer.missed_periods(), 2u);
    EXPECT_EQ(resumed.deadline, t0 + period * 8);
    // No burst: the following wakes are a period apart, on the same grid.
    Nanoseconds previous = resumed.woke;
    for (std::uint64_t k = 9; k < 14; ++k) {
      const PeriodicTimer::Tick tick = timer.wait_next();
      EXPECT_EQ(tick.step, k);
      EXPECT_EQ(tick.deadline, t0 + period * static_cast<std::int64_t>(k));
      EXPECT_GT(tick.woke - previous, period / 2) << "step " << k << " came in a burst";
      EXPECT_LT(tick.woke - previous, period * 3 / 2);
      previous = tick.woke;
    }
    EXPECT_EQ(timer.overruns(), 1u);
  });
}

TEST(BareLoopMonotonic, SleepsOnTheGivenGridForEveryDeadlineBeforeTheEnd) {
  run_rt([] {
    MonotonicClock clock;
    const Nanoseconds period = milliseconds{1};
    const Nanoseconds first = clock.now() + milliseconds{5};
    const Nanoseconds end = first + microseconds{100'500};  // deadlines first + 0, 1, ... 100 ms
    BareLoopResult out;
    out.lateness.record(Nanoseconds{123});  // results add to what is there
    run_bare_loop(first, period, end, out);
    EXPECT_GE(clock.now(), first + milliseconds{100}) << "returned before the last deadline";
    EXPECT_EQ(out.wakes + out.missed_periods, 101u) << "every deadline slept for or counted missed";
    EXPECT_EQ(out.lateness.count(), out.wakes + 1);
    EXPECT_EQ(out.lateness.negative(), 0u) << "a wake came before its deadline";
  });
}

TEST(BareLoopMonotonic, ALateWakeCountsOnlyTheDeadlinesBeforeTheEndAsMissed) {
  MonotonicClock clock;
  const Nanoseconds period = milliseconds{1};
  const Nanoseconds first = clock.now() - microseconds{2'300};  // already 2.3 periods late
  BareLoopResult out;
  run_bare_loop(first, period, first + microseconds{1'500}, out);  // deadlines first, first + 1
  EXPECT_EQ(out.wakes, 1u);
  EXPECT_EQ(out.missed_periods, 1u) << "a deadline at or after the end is not a missed one";
}

}  // namespace
}  // namespace midaas::platform
