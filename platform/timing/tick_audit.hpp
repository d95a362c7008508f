#pragma once
// Audit of the ticks a PeriodicTimer hands out: checks, tick by tick, the promises the loop's
// timing rests on, so a real-time test (or a benchmark, or the flight computer's telemetry) can
// count violations instead of re-deriving them from totals.
//
// Observe EVERY tick wait_next() returned, also one the caller then decides not to run (the tick
// that ends a run): its skipped periods are in timer.missed_periods() already. Leaving it out is
// what made "last - first + 1 == run + timer.missed_periods()" fail by the final skip.
//
// Per tick it checks
//   - grid: deadline == t0 + step * period exactly (no drift, however many overruns);
//   - never early: woke >= deadline;
//   - counted misses: step == previous step + 1 + missed_periods (the first tick after start():
//     step == missed_periods), i.e. every grid period was either handed out or counted skipped;
//   - clean resume: the step's period was not already over when it was handed out
//     (woke < deadline(step + 1)); a step run although its successor was due is a catch-up step.
// and keeps the totals, so at any point
//   last_step() + 1 == ticks() + missed_periods()   (every period since step 0, once)
// which holds when the timer's own counters agree (compare with timer.ticks()/missed_periods()).
//
// No allocation; a few integer operations per tick (safe inside the loop).

#include <cstdint>

#include "platform/timing/periodic_timer.hpp"

namespace midaas::platform {

class TickAudit {
 public:
  // The timer must outlive the audit. Observe from the timer's first tick after start();
  // reset() whenever the timer is started again (its statistics reset with it).
  explicit TickAudit(const PeriodicTimer& timer) : timer_(&timer) {}

  void reset() { *this = TickAudit(*timer_); }
  void observe(const PeriodicTimer::Tick& tick);

  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t first_step() const { return first_step_; }
  std::uint64_t last_step() const { return last_step_; }
  std::uint64_t missed_periods() const { return missed_; }  // sum of Tick::missed_periods
  std::uint64_t overruns() const { return overruns_; }      // ticks with missed_periods > 0

  // Violations (each 0 for a correct timer).
  std::uint64_t off_grid() const { return off_grid_; }
  std::uint64_t early() const { return early_; }
  std::uint64_t miscounted() const { return miscounted_; }  // step gap != 1 + missed_periods
  std::uint64_t catch_up() const { return catch_up_; }      // handed out after its period ended
  std::uint64_t violations() const { return off_grid_ + early_ + miscounted_ + catch_up_; }

  // True when the audit's totals and the timer's counters tell the same story.
  bool agrees_with_timer() const;

 private:
  const PeriodicTimer* timer_;
  std::uint64_t ticks_ = 0;
  std::uint64_t first_step_ = 0;
  std::uint64_t last_step_ = 0;
  std::uint64_t missed_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t off_grid_ = 0;
  std::uint64_t early_ = 0;
  std::uint64_t miscounted_ = 0;
  std::uint64_t catch_up_ = 0;
};

}  // namespace midaas::platform
