#include "fcs/app/loop_thread.hpp"

#include <utility>

namespace midaas::fcs {

Result<LoopThread> LoopThread::start(const platform::RtConfig& config) {
  std::promise<std::function<void()>> handover;
  // start_rt_thread takes a copyable body, hence the shared_future.
  std::shared_future<std::function<void()>> flight = handover.get_future().share();
  auto thread = platform::start_rt_thread(config, [flight] {
    if (const auto& fly = flight.get())
      fly();
  });
  if (!thread.ok())
    return thread.error();
  return LoopThread(std::move(thread.value()), std::move(handover));
}

LoopThread::LoopThread(platform::RtThread thread, std::promise<std::function<void()>> handover)
    : thread_(std::move(thread)), handover_(std::move(handover)) {}

LoopThread::~LoopThread() {
  if (!thread_.thread.joinable())
    return;
  handover_.set_value({});
  thread_.thread.join();
}

void LoopThread::fly(std::function<void()> flight) {
  handover_.set_value(std::move(flight));
  thread_.thread.join();
}

}  // namespace midaas::fcs
