#include "fcs/app/service_heartbeat.hpp"

namespace midaas::fcs {
namespace {
// How often the loop's first step is looked for (before READY=1).
constexpr std::chrono::microseconds kReadyPoll{10'000};
}  // namespace

ServiceHeartbeat::ServiceHeartbeat(const platform::ServiceNotifier& notifier,
                                   const std::atomic<std::uint64_t>& steps,
                                   std::optional<std::chrono::microseconds> watchdog)
    : notifier_(notifier),
      steps_(steps),
      poll_(watchdog ? *watchdog / 2 : kReadyPoll),
      watchdog_(watchdog.has_value()),
      thread_([this] { run(); }) {}

ServiceHeartbeat::~ServiceHeartbeat() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
  send("STOPPING=1");
}

void ServiceHeartbeat::send(const char* state) {
  if (!notifier_.notify(state).ok())
    failed_sends_.fetch_add(1);
}

void ServiceHeartbeat::run() {
  bool ready = false;
  std::uint64_t last = steps_.load();
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, ready ? poll_ : kReadyPoll, [this] { return stop_; })) {
    const std::uint64_t now = steps_.load();
    if (now == last && (ready || now == 0))
      continue;
    if (!ready) {
      send("READY=1");
      ready = true;
      // Without a watchdog there is nothing more to say until STOPPING=1.
      if (!watchdog_)
        return;
    } else {
      send("WATCHDOG=1");
    }
    last = now;
  }
}

}  // namespace midaas::fcs
