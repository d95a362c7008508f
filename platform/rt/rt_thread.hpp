#pragma once
// Real-time set-up of a thread: SCHED_FIFO priority, CPU affinity, mlockall and stack prefault.
// Every refused request is reported by name ("sched_setscheduler(SCHED_FIFO, 80): Operation not
// permitted"); nothing falls back silently. With allow_non_rt (development machines) a refusal
// becomes a warning in RtReport that the caller prints, and set-up continues with the next item.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "platform/core/result.hpp"

namespace midaas::platform {

struct RtConfig {
  // SCHED_FIFO priority 1..99 (sched_get_priority_min/max); nullopt leaves the policy alone.
  std::optional<int> fifo_priority = 80;
  // Core the thread is pinned to; nullopt leaves the affinity alone.
  std::optional<int> cpu;
  // mlockall(MCL_CURRENT | MCL_FUTURE). Process-wide: locks every thread's pages, not only this
  // one.
  bool lock_memory = true;
  // KiB of stack touched now so the loop takes no page fault on first use of its stack depth.
  // Must be smaller than the thread's stack (checked: the request is refused otherwise).
  std::size_t prefault_stack_kib = 256;
  // Turn refusals into warnings instead of errors (never on the flight target).
  bool allow_non_rt = false;
};

// What was applied, as observed afterwards through sched_getscheduler/sched_getaffinity and
// VmLck (/proc/self/status).
struct RtReport {
  bool fifo_applied = false;
  bool affinity_applied = false;
  bool memory_locked = false;
  bool stack_prefaulted = false;
  int observed_policy = -1;        // sched_getscheduler(0) after set-up
  int observed_priority = -1;      // sched_getparam(0).sched_priority after set-up
  std::vector<int> observed_cpus;  // CPUs in sched_getaffinity(0) after set-up
  // Refusals accepted because allow_non_rt was set, one sentence each, for the caller to print.
  std::vector<std::string> warnings;
};

// Applies config to the calling thread. Error (allow_non_rt off): the first refusal, named.
// Items already applied before the refusal stay applied.
Result<RtReport> apply_rt_to_current_thread(const RtConfig& config);

// A std::thread that applied config before running its body.
struct RtThread {
  std::thread thread;
  RtReport report;
};

// Starts a thread, applies config inside it and waits for the outcome. On refusal (allow_non_rt
// off) the body never runs, the thread is joined and the refusal is returned.
Result<RtThread> start_rt_thread(const RtConfig& config, std::function<void()> body);

// Touches `bytes` of the calling thread's stack below the current frame, page by page.
// Error when the thread's stack (pthread_getattr_np) has less room than that.
Status prefault_stack(std::size_t bytes);

}  // namespace midaas::platform
