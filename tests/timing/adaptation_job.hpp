#pragma once
// The load the timing test puts on core 0 while the loop runs on core 1: the flight computer's
// real adaptation thread (adapt/adaptation AdaptationThread: SCHED_OTHER, pinned, BLAS on one
// thread) cycling on the reference aircraft -- SSID of a 20 s, 81-sensor window, MIDAAS
// synthesis inside the envelope on the identified model and a two-model nominal library -- fed
// by a drain-like thread on the same core that replays a recorded window (reference_adaptation)
// about 100x faster than the loop rate, so a new full window is due whenever a cycle ends. The
// test asserts the thread cycled (load was real), not what it found.

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "adapt/adaptation/adaptation_cycle.hpp"
#include "adapt/adaptation/adaptation_thread.hpp"
#include "platform/core/blas_threads.hpp"
#include "tests/support/reference_adaptation.hpp"

namespace midaas::test {

class AdaptationJob final : public adaptation::GainPublisher {
 public:
  explicit AdaptationJob(int cpu) {
    platform::set_blas_threads(1);
    ReferenceAdaptation r =
        reference_adaptation(std::filesystem::temp_directory_path() / "midaas_timing_adaptation");
    window_.emplace(std::move(*r.window));
    adaptation::ThreadOptions o;
    o.loop_period_s = r.Ts;
    o.surfaces = window_->command.cols();
    o.sensors = window_->y.cols();
    o.cpu = cpu;
    adaptation::AdaptationPorts ports;
    ports.gains = this;
    thread_ = std::make_unique<adaptation::AdaptationThread>(
        r.config, std::make_unique<adaptation::LibraryCycleRunner>(std::move(*r.library), r.config),
        o, ports);
    started_ = thread_->start().ok();
    feeder_ = std::thread([this, cpu] { feed(cpu); });
  }
  ~AdaptationJob() override {
    stop_.store(true);
    feeder_.join();
    thread_->stop();
  }
  AdaptationJob(const AdaptationJob&) = delete;
  AdaptationJob& operator=(const AdaptationJob&) = delete;

  bool started() const { return started_; }
  adaptation::AdaptationCounts counts() const { return thread_->counts(); }
  void publish(const adaptation::PublishedSet&) override {}

 private:
  void feed(int cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    const auto& w = *window_;
    std::vector<double> exc(static_cast<std::size_t>(w.excitation.cols()));
    std::vector<double> cmd(exc.size()), y(static_cast<std::size_t>(w.y.cols()));
    const std::vector<std::uint8_t> flags(y.size(), 0);
    for (std::int64_t k = 0; !stop_.load(std::memory_order_relaxed); ++k) {
      const Eigen::Index row = static_cast<Eigen::Index>(k % w.samples());
      for (std::size_t j = 0; j < exc.size(); ++j) {
        exc[j] = w.excitation(row, static_cast<Eigen::Index>(j));
        cmd[j] = w.command(row, static_cast<Eigen::Index>(j));
      }
      for (std::size_t j = 0; j < y.size(); ++j)
        y[j] = w.y(row, static_cast<Eigen::Index>(j));
      adaptation::LoopSample s;
      s.time_ns = k * 4'000'000;
      s.excitation = exc;
      s.command = cmd;
      s.y = y;
      s.sensor_flags = flags;
      thread_->feed(s);
      if (k % 25 == 24)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  std::optional<adaptation::WindowSnapshot> window_;
  std::unique_ptr<adaptation::AdaptationThread> thread_;
  bool started_ = false;
  std::atomic<bool> stop_{false};
  std::thread feeder_;
};

}  // namespace midaas::test
