// SocketCAN on a real vcan0 (in the tools/uml-run guest, or natively where the host has vcan):
// two sockets exchange frames with kernel timestamps, the actuator buses talk over it, error
// frames injected by a raw socket drive the bus-state machine to bus-off and back, TX overflow
// (a tbf qdisc that drops) is counted and never blocks, interface down is detected, kernel RX
// drops are counted, and a candump capture decodes with hal/can/midaas.dbc. Skips where the
// kernel has no AF_CAN or no vcan0, except in the tools/uml-run guest, where that fails.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>
#include <thread>
#include <vector>

#include "hal/can/bus_state_machine.hpp"
#include "hal/can/can_actuator_bus.hpp"
#include "hal/can/can_ecu_bus.hpp"
#include "hal/can/codec.hpp"
#include "hal/can/socketcan_transport.hpp"
#include "platform/testing/allocation_counter.hpp"
#include "tests/hal/support/dbc_reader.hpp"

namespace midaas::hal::can {
namespace {

const char* kIf = "vcan0";

std::int64_t mono_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

std::unique_ptr<SocketCanTransport> open_or_skip(const SocketCanOptions& o = {}) {
  auto t = SocketCanTransport::open(kIf, o);
  if (!t)
    return nullptr;
  return std::move(*t);
}

// tools/uml-run's guest sets MIDAAS_UML_GUEST=1. There vcan0 and its tools must work, so what
// skips natively fails: else hal_vcan_uml would pass with every case skipped.
bool in_uml_guest() {
  const char* v = std::getenv("MIDAAS_UML_GUEST");
  return v != nullptr && std::string_view(v) == "1";
}

#define SKIP_OR_FAIL_IN_GUEST(message)                                              \
  do {                                                                              \
    if (in_uml_guest()) {                                                           \
      FAIL() << message << " (inside the tools/uml-run guest, where it must work)"; \
    }                                                                               \
    GTEST_SKIP() << message;                                                        \
  } while (false)

#define REQUIRE_VCAN(var, ...)                                                         \
  auto var = open_or_skip(__VA_ARGS__);                                                \
  if (!var) {                                                                          \
    SKIP_OR_FAIL_IN_GUEST(SocketCanTransport::open(kIf, {}).error().message            \
                          << " (run through tools/uml-run, or create vcan0 on a host " \
                             "with AF_CAN)");                                          \
  }

// Polls `t` until a frame arrives or 1 s passes.
bool receive_within(FrameTransport& t, CanFrame& f) {
  const std::int64_t end = mono_ns() + 1'000'000'000;
  while (mono_ns() < end) {
    const RxStatus r = t.receive(f);
    if (r == RxStatus::kFrame)
      return true;
    if (r != RxStatus::kEmpty)
      return false;
  }
  return false;
}

constexpr std::uint32_t kProbeId = 0x7FF;

// Lines of a candump -L capture that are not probe frames.
std::size_t profile_lines(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    if (line.find(" 7FF#") == std::string::npos)
      ++n;
  }
  return n;
}

std::uintmax_t file_size(const std::string& path) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(path, ec);
  return ec ? 0 : n;
}

int sh(const std::string& cmd) {
  return std::system((cmd + " >/dev/null 2>&1").c_str());
}

TEST(Vcan, TwoSocketsExchangeFramesWithKernelTimestamps) {
  REQUIRE_VCAN(a);
  REQUIRE_VCAN(b);
  CommandPayload c;
  c.position_rad = {0.1, 0.2, 0.3};
  const std::int64_t before = mono_ns();
  ASSERT_EQ(a->send(encode_command(c)), TxStatus::kOk);
  CanFrame f;
  ASSERT_TRUE(receive_within(*b, f));
  const std::int64_t after = mono_ns();
  EXPECT_EQ(f.id, 0x100u);
  CommandPayload out;
  EXPECT_EQ(decode_command(f, out), DecodeError::kNone);
  // The kernel stamp, moved to CLOCK_MONOTONIC, lies between our send and our read; the slack
  // covers the clock-offset measurement, whose error is half the time between two
  // clock_gettime calls (a trapped syscall in the UML guest).
  constexpr std::int64_t kSlack = 500'000;
  EXPECT_GE(f.timestamp_ns, before - kSlack);
  EXPECT_LE(f.timestamp_ns, after + kSlack);
  EXPECT_NE(f.timestamp_ns, 0);
  EXPECT_EQ(a->receive(f), RxStatus::kEmpty);  // no own messages by default
}

