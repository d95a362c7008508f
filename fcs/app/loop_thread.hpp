#pragma once
// The loop's real-time thread, started before anything else is opened: midaas-fcs learns whether
// it gets SCHED_FIFO, its core and locked memory before it takes the bus, and refuses to fly
// otherwise. The thread then waits, running nothing, until it is handed the flight.

#include <functional>
#include <future>

#include "platform/core/result.hpp"
#include "platform/rt/rt_thread.hpp"

namespace midaas::fcs {

class LoopThread {
 public:
  // Error: the first real-time setting refused (config.allow_non_rt off), named.
  static Result<LoopThread> start(const platform::RtConfig& config);

  LoopThread(LoopThread&&) noexcept = default;
  LoopThread& operator=(LoopThread&&) = delete;
  // On an exit path that never flew: releases the waiting thread and joins it.
  ~LoopThread();

  const platform::RtReport& report() const { return thread_.report; }
  // Runs flight on the real-time thread and returns when it has returned.
  void fly(std::function<void()> flight);

 private:
  LoopThread(platform::RtThread thread, std::promise<std::function<void()>> handover);
  platform::RtThread thread_;
  std::promise<std::function<void()>> handover_;
};

}  // namespace midaas::fcs
