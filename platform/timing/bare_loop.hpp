#pragma once
// The floor: a bare clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) loop with no work, measured
// the same way as the loop's timer (lateness = wake - deadline; deadlines that passed during a
// late wake are skipped, no burst). It runs on the loop's core and rate in the same run, and the
// loop is judged against it: whatever the bare loop sees is the machine's (host stalls, SMIs, the
// hypervisor), not the code's. `midaas bench loop` alternates it with the loop at the loop's
// priority; the timing test runs it beside the loop, one priority above, its grid shifted by half
// a period.
//
// Runs on the calling thread (set it up with platform/rt first); no allocation.

#include <cstdint>

#include "platform/timing/clock.hpp"
#include "platform/timing/duration_histogram.hpp"

namespace midaas::platform {

struct BareLoopResult {
  DurationHistogram lateness;  // one sample per wake
  std::uint64_t wakes = 0;
  std::uint64_t missed_periods = 0;  // deadlines before the end skipped: a wake came a period late
};

// Sleeps on the grid first_deadline + period * k, k = 0, 1, ... for every deadline before `end`
// (CLOCK_MONOTONIC), recording each wake's lateness into `out` (added to what it holds). A fixed
// grid lets a test run it beside the loop on the same core, its deadlines between the loop's, so
// that the same host stalls hit both.
void run_bare_loop(Nanoseconds first_deadline, Nanoseconds period, Nanoseconds end,
                   BareLoopResult& out);

// The same on the grid now + period * k, k = 1, 2, ... for `duration`.
void run_bare_loop(Nanoseconds period, Nanoseconds duration, BareLoopResult& out);

}  // namespace midaas::platform
