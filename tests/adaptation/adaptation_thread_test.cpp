// The adaptation thread's scheduling and hand-over, with a scripted CycleRunner in place of the
// numerics: when a cycle runs and on what, that only an adopted set reaches the loop and at the
// lockstep latency, the redesign on the held model when a surface is flagged, operator requests
// from another thread, the guard's roll-back and its ask for a new cycle, stop() while a cycle
// runs, and a feeder that never waits without lockstep. Built alone (midaas::adaptation_thread),
// so tools/test --preset tsan runs it too.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "adapt/adaptation/adaptation_thread.hpp"

namespace midaas::adaptation {
namespace {

constexpr double kPeriod = 0.004;
constexpr Eigen::Index kSurfaces = 3, kSensors = 4;
constexpr std::int64_t kWindow = 50;  // samples: window_s 0.2 at 250 Hz

// Each call's outcome from a script (adopt once the script runs out); an adopted set's G is
// filled with the call's number, so the loop's set names the cycle that made it. With hold(),
// calls wait for release() before they return.
class ScriptedRunner final : public CycleRunner {
 public:
  struct Call {
    bool redesign = false;
    std::uint32_t lost = 0;
    std::int64_t window_end_ns = 0;
  };

  explicit ScriptedRunner(std::vector<CycleOutcome> script = {}) : script_(std::move(script)) {}

  CycleReport cycle(const WindowSnapshot& window, double, std::uint32_t lost, PublishedSet& set,
                    std::optional<IdentifiedModel>& model) override {
    CycleReport r = answer({false, lost, window.end_time_ns}, set);
    r.window_end_s = static_cast<double>(window.end_time_ns) * 1e-9;
    if (r.outcome == CycleOutcome::adopt)
      model.emplace();
    return r;
  }
  CycleReport redesign(const IdentifiedModel&, std::uint32_t lost, PublishedSet& set) override {
    return answer({true, lost, 0}, set);
  }

  void hold() {
    std::lock_guard lock(mutex_);
    held_ = true;
  }
  void release() {
    {
      std::lock_guard lock(mutex_);
      held_ = false;
    }
    released_.notify_all();
  }
  // Blocks until `n` calls have started, or returned.
  void wait_for_calls(std::size_t n) {
    std::unique_lock lock(mutex_);
    started_.wait(lock, [&] { return calls_.size() >= n; });
  }
  void wait_for_returns(std::size_t n) {
    std::unique_lock lock(mutex_);
    returned_.wait(lock, [&] { return returns_ >= n; });
  }
  std::vector<Call> calls() const {
    std::lock_guard lock(mutex_);
    return calls_;
  }

 private:
  CycleReport answer(Call call, PublishedSet& set) {
    std::unique_lock lock(mutex_);
    calls_.push_back(call);
    const std::size_t n = calls_.size();
    started_.notify_all();
    released_.wait(lock, [&] { return !held_; });
    ++returns_;
    returned_.notify_all();
    CycleReport r;
    r.outcome = n <= script_.size() ? script_[n - 1] : CycleOutcome::adopt;
    if (r.outcome == CycleOutcome::adopt)
      set.G = Eigen::MatrixXd::Constant(kSurfaces, kSensors, static_cast<double>(n));
    else
      r.reason = "scripted";
    return r;
  }

