// systemd notification without libsystemd: the datagrams that arrive at a socket standing in for
// systemd's ($NOTIFY_SOCKET, path and abstract), the watchdog variables, and midaas-fcs's
// heartbeat: READY=1 after the first step, WATCHDOG=1 only while the step count advances.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "fcs/app/service_heartbeat.hpp"
#include "platform/service/service_notifier.hpp"

namespace midaas::platform {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

// The systemd side: a datagram socket bound to an address in $NOTIFY_SOCKET syntax.
class FakeSystemd {
 public:
  explicit FakeSystemd(const std::string& address) : address_(address) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::memcpy(a.sun_path, address.data(), address.size());
    if (address[0] == '@')
      a.sun_path[0] = '\0';
    else
      unlink(address.c_str());
    const auto size = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address.size() +
                                             (address[0] == '/' ? 1 : 0));
    bound_ = bind(fd_, reinterpret_cast<sockaddr*>(&a), size) == 0;
  }
  ~FakeSystemd() {
    close(fd_);
    if (address_[0] == '/')
      unlink(address_.c_str());
  }
  bool bound() const { return bound_; }
  // The datagrams that arrive within `wait`, in order.
  std::vector<std::string> received(std::chrono::milliseconds wait) {
    std::vector<std::string> out;
    pollfd p{fd_, POLLIN, 0};
    while (poll(&p, 1, static_cast<int>(wait.count())) == 1) {
      char buffer[256];
      const ssize_t n = recv(fd_, buffer, sizeof(buffer), 0);
      if (n < 0)
        break;
      out.emplace_back(buffer, static_cast<std::size_t>(n));
      wait = 0ms;
    }
    return out;
  }

 private:
  std::string address_;
  int fd_ = -1;
  bool bound_ = false;
};

std::string unique_name(const char* what) {
  return std::string(what) + "-" + std::to_string(getpid());
}

TEST(ServiceNotifier, SendsEachStateAsOneDatagramToAPathSocket) {
  const std::string path = ::testing::TempDir() + unique_name("notify");
  FakeSystemd systemd(path);
  ASSERT_TRUE(systemd.bound()) << path;
  auto notifier = ServiceNotifier::for_address(path);
  ASSERT_TRUE(notifier.ok()) << notifier.error().message;
  EXPECT_TRUE(notifier->active());
  ASSERT_TRUE(notifier->notify("READY=1").ok());
  ASSERT_TRUE(notifier->notify("WATCHDOG=1").ok());
  EXPECT_THAT(systemd.received(1000ms), ::testing::ElementsAre("READY=1", "WATCHDOG=1"));
}

TEST(ServiceNotifier, ReachesAnAbstractSocket) {
  const std::string address = "@midaas-" + unique_name("notify");
  FakeSystemd systemd(address);
  ASSERT_TRUE(systemd.bound()) << address;
  auto notifier = ServiceNotifier::for_address(address);
  ASSERT_TRUE(notifier.ok()) << notifier.error().message;
  ASSERT_TRUE(notifier->notify("READY=1").ok());
  EXPECT_THAT(systemd.received(1000ms), ::testing::ElementsAre("READY=1"));
}

TEST(ServiceNotifier, WithoutNotifySocketSendsNothing) {
  unsetenv("NOTIFY_SOCKET");
  auto notifier = ServiceNotifier::from_environment();
  ASSERT_TRUE(notifier.ok());
  EXPECT_FALSE(notifier->active());
  EXPECT_TRUE(notifier->notify("READY=1").ok());
}

TEST(ServiceNotifier, BadAddressesAreRefusedByName) {
  auto relative = ServiceNotifier::for_address("run/notify");
  ASSERT_FALSE(relative.ok());
  EXPECT_THAT(relative.error().message, HasSubstr("NOTIFY_SOCKET \"run/notify\": must be an"));
  auto long_path = ServiceNotifier::for_address("/" + std::string(200, 'x'));
  ASSERT_FALSE(long_path.ok());
  EXPECT_THAT(long_path.error().message, HasSubstr("longer than a unix socket address"));
  // Nobody listening: the send fails, naming the socket.
  auto nobody = ServiceNotifier::for_address(::testing::TempDir() + unique_name("nobody"));
  ASSERT_TRUE(nobody.ok());
  const Status sent = nobody->notify("READY=1");
  ASSERT_FALSE(sent.ok());
  EXPECT_THAT(sent.error().message, HasSubstr("sending \"READY=1\""));
}

TEST(WatchdogInterval, ReadsWatchdogUsecForThisProcessOnly) {
  unsetenv("WATCHDOG_PID");
  unsetenv("WATCHDOG_USEC");
  auto none = watchdog_interval_from_environment();
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());

  setenv("WATCHDOG_USEC", "2000000", 1);
  auto two_s = watchdog_interval_from_environment();
  ASSERT_TRUE(two_s.ok());
  EXPECT_EQ(two_s->value(), 2s);

  setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);
  auto ours = watchdog_interval_from_environment();
  ASSERT_TRUE(ours.ok());
  EXPECT_EQ(ours->value(), 2s);
  setenv("WATCHDOG_PID", std::to_string(getpid() + 1).c_str(), 1);
  auto theirs = watchdog_interval_from_environment();
  ASSERT_TRUE(theirs.ok());
  EXPECT_FALSE(theirs->has_value());
  unsetenv("WATCHDOG_PID");

  setenv("WATCHDOG_USEC", "2s", 1);
  auto bad = watchdog_interval_from_environment();
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.error().message, HasSubstr("WATCHDOG_USEC \"2s\""));
  unsetenv("WATCHDOG_USEC");
}

TEST(ServiceHeartbeat, ReadyAfterTheFirstStepThenWatchdogOnlyWhileTheLoopSteps) {
  const std::string path = ::testing::TempDir() + unique_name("heartbeat");
  FakeSystemd systemd(path);
  ASSERT_TRUE(systemd.bound()) << path;
  auto notifier = ServiceNotifier::for_address(path);
  ASSERT_TRUE(notifier.ok()) << notifier.error().message;
  std::atomic<std::uint64_t> steps{0};
  {
    fcs::ServiceHeartbeat heartbeat(*notifier, steps, 40ms);  // pings every 20 ms
    // Not ready before the first step.
    EXPECT_TRUE(systemd.received(100ms).empty());
    steps = 1;
    EXPECT_THAT(systemd.received(200ms), ::testing::ElementsAre("READY=1"));
    // A stepping loop is pinged for ...
    const auto until = std::chrono::steady_clock::now() + 200ms;
    while (std::chrono::steady_clock::now() < until) {
      steps.fetch_add(1);
      std::this_thread::sleep_for(4ms);
    }
    const auto pings = systemd.received(50ms);
    EXPECT_GE(pings.size(), 3u);
    for (const auto& p : pings)
      EXPECT_EQ(p, "WATCHDOG=1");
    // ... a stalled one is not (at most the ping for the last steps above).
    std::this_thread::sleep_for(50ms);
    systemd.received(0ms);
    EXPECT_TRUE(systemd.received(200ms).empty());
  }
  EXPECT_THAT(systemd.received(200ms), ::testing::ElementsAre("STOPPING=1"));
}

}  // namespace
}  // namespace midaas::platform