TEST(Vcan, ActuatorBusesRoundTripAndLatency) {
  REQUIRE_VCAN(ta);
  REQUIRE_VCAN(tb);
  CanBusConfig cfg;
  CanActuatorBus fcs(*ta, cfg);
  CanEcuBus plant(*tb, cfg);
  constexpr int kTrips = 200;
  std::vector<std::int64_t> rtt;
  rtt.reserve(kTrips);
  ActuatorCommand cmd;
  ActuatorCommand got;
  platform::ScopedAllocationCheck heap;  // SocketCAN send/receive and both buses: no heap
  for (int i = 0; i < kTrips; ++i) {
    cmd.position_rad = {1e-3 * (i % 100), -1e-3 * (i % 50), 0.0};
    const std::int64_t t0 = mono_ns();
    ASSERT_EQ(fcs.send(cmd), SendResult::kSent);
    bool answered = false;
    while (!answered && mono_ns() - t0 < 1'000'000'000) {
      if (plant.poll(mono_ns(), got)) {
        ASSERT_EQ(plant.send_feedback(Surface::kStabilator, {got.position_rad[0], 0.0,
                                                             actuator_status::kEngaged, mono_ns()}),
                  SendResult::kSent);
        answered = true;
      }
    }
    ASSERT_TRUE(answered) << "trip " << i;
    const std::uint64_t frames = fcs.feedback(Surface::kStabilator).frames;
    while (fcs.feedback(Surface::kStabilator).frames == frames && mono_ns() - t0 < 1'000'000'000) {
      fcs.poll(mono_ns());
    }
    ASSERT_GT(fcs.feedback(Surface::kStabilator).frames, frames) << "trip " << i;
    rtt.push_back(mono_ns() - t0);
    EXPECT_NEAR(fcs.feedback(Surface::kStabilator).position_rad,
                quantize_command_position(cmd.position_rad[0]), 1e-9);
    EXPECT_EQ(fcs.feedback(Surface::kStabilator).command_echo, i & 0xF);
  }
  EXPECT_EQ(heap.allocations(), 0u);
  EXPECT_EQ(fcs.stats().dropped(), 0u);
  EXPECT_EQ(plant.stats().dropped(), 0u);
  EXPECT_TRUE(fcs.feedback(Surface::kStabilator).alive);
  std::sort(rtt.begin(), rtt.end());
  const double p50 = rtt[rtt.size() / 2] / 1e3;
  const double p99 = rtt[rtt.size() * 99 / 100] / 1e3;
  std::printf("vcan command->feedback round trip over %d trips: p50 %.1f us, p99 %.1f us\n", kTrips,
              p50, p99);
  ::testing::Test::RecordProperty("rtt_p50_us", std::to_string(p50));
  ::testing::Test::RecordProperty("rtt_p99_us", std::to_string(p99));
}