  mutable std::mutex mutex_;
  std::condition_variable started_, released_, returned_;
  bool held_ = false;
  std::size_t returns_ = 0;
  std::vector<CycleOutcome> script_;
  std::vector<Call> calls_;
};

// The loop's gain slot and the run log, as the feeder's thread sees them.
class Recorder final : public GainPublisher, public StatusSink {
 public:
  void publish(const PublishedSet& set) override {
    std::lock_guard lock(mutex_);
    sets_.push_back(set);
  }
  void cycle(const CycleReport& r) override {
    std::lock_guard lock(mutex_);
    reports_.push_back(r);
  }
  void rollback(const GuardEvent& e) override {
    std::lock_guard lock(mutex_);
    rollbacks_.push_back(e);
  }
  std::vector<PublishedSet> sets() const {
    std::lock_guard lock(mutex_);
    return sets_;
  }
  std::vector<CycleReport> reports() const {
    std::lock_guard lock(mutex_);
    return reports_;
  }
  std::vector<GuardEvent> rollbacks() const {
    std::lock_guard lock(mutex_);
    return rollbacks_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<PublishedSet> sets_;
  std::vector<CycleReport> reports_;
  std::vector<GuardEvent> rollbacks_;
};

// A thread on a 0.2 s window of 3 surfaces and 4 sensors, no excitation (the windows are the
// aircraft's own motion), fed a 10 Hz response of `amplitude` on every sensor (steady: the guard
// acts only when a test changes it).
struct Rig {
  explicit Rig(std::uint64_t publish_after, std::vector<CycleOutcome> script = {},
               const GuardConfig& guard = {}) {
    AdaptationConfig config;
    config.guard = guard;
    config.window_s = static_cast<double>(kWindow) * kPeriod;
    config.excitation_rms_rad = 0.0;
    ThreadOptions o;
    o.loop_period_s = kPeriod;
    o.surfaces = kSurfaces;
    o.sensors = kSensors;
    o.publish_after_samples = publish_after;
    AdaptationPorts ports;
    ports.gains = &recorder;
    ports.status = &recorder;
    auto r = std::make_unique<ScriptedRunner>(std::move(script));
    runner = r.get();
    thread = std::make_unique<AdaptationThread>(config, std::move(r), o, ports);
    EXPECT_TRUE(thread->start().ok());
  }
  // Feeds samples until `fed` reaches `until`, with the surfaces flagged in `flags`.
  void feed_to(std::int64_t until, std::uint32_t flags = 0) {
    std::vector<double> zeros(kSurfaces, 0.0), y(kSensors, 0.0);
    const std::vector<std::uint8_t> valid(kSensors, 0);
    for (; fed < until; ++fed) {
      for (Eigen::Index j = 0; j < kSensors; ++j) {
        y[static_cast<std::size_t>(j)] =
            amplitude * std::sin(2.0 * M_PI * 10.0 * static_cast<double>(fed) * kPeriod +
                                 static_cast<double>(j));
      }
      LoopSample s;
      s.time_ns = (fed + 1) * 4'000'000;
      s.excitation = zeros;
      s.command = zeros;
      s.y = y;
      s.sensor_flags = valid;
      s.surface_flags = flags;
      thread->feed(s);
    }
  }

  Recorder recorder;
  ScriptedRunner* runner = nullptr;
  std::unique_ptr<AdaptationThread> thread;
  std::int64_t fed = 0;
  double amplitude = 1e-3;
};

// Blocks of 10 samples, settled after 2, watched for 4 more.
GuardConfig quick_guard() {
  GuardConfig g;
  g.block_s = 10 * kPeriod;
  g.settle_s = 20 * kPeriod;
  g.watch_s = 40 * kPeriod;
  g.growth = 1.5;
  g.blocks = 2;
  return g;
}

TEST(AdaptationThread, AFullWindowRunsACycleWhoseSetReachesTheLoopAtTheLockstepLatency) {
  Rig rig(5);
  rig.feed_to(kWindow - 1);
  EXPECT_TRUE(rig.runner->calls().empty()) << "a cycle before the window was full";
  rig.feed_to(kWindow);  // the cycle runs from sample 50; its outcome is due at sample 55
  rig.runner->wait_for_returns(1);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the thread records it
  rig.feed_to(kWindow + 4);
  EXPECT_TRUE(rig.recorder.sets().empty()) << "handed over before the lockstep latency";
  rig.feed_to(kWindow + 5);
  const auto sets = rig.recorder.sets();
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(sets[0].version, 1u);
  EXPECT_EQ(sets[0].G(0, 0), 1.0);
  const auto calls = rig.runner->calls();
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0].window_end_ns, kWindow * 4'000'000) << "not the window that was full";
  const auto reports = rig.recorder.reports();
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].cycle, 1u);
  EXPECT_EQ(reports[0].trigger, "new window");
  EXPECT_EQ(reports[0].version, 1u);
  // The next cycle waits for a whole new window.
  rig.feed_to(2 * kWindow - 1);
  EXPECT_EQ(rig.runner->calls().size(), 1u);
  rig.feed_to(2 * kWindow);
  rig.runner->wait_for_calls(2);
}

