// Real-time set-up, for real: SCHED_FIFO and affinity are applied and then observed through
// sched_getscheduler/sched_getaffinity from inside the thread; refusals name what was refused;
// allow_non_rt turns them into warnings. Needs root or CAP_SYS_NICE for the applied path
// (skipped otherwise, with the reason); the refusal tests run anywhere.
#include "platform/rt/rt_thread.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <malloc.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <string>
#include <thread>

#include "platform/rt/resident_heap.hpp"

namespace midaas::platform {
namespace {

using ::testing::HasSubstr;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
// A sanitizer's mlockall locks nothing and returns 0; the set-up reads VmLck back and refuses.
constexpr bool kSanitizer = true;
#else
constexpr bool kSanitizer = false;
#endif

bool may_use_fifo() {
  if (geteuid() == 0)
    return true;
  rlimit limit{};
  return getrlimit(RLIMIT_RTPRIO, &limit) == 0 && limit.rlim_cur >= 80;
}

int last_cpu() {
  cpu_set_t set;
  CPU_ZERO(&set);
  sched_getaffinity(0, sizeof(set), &set);
  int last = 0;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &set))
      last = cpu;
  }
  return last;
}

struct Observed {
  int policy = -1;
  int priority = -1;
  int cpu_count = -1;
  bool on_requested_cpu = false;
};

TEST(RtThread, FifoPriorityAffinityAndMemoryLockAreAppliedAndObserved) {
  if (!may_use_fifo())
    GTEST_SKIP() << "needs root or RLIMIT_RTPRIO >= 80 for SCHED_FIFO 80";
  RtConfig config;
  config.fifo_priority = 80;
  config.cpu = last_cpu();
  config.lock_memory = !kSanitizer;
  config.prefault_stack_kib = 512;
  Observed observed;
  Result<RtThread> started = start_rt_thread(config, [&] {
    // Independent of the report: ask the kernel from inside the thread.
    observed.policy = sched_getscheduler(0);
    sched_param param{};
    sched_getparam(0, &param);
    observed.priority = param.sched_priority;
    cpu_set_t set;
    CPU_ZERO(&set);
    sched_getaffinity(0, sizeof(set), &set);
    observed.cpu_count = CPU_COUNT(&set);
    observed.on_requested_cpu = CPU_ISSET(*config.cpu, &set);
  });
  ASSERT_TRUE(started.ok()) << started.error().message;
  started->thread.join();
  if (config.lock_memory)
    munlockall();

  EXPECT_EQ(observed.policy, SCHED_FIFO);
  EXPECT_EQ(observed.priority, 80);
  EXPECT_EQ(observed.cpu_count, 1);
  EXPECT_TRUE(observed.on_requested_cpu);
  const RtReport& report = started->report;
  EXPECT_TRUE(report.fifo_applied);
  EXPECT_TRUE(report.affinity_applied);
  EXPECT_EQ(report.memory_locked, config.lock_memory);
  EXPECT_TRUE(report.stack_prefaulted);
  EXPECT_EQ(report.observed_policy, SCHED_FIFO);
  EXPECT_EQ(report.observed_priority, 80);
  EXPECT_EQ(report.observed_cpus, std::vector<int>{*config.cpu});
  EXPECT_TRUE(report.warnings.empty());
  // The test's own thread was not touched.
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
}

TEST(RtThread, InvalidCpuIsRefusedByNameAndTheBodyNeverRuns) {
  RtConfig config;
  config.fifo_priority.reset();
  config.cpu = 999;
  config.lock_memory = false;
  std::atomic<bool> ran{false};
  Result<RtThread> started = start_rt_thread(config, [&] { ran = true; });
  ASSERT_FALSE(started.ok());
  EXPECT_THAT(started.error().message, HasSubstr("sched_setaffinity(cpu 999): Invalid argument"));
  EXPECT_THAT(started.error().message, HasSubstr("CPUs allowed:"));
  EXPECT_FALSE(ran.load());
}

TEST(RtThread, OutOfRangePriorityIsRefusedByName) {
  RtConfig config;
  config.fifo_priority = 200;
  config.lock_memory = false;
  Result<RtThread> started = start_rt_thread(config, [] {});
  ASSERT_FALSE(started.ok());
  EXPECT_THAT(started.error().message,
              HasSubstr("sched_setscheduler(SCHED_FIFO, 200): Invalid argument"));
  EXPECT_THAT(started.error().message, HasSubstr("priorities are 1..99"));
}

TEST(RtThread, AllowNonRtTurnsEachRefusalIntoAWarningAndRunsTheBody) {
  RtConfig config;
  config.fifo_priority = 200;
  config.cpu = 999;
  config.lock_memory = false;
  config.prefault_stack_kib = 64;
  config.allow_non_rt = true;
  int policy = -1;
  Result<RtThread> started = start_rt_thread(config, [&] { policy = sched_getscheduler(0); });
  ASSERT_TRUE(started.ok()) << started.error().message;
  started->thread.join();
  const RtReport& report = started->report;
  ASSERT_EQ(report.warnings.size(), 2u);
  EXPECT_THAT(report.warnings[0], HasSubstr("sched_setaffinity(cpu 999): Invalid argument"));
  EXPECT_THAT(report.warnings[1], HasSubstr("sched_setscheduler(SCHED_FIFO, 200)"));
  EXPECT_THAT(report.warnings[0], HasSubstr("allow_non_rt"));
  EXPECT_FALSE(report.fifo_applied);
  EXPECT_FALSE(report.affinity_applied);
  EXPECT_TRUE(report.stack_prefaulted);  // the items that can be applied still are
  EXPECT_EQ(policy, SCHED_OTHER);        // and nothing pretends otherwise
  EXPECT_EQ(report.observed_policy, SCHED_OTHER);
}

TEST(RtThread, StackPrefaultLargerThanTheStackIsRefused) {
  RtConfig config;
  config.fifo_priority.reset();
  config.lock_memory = false;
  config.prefault_stack_kib = 1024 * 1024;  // 1 GiB, far beyond any thread stack
  Result<RtThread> started = start_rt_thread(config, [] {});
  ASSERT_FALSE(started.ok());
  EXPECT_THAT(started.error().message, HasSubstr("stack prefault(1048576 KiB)"));
  EXPECT_THAT(started.error().message, HasSubstr("KiB of stack left"));
}

TEST(RtThread, AppliesToTheCallingThread) {
  if (!may_use_fifo())
    GTEST_SKIP() << "needs root or RLIMIT_RTPRIO >= 80 for SCHED_FIFO";
  std::thread worker([] {
    RtConfig config;
    config.fifo_priority = 10;
    config.lock_memory = false;
    config.prefault_stack_kib = 128;
    Result<RtReport> report = apply_rt_to_current_thread(config);
    ASSERT_TRUE(report.ok()) << report.error().message;
    EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO);
    EXPECT_EQ(report->observed_priority, 10);
  });
  worker.join();
}

// A block of megabytes comes from the heap, not from mmap, once the heap is kept resident (so
// freeing it returns nothing to the kernel to fault in and lock again).
TEST(ResidentHeap, LargeBlocksComeFromTheHeapNotMmap) {
  if (kSanitizer)
    GTEST_SKIP() << "a sanitizer's allocator does not take mallopt settings";
  keep_heap_resident();
  const std::size_t mapped_before = mallinfo2().hblks;
  void* block = std::malloc(8u << 20);
  ASSERT_NE(block, nullptr);
  static_cast<volatile char*>(block)[0] = 1;
  EXPECT_EQ(mallinfo2().hblks, mapped_before);
  std::free(block);
}

}  // namespace
}  // namespace midaas::platform
