#include "platform/service/service_notifier.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <string>

namespace midaas::platform {
namespace {

// Parses a whole decimal string; nullopt on anything else (sign, spaces, overflow).
std::optional<unsigned long long> parse_unsigned(std::string_view text) {
  unsigned long long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || text.empty())
    return std::nullopt;
  return value;
}

}  // namespace

Result<ServiceNotifier> ServiceNotifier::from_environment() {
  const char* address = std::getenv("NOTIFY_SOCKET");
  if (address == nullptr)
    return ServiceNotifier();
  return for_address(address);
}

Result<ServiceNotifier> ServiceNotifier::for_address(std::string_view address) {
  const std::string where = "NOTIFY_SOCKET \"" + std::string(address) + "\"";
  ServiceNotifier notifier;
  if (address.size() < 2 || (address[0] != '/' && address[0] != '@'))
    return make_error(where, "must be an absolute path or @ and an abstract socket name");
  if (address.size() >= sizeof(notifier.address_.sun_path))
    return make_error(where, "is longer than a unix socket address (" +
                                 std::to_string(sizeof(notifier.address_.sun_path) - 1) +
                                 " characters)");
  notifier.address_.sun_family = AF_UNIX;
  std::memcpy(notifier.address_.sun_path, address.data(), address.size());
  // An abstract address starts with a NUL byte and is exactly as long as its name.
  if (address[0] == '@')
    notifier.address_.sun_path[0] = '\0';
  notifier.address_size_ = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address.size() +
                                                  (address[0] == '/' ? 1 : 0));
  notifier.fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (notifier.fd_ < 0)
    return make_error(where, std::string("socket(AF_UNIX, SOCK_DGRAM): ") + std::strerror(errno));
  return notifier;
}

ServiceNotifier::ServiceNotifier(ServiceNotifier&& other) noexcept
    : fd_(other.fd_), address_(other.address_), address_size_(other.address_size_) {
  other.fd_ = -1;
}

ServiceNotifier::~ServiceNotifier() {
  if (fd_ >= 0)
    close(fd_);
}

Status ServiceNotifier::notify(std::string_view state) const {
  if (fd_ < 0)
    return {};
  const ssize_t sent = sendto(fd_, state.data(), state.size(), MSG_NOSIGNAL,
                              reinterpret_cast<const sockaddr*>(&address_), address_size_);
  if (sent < 0) {
    const std::string path = address_.sun_path[0] == '\0' ? "@" + std::string(address_.sun_path + 1)
                                                          : std::string(address_.sun_path);
    return make_error("NOTIFY_SOCKET \"" + path + "\"",
                      "sending \"" + std::string(state) + "\": " + std::strerror(errno));
  }
  return {};
}

Result<std::optional<std::chrono::microseconds>> watchdog_interval_from_environment() {
  const char* usec = std::getenv("WATCHDOG_USEC");
  if (usec == nullptr)
    return std::optional<std::chrono::microseconds>();
  if (const char* pid = std::getenv("WATCHDOG_PID"); pid != nullptr) {
    const auto owner = parse_unsigned(pid);
    if (!owner)
      return make_error("WATCHDOG_PID \"" + std::string(pid) + "\"", "is not a process id");
    if (*owner != static_cast<unsigned long long>(getpid()))
      return std::optional<std::chrono::microseconds>();
  }
  const auto value = parse_unsigned(usec);
  if (!value || *value == 0)
    return make_error("WATCHDOG_USEC \"" + std::string(usec) + "\"",
                      "must be a positive number of microseconds");
  return std::optional<std::chrono::microseconds>(std::chrono::microseconds(*value));
}

}  // namespace midaas::platform