TEST(AdaptationThread, RefusedAndFailedCyclesNeverReachTheLoop) {
  Rig rig(5, {CycleOutcome::refused, CycleOutcome::failed, CycleOutcome::adopt});
  rig.feed_to(3 * kWindow + 5);
  const auto sets = rig.recorder.sets();
  ASSERT_EQ(sets.size(), 1u) << "only the adopted cycle publishes";
  EXPECT_EQ(sets[0].version, 1u);
  EXPECT_EQ(sets[0].G(0, 0), 3.0) << "the set is the third cycle's";
  const auto reports = rig.recorder.reports();
  ASSERT_EQ(reports.size(), 3u);
  EXPECT_EQ(reports[0].outcome, CycleOutcome::refused);
  EXPECT_EQ(reports[0].version, 0u);
  EXPECT_EQ(reports[1].outcome, CycleOutcome::failed);
  EXPECT_EQ(reports[1].version, 0u);
  EXPECT_EQ(reports[2].version, 1u);
  const AdaptationCounts n = rig.thread->counts();
  EXPECT_EQ(n.cycles, 3u);
  EXPECT_EQ(n.adopted, 1u);
  EXPECT_EQ(n.refused, 1u);
  EXPECT_EQ(n.failed, 1u);
}

TEST(AdaptationThread, AFlaggedSurfaceRedesignsOnTheHeldModelWithoutIt) {
  Rig rig(5);
  // Flagged before any model is held: no redesign, the next cycle leaves the surface out.
  rig.feed_to(10, 0b001);
  rig.feed_to(kWindow + 5, 0b001);
  auto calls = rig.runner->calls();
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_FALSE(calls[0].redesign);
  EXPECT_EQ(calls[0].lost, 0b001u);
  // A second surface flagged once a model is held: a redesign on it, without both.
  rig.feed_to(kWindow + 20, 0b011);
  rig.feed_to(kWindow + 25, 0b011);
  calls = rig.runner->calls();
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_TRUE(calls[1].redesign);
  EXPECT_EQ(calls[1].lost, 0b011u);
  const auto reports = rig.recorder.reports();
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_EQ(reports[1].trigger, "surface flagged");
  EXPECT_EQ(reports[1].version, 2u);
  EXPECT_EQ(rig.recorder.sets().back().G(0, 0), 2.0);
}

TEST(AdaptationThread, AnOperatorRequestFromAnotherThreadRunsACycleOnTheCurrentWindow) {
  Rig rig(5);
  rig.feed_to(kWindow + 10);
  ASSERT_EQ(rig.runner->calls().size(), 1u);
  std::thread operator_thread([&] { rig.thread->request_cycle(); });
  operator_thread.join();
  rig.feed_to(kWindow + 11);  // 11 fresh samples: only the request can start a cycle now
  rig.feed_to(kWindow + 16);
  const auto calls = rig.runner->calls();
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_EQ(calls[1].window_end_ns, (kWindow + 11) * 4'000'000);
  const auto reports = rig.recorder.reports();
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_EQ(reports[1].trigger, "operator request");
}