TEST(Vcan, InjectedErrorFramesDriveBusOffAndRecovery) {
  REQUIRE_VCAN(injector);
  REQUIRE_VCAN(ta);
  CanBusConfig cfg;
  cfg.bus_off_recovery_ns = 0;  // recover on the restart notice only: guest stalls can't interfere
  CanActuatorBus fcs(*ta, cfg);
  auto step = [&](const CanFrame& err) {
    ASSERT_EQ(injector->send_error_frame(err), TxStatus::kOk);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    fcs.poll(mono_ns());
  };
  step(make_controller_error_frame(BusState::kErrorWarning, 97, 0));
  EXPECT_EQ(fcs.stats().state, BusState::kErrorWarning);
  step(make_controller_error_frame(BusState::kErrorPassive, 140, 0));
  EXPECT_EQ(fcs.stats().state, BusState::kErrorPassive);
  EXPECT_EQ(fcs.stats().tx_error_counter, 140);
  step(make_bus_off_frame());
  EXPECT_EQ(fcs.stats().state, BusState::kBusOff);
  EXPECT_EQ(fcs.send(ActuatorCommand{}), SendResult::kBusOff);
  step(make_restarted_frame());
  EXPECT_EQ(fcs.stats().state, BusState::kErrorActive);
  EXPECT_EQ(fcs.send(ActuatorCommand{}), SendResult::kSent);
  EXPECT_EQ(fcs.stats().rx_error_frames, 4u);
  EXPECT_EQ(fcs.stats().bus_off_events, 1u);
  EXPECT_EQ(fcs.stats().restarts, 1u);
}

TEST(Vcan, ErrorFramesReachOnlySubscribers) {
  REQUIRE_VCAN(injector);
  SocketCanOptions no_err;
  no_err.error_frames = false;
  REQUIRE_VCAN(deaf, no_err);
  ASSERT_EQ(injector->send_error_frame(make_bus_off_frame()), TxStatus::kOk);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  CanFrame f;
  EXPECT_EQ(deaf->receive(f), RxStatus::kEmpty);
}

