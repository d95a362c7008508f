// The step accounting at overrun boundaries, deterministic (SteppedClock): why the 1 kHz timing
// test saw "step span 1498 vs steps + missed 1500", and the audit that replaces that check.
//
// The timing test ran ticks until one had a deadline past the slice end and did not run that
// one, then compared the span of the steps it ran with timer.missed_periods(). When a host stall
// hit the last step, the final (not run) tick skipped periods: they are counted by the timer
// (correctly: those periods were missed) but lie outside the span of run steps. Same for a stall
// before the first tick. So the expectation was wrong, not the timer: the timer's counts satisfy
// last_step + 1 == ticks + missed exactly, and TickAudit checks that tick by tick.
#include <gtest/gtest.h>

#include <cstdint>

#include "platform/testing/allocation_counter.hpp"
#include "platform/timing/periodic_timer.hpp"
#include "platform/timing/stepped_clock.hpp"
#include "platform/timing/tick_audit.hpp"

namespace midaas::platform {
namespace {

constexpr Nanoseconds kPeriod{1'000'000};
constexpr Nanoseconds kStepWork{100'000};

struct SliceRun {
  std::uint64_t run = 0;  // steps executed
  std::uint64_t first_run = 0, last_run = 0;
  std::uint64_t missed_in_run = 0;  // Tick::missed_periods of run ticks after the first
};

// The timing test's slice structure on a stepped clock: `stall_at` makes that step take
// `stall` instead of kStepWork (a host stall); `stall_before_start` delays the first wait.
SliceRun run_slice(SteppedClock& clock, PeriodicTimer& timer, TickAudit& audit, std::uint64_t steps,
                   std::uint64_t stall_at, Nanoseconds stall,
                   Nanoseconds stall_before_start = Nanoseconds{0}) {
  timer.start(clock.now() + kPeriod);
  audit.reset();
  const Nanoseconds end = timer.origin() + kPeriod * static_cast<std::int64_t>(steps);
  clock.advance(stall_before_start);
  SliceRun r;
  while (true) {
    const PeriodicTimer::Tick tick = timer.wait_next();
    audit.observe(tick);  // every tick, also the one that ends the slice
    if (tick.deadline >= end)
      break;
    if (r.run == 0) {
      r.first_run = tick.step;
    } else {
      r.missed_in_run += tick.missed_periods;
    }
    r.last_run = tick.step;
    ++r.run;
    clock.advance(tick.step == stall_at ? stall : kStepWork);
  }
  return r;
}

TEST(StepAccounting, StallOnTheLastStepIsCountedByTheTickThatEndsTheRun) {
  SteppedClock clock(Nanoseconds{5'000'000});
  PeriodicTimer timer(clock, kPeriod);
  TickAudit audit(timer);
  // Step 1498 of 1500 takes 2.5 periods: 1499 and 1500 are skipped, the tick handed out next is
  // 1501, past the end, so it is not run.
  const SliceRun r = run_slice(clock, timer, audit, 1500, 1498, kPeriod * 5 / 2);
  EXPECT_EQ(r.first_run, 0u);
  EXPECT_EQ(r.last_run, 1498u);
  EXPECT_EQ(r.run, 1499u);
  EXPECT_EQ(timer.missed_periods(), 2u);
  EXPECT_EQ(r.missed_in_run, 0u);
  // The old expectation: off by exactly the final tick's skip (the 2 of issue 5).
  EXPECT_EQ(r.run + timer.missed_periods() - (r.last_run - r.first_run + 1), 2u);
  // The right ones: span of run steps against the misses among them, and the whole grid.
  EXPECT_EQ(r.last_run - r.first_run + 1, r.run + r.missed_in_run);
  EXPECT_EQ(audit.ticks(), r.run + 1);
  EXPECT_EQ(audit.last_step(), 1501u);
  EXPECT_EQ(audit.last_step() + 1, audit.ticks() + audit.missed_periods());
  EXPECT_TRUE(audit.agrees_with_timer());
  EXPECT_EQ(audit.violations(), 0u);
}

TEST(StepAccounting, StallBeforeTheFirstTickSkipsStepsThatAreNotInTheSpan) {
  SteppedClock clock(Nanoseconds{5'000'000});
  PeriodicTimer timer(clock, kPeriod);
  TickAudit audit(timer);
  // 4.5 periods from start() to the first wait: the clock is 3.5 periods past step 0's
  // deadline, so the periods of steps 0..3 are over and the timer sleeps to step 4.
  const SliceRun r =
      run_slice(clock, timer, audit, 100, ~std::uint64_t{0}, kStepWork, kPeriod * 7 / 2 + kPeriod);
  EXPECT_EQ(r.first_run, 4u);
  EXPECT_EQ(audit.first_step(), 4u);
  EXPECT_EQ(timer.missed_periods(), 4u);
  EXPECT_EQ(r.last_run - r.first_run + 1, r.run + r.missed_in_run);
  EXPECT_TRUE(audit.agrees_with_timer());
  EXPECT_EQ(audit.violations(), 0u);
}

TEST(StepAccounting, StallsInsideTheRunAreCountedWhereTheyHappenAndTheGridHolds) {
  SteppedClock clock(Nanoseconds{0});
  PeriodicTimer timer(clock, kPeriod);
  TickAudit audit(timer);
  timer.start(kPeriod);
  std::uint64_t run = 0;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    const PeriodicTimer::Tick tick = timer.wait_next();
    audit.observe(tick);
    ++run;
    // Every 97th step stalls for 1..5.3 periods (exactly 1: it ends on the next deadline, which
    // is then due, not missed); the rest work 10 % of the period.
    const std::int64_t stall_ns =
        tick.step % 97 == 0 ? 1'000'000 + static_cast<std::int64_t>(tick.step % 5) * 1'075'000
                            : 100'000;
    clock.advance(Nanoseconds{stall_ns});
  }
  EXPECT_GT(audit.missed_periods(), 20u);
  EXPECT_EQ(audit.ticks(), run);
  EXPECT_EQ(audit.last_step() + 1, audit.ticks() + audit.missed_periods());
  EXPECT_TRUE(audit.agrees_with_timer());
  EXPECT_EQ(audit.violations(), 0u);
}

// The audit can fail: each broken promise is counted in its own counter.
TEST(StepAccounting, AuditCountsEachKindOfBrokenTick) {
  SteppedClock clock(Nanoseconds{0});
  PeriodicTimer timer(clock, kPeriod);
  timer.start(kPeriod);
  TickAudit audit(timer);
  auto tick_at = [&](std::uint64_t step, std::uint64_t missed, std::int64_t late_ns) {
    PeriodicTimer::Tick t;
    t.step = step;
    t.deadline = timer.deadline(step);
    t.woke = t.deadline + Nanoseconds{late_ns};
    t.lateness = t.woke - t.deadline;
    t.missed_periods = missed;
    return t;
  };
  audit.observe(tick_at(0, 0, 10));
  EXPECT_EQ(audit.violations(), 0u);
  audit.observe(tick_at(3, 0, 10));  // two periods vanished without being counted
  EXPECT_EQ(audit.miscounted(), 1u);
  audit.observe(tick_at(5, 2, 10));  // 4 was skipped but 2 claimed
  EXPECT_EQ(audit.miscounted(), 2u);
  PeriodicTimer::Tick drifted = tick_at(6, 0, 10);
  drifted.deadline += Nanoseconds{1};  // one nanosecond off the grid
  audit.observe(drifted);
  EXPECT_EQ(audit.off_grid(), 1u);
  audit.observe(tick_at(7, 0, -1));  // woke before its deadline
  EXPECT_EQ(audit.early(), 1u);
  audit.observe(tick_at(8, 0, kPeriod.count()));  // its period was over: a catch-up step
  EXPECT_EQ(audit.catch_up(), 1u);
  EXPECT_EQ(audit.violations(), 5u);
  EXPECT_FALSE(audit.agrees_with_timer());  // the timer handed out none of these
}

TEST(StepAccounting, ObserveNeverAllocates) {
  SteppedClock clock(Nanoseconds{0});
  PeriodicTimer timer(clock, kPeriod);
  TickAudit audit(timer);
  timer.start(kPeriod);
  ScopedAllocationCheck check;
  for (int k = 0; k < 10'000; ++k) {
    audit.observe(timer.wait_next());
    clock.advance(k % 1000 == 0 ? kPeriod * 3 : kStepWork);
  }
  EXPECT_EQ(check.allocations(), 0u);
  EXPECT_TRUE(audit.agrees_with_timer());
  EXPECT_EQ(audit.violations(), 0u);
}

}  // namespace
}  // namespace midaas::platform