TEST(AdaptationThread, WithoutLockstepTheFeederNeverWaitsForARunningCycle) {
  Rig rig(0);
  rig.runner->hold();
  rig.feed_to(kWindow);
  rig.runner->wait_for_calls(1);
  // The cycle is held; a feeder that waited for it would hang here.
  rig.feed_to(kWindow + 400);
  EXPECT_TRUE(rig.recorder.sets().empty());
  rig.runner->release();
  // Handed over at the first sample after the cycle finished.
  for (int i = 0; i < 2000 && rig.recorder.sets().empty(); ++i) {
    rig.feed_to(rig.fed + 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(rig.recorder.sets().size(), 1u);
  EXPECT_EQ(rig.recorder.sets()[0].G(0, 0), 1.0);
}

TEST(AdaptationThread, StopWaitsForARunningCycleAndNoCycleRunsAfter) {
  Rig rig(0);
  rig.runner->hold();
  rig.feed_to(kWindow);
  rig.runner->wait_for_calls(1);
  std::atomic<bool> stopped{false};
  std::thread stopper([&] {
    rig.thread->stop();
    stopped.store(true);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(stopped.load()) << "stop() returned while the cycle still ran";
  rig.runner->release();
  stopper.join();
  EXPECT_TRUE(stopped.load());
  rig.feed_to(3 * kWindow);  // two more full windows: the thread is gone
  EXPECT_EQ(rig.runner->calls().size(), 1u);
}

TEST(AdaptationThread, AResponseGrowingWhileTheGuardWatchesRollsTheSwapBack) {
  Rig rig(5, {CycleOutcome::adopt, CycleOutcome::refused}, quick_guard());
  rig.feed_to(kWindow + 5);  // set 1 handed over at sample 55
  ASSERT_EQ(rig.recorder.sets().size(), 1u);
  rig.feed_to(kWindow + 5 + 30);  // settled, steady
  EXPECT_TRUE(rig.recorder.rollbacks().empty()) << "rolled back with nothing grown";
  rig.amplitude *= 4.0;
  rig.feed_to(kWindow + 5 + 60);  // two grown blocks inside the watch
  const auto rollbacks = rig.recorder.rollbacks();
  ASSERT_EQ(rollbacks.size(), 1u);
  EXPECT_EQ(rollbacks[0].from_version, 1u);
  EXPECT_EQ(rollbacks[0].to_version, 0u);
  const auto sets = rig.recorder.sets();
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[1].version, 2u) << "the set rolled back to is published under a new version";
  EXPECT_TRUE(sets[1].G.isZero()) << "SAS only: there was no set before";
  EXPECT_EQ(rig.thread->counts().rollbacks, 1u);
}

TEST(AdaptationThread, AResponseGrowingAfterTheWatchAsksForANewCycle) {
  Rig rig(
      5, {CycleOutcome::adopt, CycleOutcome::refused, CycleOutcome::refused, CycleOutcome::refused},
      quick_guard());
  rig.feed_to(kWindow + 5);
  rig.feed_to(kWindow + 5 + 80);  // settled and watched: trusted
  rig.amplitude *= 4.0;
  rig.feed_to(4 * kWindow + 5);
  EXPECT_TRUE(rig.recorder.rollbacks().empty()) << "growth after the watch is not the swap's";
  const auto reports = rig.recorder.reports();
  ASSERT_GE(reports.size(), 2u);
  bool asked = false;
  for (std::size_t i = 1; i < reports.size(); ++i)
    asked = asked || reports[i].trigger == "flexible response grew";
  EXPECT_TRUE(asked) << "no cycle was asked for by the growth";
  EXPECT_EQ(rig.recorder.sets().size(), 1u);
}

// The feeder, an operator and a monitoring thread at once, cycles running asynchronously: every
// set the loop gets is an adopted cycle's, versions in order, and the counts agree with the run
// log (ThreadSanitizer checks the rest in the tsan preset).
TEST(AdaptationThread, ConcurrentFeedRequestsAndCountsStayConsistent) {
  Rig rig(0,
          {CycleOutcome::adopt, CycleOutcome::refused, CycleOutcome::adopt, CycleOutcome::failed});
  std::atomic<bool> done{false};
  std::thread operator_thread([&] {
    while (!done.load()) {
      rig.thread->request_cycle();
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  std::thread monitor_thread([&] {
    std::uint64_t last = 0;
    while (!done.load()) {
      const std::uint64_t cycles = rig.thread->counts().cycles;
      EXPECT_GE(cycles, last) << "the cycle count went back";
      last = cycles;
      std::this_thread::yield();
    }
  });
  for (int k = 0; k < 40; ++k) {
    rig.feed_to(rig.fed + kWindow);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  done.store(true);
  operator_thread.join();
  monitor_thread.join();
  rig.thread->stop();
  const auto sets = rig.recorder.sets();
  const auto reports = rig.recorder.reports();
  const AdaptationCounts n = rig.thread->counts();
  EXPECT_GE(n.cycles, 4u);
  EXPECT_EQ(n.cycles, reports.size());
  EXPECT_EQ(n.adopted, sets.size());
  EXPECT_EQ(n.adopted + n.refused + n.failed, n.cycles);
  std::size_t adopted_seen = 0;
  for (std::size_t i = 0; i < reports.size(); ++i) {
    EXPECT_EQ(reports[i].cycle, i + 1);
    if (reports[i].outcome != CycleOutcome::adopt) {
      EXPECT_EQ(reports[i].version, 0u);
      continue;
    }
    ASSERT_LT(adopted_seen, sets.size());
    const PublishedSet& s = sets[adopted_seen++];
    EXPECT_EQ(s.version, adopted_seen) << "versions out of order";
    EXPECT_EQ(reports[i].version, s.version);
    EXPECT_EQ(s.G(0, 0), static_cast<double>(i + 1)) << "a set that is not its cycle's";
  }
}

}  // namespace
}  // namespace midaas::adaptation