TEST(Vcan, TxOverflowIsCountedAndNeverBlocks) {
  REQUIRE_VCAN(ta);
  REQUIRE_VCAN(sink);
  // vcan never stops its queue; a token bucket that drops makes the kernel answer ENOBUFS.
  if (sh(std::string("tc qdisc replace dev ") + kIf + " root tbf rate 8kbit burst 128 limit 64") !=
      0) {
    SKIP_OR_FAIL_IN_GUEST("tc tbf qdisc not available");
  }
  CanActuatorBus fcs(*ta, CanBusConfig{});
  constexpr int kSends = 400;
  std::int64_t worst = 0;
  const std::int64_t start = mono_ns();
  int queue_full = 0;
  for (int i = 0; i < kSends; ++i) {
    const std::int64_t t0 = mono_ns();
    if (fcs.send(ActuatorCommand{}) == SendResult::kQueueFull)
      ++queue_full;
    worst = std::max(worst, mono_ns() - t0);
  }
  const std::int64_t total = mono_ns() - start;
  sh(std::string("tc qdisc del dev ") + kIf + " root");
  EXPECT_GT(fcs.stats().tx_overflow, 0u);
  EXPECT_EQ(fcs.stats().tx_overflow, static_cast<std::uint64_t>(queue_full));
  EXPECT_EQ(fcs.stats().tx_frames + fcs.stats().tx_overflow, static_cast<std::uint64_t>(kSends));
  // At 8 kbit/s kSends frames would take minutes if send() waited for the bucket.
  EXPECT_LT(total, 5'000'000'000);
  std::printf("tx overflow: %llu of %d refused, worst send() %.1f us\n",
              static_cast<unsigned long long>(fcs.stats().tx_overflow), kSends, worst / 1e3);
}

TEST(Vcan, KernelReceiveDropsAreCounted) {
  REQUIRE_VCAN(ta);
  SocketCanOptions small;
  small.rcvbuf_bytes = 1;  // the kernel raises it to its minimum
  REQUIRE_VCAN(tb, small);
  CanActuatorBus fcs(*ta, CanBusConfig{});
  // A guest stall of more than the command timeout between the sends and the polls would make
  // the ECU resynchronise its counter check (a restarted commander) and forgive the gap.
  CanBusConfig patient;
  patient.command_timeout_ns = 60'000'000'000;
  CanEcuBus plant(*tb, patient);
  for (int i = 0; i < 300; ++i)
    fcs.send(ActuatorCommand{});
  ActuatorCommand got;
  for (int i = 0; i < 10; ++i)
    plant.poll(mono_ns(), got);
  // The kernel reports its drop count with the next frame it does queue.
  fcs.send(ActuatorCommand{});
  for (int i = 0; i < 10; ++i)
    plant.poll(mono_ns(), got);
  const auto& s = plant.stats();
  EXPECT_GT(s.rx_overflow, 0u);
  // Every frame is accounted for: applied, dropped by us (counter gap after the loss), or
  // dropped by the kernel.
  EXPECT_EQ(s.rx_frames + s.dropped() + s.rx_overflow, 301u);
  // The kernel's drops are one run just before the last frame, which the 4-bit alive counter
  // sees as a step of (drops + 1) mod 16: a jump, unless the step falls in the accepted gap or
  // repeats (how many frames fit the minimum buffer varies). The kernel's count reports the loss
  // either way.
  const std::uint64_t step = (s.rx_overflow + 1) % 16;
  EXPECT_EQ(s.drop_counter_jump, step > patient.max_counter_delta ? 1u : 0u) << step;
  EXPECT_EQ(s.drop_counter_repeated, step == 0 ? 1u : 0u) << step;
}

TEST(Vcan, InterfaceDownIsDetected) {
  REQUIRE_VCAN(ta);
  CanActuatorBus fcs(*ta, CanBusConfig{});
  ASSERT_EQ(fcs.send(ActuatorCommand{}), SendResult::kSent);
  if (sh(std::string("ip link set ") + kIf + " down") != 0)
    SKIP_OR_FAIL_IN_GUEST("cannot set link");
  const SendResult down = fcs.send(ActuatorCommand{});
  fcs.poll(mono_ns());
  sh(std::string("ip link set ") + kIf + " up");
  EXPECT_EQ(down, SendResult::kLinkDown);
  EXPECT_EQ(fcs.stats().link_down_events, 1u);
  EXPECT_EQ(fcs.send(ActuatorCommand{}), SendResult::kSent);
  EXPECT_FALSE(fcs.stats().link_down);
}

TEST(Vcan, CandumpCaptureDecodesWithTheDbc) {
  REQUIRE_VCAN(ta);
  REQUIRE_VCAN(tb);
  auto dbc = test::read_dbc(MIDAAS_SOURCE_DIR "/hal/can/midaas.dbc");
  ASSERT_TRUE(dbc) << dbc.error().message;
  // $TMPDIR: the guest's scratch tmpfs inside tools/uml-run.
  std::string dir = (std::filesystem::temp_directory_path() / "midaas-candump-XXXXXX").string();
  ASSERT_NE(mkdtemp(dir.data()), nullptr);
  const std::string log = dir + "/capture.log";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // -L: log format; the capture file is the child's stdout, line-buffered (stdbuf) so the
    // test can watch it grow; -d reports frames the kernel dropped for candump.
    if (!freopen(log.c_str(), "w", stdout))
      _exit(126);
    if (!freopen((log + ".err").c_str(), "w", stderr))
      _exit(126);
    execlp("stdbuf", "stdbuf", "-oL", "candump", "-d", "-L", kIf, static_cast<char*>(nullptr));
    _exit(127);
  }
  // Probe frames (an id outside the profile) until candump has logged one.
  CanFrame probe;
  probe.id = kProbeId;
  probe.dlc = 0;
  for (int i = 0; i < 250 && file_size(log) == 0; ++i) {
    ta->send(probe);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GT(file_size(log), 0u) << "candump never logged";

  CanActuatorBus fcs(*ta, CanBusConfig{});
  CanEcuBus plant(*tb, CanBusConfig{});
  constexpr int kSteps = 40;
  ActuatorCommand cmd;
  ActuatorCommand got;
  for (int i = 0; i < kSteps; ++i) {
    cmd.position_rad = {0.01 * i, -0.005 * i, 0.002 * i};
    cmd.throttle = 0.02 * i;
    ASSERT_EQ(fcs.send(cmd), SendResult::kSent);
    const std::int64_t t0 = mono_ns();
    while (!plant.poll(mono_ns(), got) && mono_ns() - t0 < 1'000'000'000) {
    }
    for (std::size_t s = 0; s < kSurfaces; ++s) {
      plant.send_feedback(surface_at(s), {got.position_rad[s], 0.1 * i, 1, mono_ns()});
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // paced like a loop
  }
  ASSERT_EQ(plant.send_heartbeat(Surface::kRudder, NodeState::kOperational, mono_ns()),
            SendResult::kSent);
  // Stop candump once every profile frame is in the capture (or after 10 s).
  const std::size_t expected = 4 * kSteps + 1;
  for (int i = 0; i < 1000 && profile_lines(log) < expected; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ta->send(probe);
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);

  std::ifstream in(log);
  std::string line;
  int commands = 0;
  int feedbacks = 0;
  int heartbeats = 0;
  while (std::getline(in, line)) {
    CanFrame f;
    ASSERT_TRUE(test::parse_candump_line(line, f)) << line;
    if (f.id == kProbeId)
      continue;
    const auto* m = dbc->message(f.id);
    ASSERT_NE(m, nullptr) << "frame not in the .dbc: " << line;
    ASSERT_EQ(f.dlc, m->dlc) << line;
    const auto v = test::dbc_decode(*m, f);
    if (f.id == 0x100) {
      CommandPayload p;
      ASSERT_EQ(decode_command(f, p), DecodeError::kNone) << line;
      EXPECT_NEAR(v.at("StabilatorCmd"), 0.01 * commands, 0.5e-4) << line;
      EXPECT_NEAR(v.at("AileronCmd"), -0.005 * commands, 0.5e-4) << line;
      EXPECT_NEAR(v.at("RudderCmd"), 0.002 * commands, 0.5e-4) << line;
      EXPECT_NEAR(v.at("ThrottleCmd"), std::min(0.02 * commands, 1.0), 0.5e-3) << line;
      EXPECT_EQ(v.at("AliveCounter"), commands & 0xF);
      ++commands;
    } else if (f.id >= 0x181 && f.id <= 0x183) {
      FeedbackPayload p;
      ASSERT_EQ(decode_feedback(f, p), DecodeError::kNone) << line;
      EXPECT_EQ(v.at("Engaged"), 1);
      EXPECT_NEAR(v.at("Rate"), 0.1 * (feedbacks / 3), 0.5e-3) << line;
      ++feedbacks;
    } else {
      HeartbeatPayload p;
      ASSERT_EQ(decode_heartbeat(f, p), DecodeError::kNone) << line;
      EXPECT_EQ(v.at("NodeState"), 1);
      ++heartbeats;
    }
  }
  if (commands != kSteps || feedbacks != 3 * kSteps || heartbeats != 1) {  // diagnostics
    std::ifstream again(log);
    std::string all((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>());
    std::ifstream err(log + ".err");
    std::string errs((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    ADD_FAILURE() << "candump exit status " << status << ", stderr: " << errs << "\ncapture tail:\n"
                  << all.substr(all.size() > 900 ? all.size() - 900 : 0);
  }
  std::remove(log.c_str());
  std::remove((log + ".err").c_str());
  rmdir(dir.c_str());
  EXPECT_EQ(commands, kSteps);
  EXPECT_EQ(feedbacks, 3 * kSteps);
  EXPECT_EQ(heartbeats, 1);
}

}  // namespace
}  // namespace midaas::hal::can
