#pragma once
// The adaptation thread inside the flight computer: it keeps a window of the loop's own data
// (fed one sample at a time from the telemetry drain, never from the loop), decides when a cycle
// is due, runs it at low priority on its own core, and hands the loop a new set only when the
// cycle found one inside the envelope. Triggers: a full new window, a surface newly flagged (a
// redesign without it on the last identified model), a flexible response that grew with no
// swap, an operator request. After a swap the guard watches the flexible response and rolls
// back to the previous set (or SAS only) when it grows. Excitation runs only while a window is
// wanted (excitation_schedule.hpp), and only excited windows are identified. Everything the
// thread does to the outside happens inside feed(), on the feeder's thread, so a lockstep run is
// repeatable: with publish_after_samples > 0 a cycle's outcome is handed over exactly that many
// samples after its trigger (feed() waits for it there).

#include <Eigen/Dense>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "adapt/adaptation/adaptation_config.hpp"
#include "adapt/adaptation/adaptation_ports.hpp"
#include "adapt/adaptation/cycle_runner.hpp"
#include "adapt/adaptation/excitation_schedule.hpp"
#include "adapt/adaptation/flexible_response_monitor.hpp"
#include "adapt/adaptation/loop_data_window.hpp"
#include "adapt/adaptation/swap_guard.hpp"

namespace midaas::adaptation {

struct ThreadOptions {
  double loop_period_s = 0.004;
  Eigen::Index surfaces = 3;
  Eigen::Index sensors = 81;
  int cpu = -1;                             // core of the thread (-1: not pinned); never the loop's
  std::uint64_t publish_after_samples = 0;  // lockstep latency of a cycle; 0: when ready
};

struct AdaptationCounts {
  std::uint64_t cycles = 0, adopted = 0, refused = 0, failed = 0, rollbacks = 0;
};
// "N cycles, A adopted, R refused, F failed, B rollbacks" (the flight computers' summaries).
std::string describe(const AdaptationCounts& counts);

class AdaptationThread {
 public:
  // `runner` does the cycles' work on the thread (LibraryCycleRunner in the flight computer).
  AdaptationThread(AdaptationConfig config, std::unique_ptr<CycleRunner> runner,
                   const ThreadOptions& options, const AdaptationPorts& ports);
  ~AdaptationThread();
  AdaptationThread(const AdaptationThread&) = delete;
  AdaptationThread& operator=(const AdaptationThread&) = delete;

  // The cycle thread: SCHED_OTHER, pinned to options.cpu when >= 0, BLAS on one thread.
  Status start();
  void stop();

  // Feeder thread: one loop sample, in order. The spans have the configured sizes.
  void feed(const LoopSample& sample);
  // Any thread: run a cycle on the current window as soon as one can run.
  void request_cycle() { operator_request_.store(true, std::memory_order_relaxed); }
  AdaptationCounts counts() const;

 private:
  enum class Job { none, cycle, redesign };
  void body();
  void start_jobs();
  void hand_over();
  void guard(double time_s);
  void schedule_excitation(bool excited);
  void publish(PublishedSet set);

  AdaptationConfig config_;
  std::unique_ptr<CycleRunner> runner_;
  ThreadOptions options_;
  AdaptationPorts ports_;

  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  LoopDataWindow window_;
  WindowSnapshot snapshot_;  // written by feed() only while no job runs
  FlexibleResponseMonitor monitor_;
  SwapGuard guard_;
  std::uint64_t samples_ = 0;
  std::int64_t last_time_ns_ = 0;
  std::uint32_t lost_ = 0;  // surfaces flagged so far
  bool redesign_pending_ = false;
  bool growth_pending_ = false;
  std::atomic<bool> operator_request_{false};

  Job job_ = Job::none;
  bool running_ = false;  // a job was posted and its outcome is not handed over yet
  bool finished_ = false;
  std::string trigger_;
  std::uint32_t job_lost_ = 0;
  std::uint64_t job_sample_ = 0;
  std::int64_t job_time_ns_ = 0;
  CycleReport result_;
  PublishedSet result_set_;
  std::optional<IdentifiedModel> result_model_;
  std::optional<IdentifiedModel> held_model_;

  std::uint64_t next_version_ = 1;
  PublishedSet current_, previous_;  // version 0: SAS only
  // Whether the thread excites (a control and a level): else windows are the aircraft's own motion.
  bool excites_ = false;
  ExcitationSchedule schedule_;
  bool excitation_on_ = false;
  AdaptationCounts counts_;

  bool stop_ = false;
  std::thread thread_;
};

}  // namespace midaas::adaptation
