#include "platform/rt/rt_thread.hpp"

#include <alloca.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <future>
#include <utility>

#include "platform/rt/resident_heap.hpp"

namespace midaas::platform {
namespace {

std::string errno_text(int error) {
  return std::strerror(error);
}

std::vector<int> cpus_of(const cpu_set_t& set) {
  std::vector<int> cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &set))
      cpus.push_back(cpu);
  }
  return cpus;
}

std::string cpu_list(const std::vector<int>& cpus) {
  std::string text;
  for (int cpu : cpus) {
    if (!text.empty())
      text += ",";
    text += std::to_string(cpu);
  }
  return text.empty() ? "none" : text;
}

std::string policy_name(int policy) {
  switch (policy) {
    case SCHED_OTHER:
      return "SCHED_OTHER";
    case SCHED_FIFO:
      return "SCHED_FIFO";
    case SCHED_RR:
      return "SCHED_RR";
    case SCHED_BATCH:
      return "SCHED_BATCH";
    case SCHED_IDLE:
      return "SCHED_IDLE";
    default:
      return "policy " + std::to_string(policy);
  }
}

// Collects refusals: the first one is the error, or each one a warning under allow_non_rt.
class Refusals {
 public:
  explicit Refusals(bool allow_non_rt) : allow_(allow_non_rt) {}
  // Returns true when set-up should go on.
  bool refuse(RtReport& report, std::string what) {
    if (allow_) {
      report.warnings.push_back("real-time set-up refused, continuing (allow_non_rt): " + what);
      return true;
    }
    if (!error_)
      error_ = std::move(what);
    return false;
  }
  bool failed() const { return error_.has_value(); }
  const std::string& error() const { return *error_; }

 private:
  bool allow_;
  std::optional<std::string> error_;
};

bool apply_affinity(int cpu, RtReport& report, Refusals& refusals) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  sched_getaffinity(0, sizeof(allowed), &allowed);
  const std::string where = "sched_setaffinity(cpu " + std::to_string(cpu) + ")";
  if (cpu < 0 || cpu >= CPU_SETSIZE) {
    return refusals.refuse(
        report, where + ": CPU index out of range 0.." + std::to_string(CPU_SETSIZE - 1));
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof(set), &set) != 0) {
    return refusals.refuse(report, where + ": " + errno_text(errno) +
                                       " (CPUs allowed: " + cpu_list(cpus_of(allowed)) + ")");
  }
  cpu_set_t observed;
  CPU_ZERO(&observed);
  sched_getaffinity(0, sizeof(observed), &observed);
  if (CPU_COUNT(&observed) != 1 || !CPU_ISSET(cpu, &observed)) {
    return refusals.refuse(report, where + ": accepted but sched_getaffinity reports CPUs " +
                                       cpu_list(cpus_of(observed)));
  }
  report.affinity_applied = true;
  return true;
}

bool apply_fifo(int priority, RtReport& report, Refusals& refusals) {
  const std::string where = "sched_setscheduler(SCHED_FIFO, " + std::to_string(priority) + ")";
  sched_param param{};
  param.sched_priority = priority;
  // On Linux pid 0 is the calling thread, not the whole process.
  if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
    const int error = errno;
    std::string what = where + ": " + errno_text(error);
    if (error == EINVAL) {
      what += " (SCHED_FIFO priorities are " + std::to_string(sched_get_priority_min(SCHED_FIFO)) +
              ".." + std::to_string(sched_get_priority_max(SCHED_FIFO)) + ")";
    } else if (error == EPERM) {
      what += " (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO >= the priority)";
    }
    return refusals.refuse(report, what);
  }
  sched_param observed{};
  const int policy = sched_getscheduler(0);
  sched_getparam(0, &observed);
  if (policy != SCHED_FIFO || observed.sched_priority != priority) {
    return refusals.refuse(report, where + ": accepted but the thread runs " + policy_name(policy) +
                                       " priority " + std::to_string(observed.sched_priority));
  }
  report.fifo_applied = true;
  return true;
}

// The kernel's count of this process's locked memory (VmLck, kB); nullopt without /proc.
std::optional<long> locked_kib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.starts_with("VmLck:"))
      return std::strtol(line.c_str() + 6, nullptr, 10);
  }
  return std::nullopt;
}

std::string memlock_limit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_MEMLOCK, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY)
    return "";
  return " (RLIMIT_MEMLOCK " + std::to_string(limit.rlim_cur / 1024) + " KiB)";
}

