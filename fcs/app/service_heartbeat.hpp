#pragma once
// midaas-fcs's reports to systemd (Type=notify, WatchdogSec=): READY=1 once the loop has taken
// its first step, WATCHDOG=1 every half watchdog interval while the loop's step count advances,
// STOPPING=1 at the end. A normal-priority thread of its own, never the loop's: a loop that
// stops stepping stops the pings, and systemd restarts the service.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <thread>

#include "platform/service/service_notifier.hpp"

namespace midaas::fcs {

class ServiceHeartbeat {
 public:
  // steps: the loop's step counter; watchdog: nullopt for READY=1 / STOPPING=1 only.
  ServiceHeartbeat(const platform::ServiceNotifier& notifier,
                   const std::atomic<std::uint64_t>& steps,
                   std::optional<std::chrono::microseconds> watchdog);
  ServiceHeartbeat(const ServiceHeartbeat&) = delete;
  ServiceHeartbeat& operator=(const ServiceHeartbeat&) = delete;
  // Sends STOPPING=1 and joins the thread.
  ~ServiceHeartbeat();

  // Sends that failed (e.g. systemd gone); the heartbeat keeps going.
  std::uint64_t failed_sends() const { return failed_sends_.load(); }

 private:
  void run();
  void send(const char* state);

  const platform::ServiceNotifier& notifier_;
  const std::atomic<std::uint64_t>& steps_;
  std::chrono::microseconds poll_;
  bool watchdog_;
  std::atomic<std::uint64_t> failed_sends_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace midaas::fcs
