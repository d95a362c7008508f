#pragma once
// systemd's service notification protocol (sd_notify(3)) without libsystemd: each state
// ("READY=1", "WATCHDOG=1", "STOPPING=1") is one datagram to the unix socket that $NOTIFY_SOCKET
// names ("/run/systemd/notify", or "@name" for an abstract socket). Sending never blocks.

#include <sys/socket.h>
#include <sys/un.h>

#include <chrono>
#include <optional>
#include <string_view>

#include "platform/core/result.hpp"

namespace midaas::platform {

class ServiceNotifier {
 public:
  // A notifier for $NOTIFY_SOCKET; when it is unset (not started by systemd as Type=notify),
  // one that sends nothing. Error: the variable is set but names no usable socket.
  static Result<ServiceNotifier> from_environment();
  // A notifier for one socket address (the syntax of $NOTIFY_SOCKET).
  static Result<ServiceNotifier> for_address(std::string_view address);

  ServiceNotifier(ServiceNotifier&& other) noexcept;
  ServiceNotifier& operator=(ServiceNotifier&&) = delete;
  ~ServiceNotifier();

  bool active() const { return fd_ >= 0; }
  // Sends one state; a no-op when not active. Error: the send failed (names the socket).
  Status notify(std::string_view state) const;

 private:
  ServiceNotifier() = default;
  int fd_ = -1;
  sockaddr_un address_{};
  socklen_t address_size_ = 0;
};

// The watchdog interval systemd asks for ($WATCHDOG_USEC, meant for this process when
// $WATCHDOG_PID is unset or is our pid); nullopt: no watchdog. Error: a malformed value.
Result<std::optional<std::chrono::microseconds>> watchdog_interval_from_environment();

}  // namespace midaas::platform