bool apply_memory_lock(RtReport& report, Refusals& refusals) {
  const std::string where = "mlockall(MCL_CURRENT|MCL_FUTURE)";
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int error = errno;
    return refusals.refuse(report, where + ": " + errno_text(error) + memlock_limit());
  }
  // Read back like the other items: the sanitizers' mlockall returns 0 and locks nothing (their
  // shadow maps are terabytes), whatever RLIMIT_MEMLOCK says.
  if (const std::optional<long> kib = locked_kib(); kib && *kib == 0) {
    return refusals.refuse(report, where +
                                       ": accepted but the kernel counts no locked memory "
                                       "(VmLck 0 kB; a sanitizer's mlockall locks nothing)" +
                                       memlock_limit());
  }
  report.memory_locked = true;
  keep_heap_resident();  // locked pages stay locked: no trim, no mmap'd blocks
  return true;
}

void observe(RtReport& report) {
  report.observed_policy = sched_getscheduler(0);
  sched_param param{};
  sched_getparam(0, &param);
  report.observed_priority = param.sched_priority;
  cpu_set_t set;
  CPU_ZERO(&set);
  sched_getaffinity(0, sizeof(set), &set);
  report.observed_cpus = cpus_of(set);
}

// Kept out of line so the alloca'd block is released when it returns.
__attribute__((noinline)) void touch_stack(std::size_t bytes, std::size_t page) {
  auto* block = static_cast<volatile unsigned char*>(alloca(bytes));
  for (std::size_t offset = 0; offset < bytes; offset += page)
    block[offset] = 0;
  block[bytes - 1] = 0;
}

}  // namespace

Status prefault_stack(std::size_t bytes) {
  if (bytes == 0)
    return {};
  const std::string where = "stack prefault(" + std::to_string(bytes / 1024) + " KiB)";
  pthread_attr_t attr;
  if (const int error = pthread_getattr_np(pthread_self(), &attr); error != 0) {
    return make_error(where, "pthread_getattr_np: " + errno_text(error));
  }
  void* stack_low = nullptr;
  std::size_t stack_size = 0;
  const int error = pthread_attr_getstack(&attr, &stack_low, &stack_size);
  pthread_attr_destroy(&attr);
  if (error != 0)
    return make_error(where, "pthread_attr_getstack: " + errno_text(error));
  // Stacks grow down: the room left is from here to the low end, minus a margin for the frames
  // this call itself and a signal handler may need.
  const unsigned char marker = 0;
  const auto here = reinterpret_cast<std::uintptr_t>(&marker);
  const auto low = reinterpret_cast<std::uintptr_t>(stack_low);
  constexpr std::size_t kMargin = 64 * 1024;
  const std::size_t room = here > low ? here - low : 0;
  if (bytes + kMargin > room) {
    return make_error(where, "the thread has only " + std::to_string(room / 1024) +
                                 " KiB of stack left below the current frame (of " +
                                 std::to_string(stack_size / 1024) + " KiB, " +
                                 std::to_string(kMargin / 1024) + " KiB kept in reserve)");
  }
  touch_stack(bytes, static_cast<std::size_t>(sysconf(_SC_PAGESIZE)));
  return {};
}

Result<RtReport> apply_rt_to_current_thread(const RtConfig& config) {
  RtReport report;
  Refusals refusals(config.allow_non_rt);
  bool go_on = true;
  if (go_on && config.cpu)
    go_on = apply_affinity(*config.cpu, report, refusals);
  if (go_on && config.fifo_priority)
    go_on = apply_fifo(*config.fifo_priority, report, refusals);
  if (go_on && config.lock_memory)
    go_on = apply_memory_lock(report, refusals);
  if (go_on && config.prefault_stack_kib > 0) {
    if (Status status = prefault_stack(config.prefault_stack_kib * 1024); status.ok()) {
      report.stack_prefaulted = true;
    } else {
      go_on = refusals.refuse(report, status.error().message);
    }
  }
  if (refusals.failed())
    return make_error("real-time set-up", refusals.error());
  observe(report);
  return report;
}

Result<RtThread> start_rt_thread(const RtConfig& config, std::function<void()> body) {
  // The thread owns the promise, so its shared state outlives whichever side finishes first.
  std::promise<Result<RtReport>> outcome;
  std::future<Result<RtReport>> future = outcome.get_future();
  std::thread thread([config, body = std::move(body), outcome = std::move(outcome)]() mutable {
    Result<RtReport> result = apply_rt_to_current_thread(config);
    const bool ok = result.ok();
    outcome.set_value(std::move(result));
    if (ok && body)
      body();
  });
  Result<RtReport> result = future.get();
  if (!result.ok()) {
    thread.join();
    return result.error();
  }
  return RtThread{std::move(thread), std::move(result.value())};
}

}  // namespace midaas::platform
