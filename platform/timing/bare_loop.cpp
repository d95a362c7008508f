#include "platform/timing/bare_loop.hpp"

#include <time.h>

#include <algorithm>

namespace midaas::platform {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * kNsPerSecond + ts.tv_nsec;
}

}  // namespace

void run_bare_loop(Nanoseconds first_deadline, Nanoseconds period, Nanoseconds end,
                   BareLoopResult& out) {
  const std::int64_t p = period.count() > 0 ? period.count() : 1;
  std::int64_t next = first_deadline.count();
  while (next < end.count()) {
    const timespec ts{static_cast<time_t>(next / kNsPerSecond),
                      static_cast<long>(next % kNsPerSecond)};
    // Plain libc call on purpose: nothing of the project's clock or timer is in this path.
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
    }
    const std::int64_t woke = monotonic_ns();
    out.lateness.record(Nanoseconds{woke - next});
    ++out.wakes;
    next += p;
    // PeriodicTimer's skip rule: when the next period is already over, the deadlines that
    // passed are missed and the loop sleeps to the first one not yet passed; a next deadline
    // passed by less than a period is slept for anyway (returns at once, a late wake).
    if (woke >= next + p) {
      const std::int64_t skipped = (woke - next + p - 1) / p;  // first deadline >= woke
      // Only deadlines before the end count as missed; the loop is over after them.
      const std::int64_t left = next < end.count() ? (end.count() - next + p - 1) / p : 0;
      out.missed_periods += static_cast<std::uint64_t>(std::min(skipped, left));
      next += skipped * p;
    }
  }
}

void run_bare_loop(Nanoseconds period, Nanoseconds duration, BareLoopResult& out) {
  const Nanoseconds first{monotonic_ns() + (period.count() > 0 ? period.count() : 1)};
  run_bare_loop(first, period, first + duration, out);
}

}  // namespace midaas::platform
