// `midaas bench loop [--rate 250] [--seconds 12] [--rounds 6] [--cpu 1] [--priority 80]
//                    [--io-cpu 0] [--io-priority 70] [--can IFACE] [--no-dds] [--no-cyclictest]
//                    [--fcs-config fcs.json] [--allow-non-rt] [--json FILE]`
// One run, one table: on the same core, priority and rate, in alternating rounds,
//   - a bare clock_nanosleep(TIMER_ABSTIME) loop (platform/timing/bare_loop.hpp),
//   - cyclictest (rt-tests) as a subprocess: -m -p PRIO -a CPU -t1 -i PERIOD -h BUCKETS,
//   - the flight loop (fcs FlightLoop, 81 sensors x 3 surfaces + throttle, SAS + a dense rank-3
//     MIDAAS G) on the platform PeriodicTimer, sensors over Cyclone DDS (loopback-only domain),
//     actuators over the loopback HAL (real CAN codec) or SocketCAN with --can (vcan0 exists
//     in the UML guest: tools/uml-run -- build/bin/midaas bench loop --can vcan0),
// and prints wake lateness p50/p99/p99.9/max of the three, the loop's step compute time, and the
// end-to-end latency from sensor sample publication (DDS write) to the actuator command frame
// (loopback: send() returned, the frame is on the in-process bus; SocketCAN: the kernel receive
// timestamp of the frame on a tap socket), split into DDS delivery, wait in the slot for the
// step, and the step itself. The sensor publisher runs on the IO core at the loop rate x 1.001
// (its own clock, so the phase to the loop sweeps through the run). Targets (benchmark, not a
// test): step compute p99.9 <= 20 us; loop lateness p99 <= 1.2x cyclictest's.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "fcs/app/sensor_consistency_setup.hpp"
#include "fcs/config/fcs_config.hpp"
#include "fcs/loop/flight_loop.hpp"
#include "hal/can/can_actuator_bus.hpp"
#include "hal/can/can_ecu_bus.hpp"
#include "hal/can/codec.hpp"
#include "hal/can/socketcan_transport.hpp"
#include "hal/dds/dds_link.hpp"
#include "hal/loopback/loopback_links.hpp"
#include "platform/rt/rt_thread.hpp"
#include "platform/timing/bare_loop.hpp"
#include "platform/timing/monotonic_clock.hpp"
#include "platform/timing/periodic_timer.hpp"
#include "platform/timing/tick_audit.hpp"
#include "tools/midaas/command.hpp"

namespace {

using midaas::platform::DurationHistogram;
using midaas::platform::Nanoseconds;

struct BenchLoopOptions {
  double rate_hz = 250.0;
  double seconds = 12.0;  // in total per contender, split into rounds
  int rounds = 6;
  int cpu = 1;
  int priority = 80;
  int io_cpu = 0;
  int io_priority = 70;
  std::string can;  // empty: loopback HAL
  bool dds = true;
  bool cyclictest = true;
  std::string fcs_config = MIDAAS_FCS_DEFAULT_CONFIG;
  bool allow_non_rt = false;
  std::string json;
};

[[noreturn]] void fail(const std::string& message, int code = 2) {
  std::fprintf(stderr, "midaas bench loop: %s\n", message.c_str());
  throw midaas::cli::CommandFailed(code);
}

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

double us(std::int64_t ns) {
  return static_cast<double>(ns) * 1e-3;
}
double us(Nanoseconds ns) {
  return us(ns.count());
}

midaas::platform::RtConfig rt_config(const BenchLoopOptions& o, int cpu, int priority) {
  midaas::platform::RtConfig rt;
  rt.cpu = cpu;
  rt.fifo_priority = priority;
  rt.lock_memory = true;
  rt.allow_non_rt = o.allow_non_rt;
  return rt;
}

// Each refusal once, however many threads and phases hit it.
void print_refusals_once(const std::vector<std::string>& warnings) {
  static std::mutex mutex;
  static std::set<std::string> printed;
  const std::lock_guard<std::mutex> lock(mutex);
  for (const std::string& w : warnings) {
    if (printed.insert(w).second)
      std::fprintf(stderr, "warning: %s\n", w.c_str());
  }
}

// Runs body on a real-time thread and waits for it. Refusals: an error (exit 3) unless
// --allow-non-rt, then each is printed once as a warning and `real_time` turns false.
template <class Body>
void run_rt(const BenchLoopOptions& o, int cpu, int priority, bool& real_time, Body&& body) {
  auto started = midaas::platform::start_rt_thread(rt_config(o, cpu, priority), body);
  if (!started.ok()) {
    fail(started.error().message +
             "\n  (SCHED_FIFO needs root or CAP_SYS_NICE; on a development machine: "
             "--allow-non-rt, figures are then not real-time)",
         3);
  }
  if (!started->report.warnings.empty()) {
    print_refusals_once(started->report.warnings);
    real_time = false;
  }
  started->thread.join();
}

// ---- cyclictest ---------------------------------------------------------------------------

// cyclictest's 1 us histogram, summed over rounds.
struct CyclictestFigures {
  bool ran = false;
  std::string error;
  std::vector<std::uint64_t> buckets;  // buckets[i]: samples of i us
  std::uint64_t overflow = 0;          // samples beyond the histogram
  std::int64_t max_us = 0;

  std::uint64_t total() const {
    std::uint64_t n = overflow;
    for (std::uint64_t c : buckets)
      n += c;
    return n;
  }
  // ceil(q * total)-th smallest sample in us; -1 when it lies beyond the histogram.
  double percentile(double q) const {
    const std::uint64_t n = total();
    if (n == 0)
      return 0.0;
    const auto rank =
        std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * double(n) - 1e-9)));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < buckets.size(); ++i) {
      seen += buckets[i];
      if (seen >= rank)
        return static_cast<double>(i);
    }
    return -1.0;
  }
};

// 1 us buckets up to 4 periods (at least 4 ms): the tail past one period is an overrun, but its
// size still matters for p99.9.
std::int64_t cyclictest_buckets(std::int64_t period_us) {
  return std::clamp<std::int64_t>(4 * period_us, 4000, 40000);
}

void run_cyclictest(const BenchLoopOptions& o, int seconds, std::int64_t period_us,
                    CyclictestFigures& out) {
  const std::int64_t bucket_count = cyclictest_buckets(period_us);
  const std::string command = "cyclictest -m -q -t1 -p" + std::to_string(o.priority) + " -a" +
                              std::to_string(o.cpu) + " -i" + std::to_string(period_us) + " -D" +
                              std::to_string(seconds) + " -h" + std::to_string(bucket_count) +
                              " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    out.error = "popen(cyclictest) failed";
    return;
  }
  if (out.buckets.size() < static_cast<std::size_t>(bucket_count))
    out.buckets.resize(static_cast<std::size_t>(bucket_count), 0);
  std::string text;
  std::array<char, 4096> chunk{};
  while (std::fgets(chunk.data(), static_cast<int>(chunk.size()), pipe) != nullptr)
    text += chunk.data();
  const int status = pclose(pipe);
  if (status != 0) {
    out.error = "cyclictest exited with status " + std::to_string(status) +
                (text.empty() ? std::string() : ": " + text.substr(0, 300));
    if (status == 127 << 8 || text.find("not found") != std::string::npos)
      out.error = "cyclictest not found (Debian package rt-tests; tools/setup installs it)";
    return;
  }
  std::size_t pos = 0;
  bool any = false;
  while (pos < text.size()) {
    const std::size_t eol = text.find('\n', pos);
    const std::string line =
        text.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
    pos = eol == std::string::npos ? text.size() : eol + 1;
    unsigned long long bucket = 0, count = 0;
    if (line.empty())
      continue;
    if (line[0] != '#') {
      if (std::sscanf(line.c_str(), "%llu %llu", &bucket, &count) == 2 &&
          bucket < out.buckets.size()) {
        out.buckets[bucket] += count;
        any = true;
      }
    } else if (std::sscanf(line.c_str(), "# Max Latencies: %llu", &count) == 1) {
      out.max_us = std::max<std::int64_t>(out.max_us, static_cast<std::int64_t>(count));
    } else if (std::sscanf(line.c_str(), "# Histogram Overflows: %llu", &count) == 1) {
      out.overflow += count;
    }
  }
  if (!any) {
    out.error = "no histogram in cyclictest's output: " + text.substr(0, 300);
    return;
  }
  out.ran = true;
}

// ---- the flight loop with its HAL -------------------------------------------------------------

// A dense G of rank 3: three modes' K_i (4 x 1) L_i (1 x 81), throttle row included (the loop
// multiplies all rows; what synthesis would zero costs the same).
midaas::fcs::GainSet rank_three_gain(std::size_t sensors) {
  midaas::fcs::GainSet g;
  g.version = 1;
  g.inputs = midaas::fcs::kInputs;
  g.sensors = static_cast<std::uint16_t>(sensors);
  g.valid = true;
  std::mt19937 rng(2013);
  std::uniform_real_distribution<double> k(-0.02, 0.02), l(-0.05, 0.05);
  for (int mode = 0; mode < 3; ++mode) {
    std::array<double, midaas::fcs::kInputs> kk{};
    for (double& v : kk)
      v = k(rng);
    for (std::size_t j = 0; j < sensors; ++j) {
      const double lj = l(rng);
      for (std::size_t i = 0; i < midaas::fcs::kInputs; ++i)
        g.at(i, j) += kk[i] * lj;
    }
  }
  return g;
}

// The actuator bus both ways: in-process (loopback HAL) or three SocketCAN sockets on IFACE
// (flight computer, ECUs, a tap that timestamps every frame in the kernel).
struct ActuatorWiring {
  std::unique_ptr<midaas::hal::loopback::LoopbackActuatorLink> loopback;
  std::unique_ptr<midaas::hal::can::SocketCanTransport> fcs_socket, ecu_socket, tap_socket;
  std::unique_ptr<midaas::hal::can::CanActuatorBus> fcs_bus;
  std::unique_ptr<midaas::hal::can::CanEcuBus> ecu_bus;

  midaas::hal::ActuatorBus& flight() {
    return loopback ? loopback->flight_side() : static_cast<midaas::hal::ActuatorBus&>(*fcs_bus);
  }
  midaas::hal::ActuatorEcuBus& plant() {
    return loopback ? loopback->plant_side() : static_cast<midaas::hal::ActuatorEcuBus&>(*ecu_bus);
  }
  midaas::hal::can::FrameTransport* tap() { return tap_socket.get(); }
};

ActuatorWiring wire_actuators(const BenchLoopOptions& o) {
  ActuatorWiring w;
  midaas::hal::can::CanBusConfig config;
  if (o.can.empty()) {
    w.loopback = std::make_unique<midaas::hal::loopback::LoopbackActuatorLink>(config);
    return w;
  }
  config.interface = o.can;
  const auto options = midaas::hal::can::socketcan_options(config);
  auto open = [&](const char* role) {
    auto s = midaas::hal::can::SocketCanTransport::open(o.can, options);
    if (!s.ok())
      fail(std::string("--can ") + o.can + " (" + role + " socket): " + s.error().message);
    return std::move(s.value());
  };
  w.fcs_socket = open("flight computer");
  w.ecu_socket = open("actuator ECUs");
  w.tap_socket = open("tap");
  w.fcs_bus = std::make_unique<midaas::hal::can::CanActuatorBus>(*w.fcs_socket, config);
  w.ecu_bus = std::make_unique<midaas::hal::can::CanEcuBus>(*w.ecu_socket, config);
  return w;
}

// What the loop thread keeps per step (preallocated, written by index).
struct StepRecord {
  std::int64_t woke_ns = 0;
  std::int64_t publish_ns = -1;  // publication time of the sample the step used; -1: none
  std::int64_t receive_ns = -1;  // when DDS put it in the slot; -1: unknown
  std::int64_t sent_ns = 0;      // send() returned: the command frame is on the bus
};

struct LoopFigures {
  DurationHistogram lateness, compute, end_to_end, dds_delivery, slot_wait, step, bus_end_to_end;
  DurationHistogram pipeline;  // DDS delivery + step: what the software adds, without the wait
  std::uint64_t steps = 0, missed = 0, overruns = 0, audit_violations = 0;
  std::uint64_t send_failures = 0, flagged_surfaces = 0, not_midaas = 0, frames_unmatched = 0;
  std::uint64_t dds_published = 0, dds_received = 0;
};

struct SensorPorts {
  midaas::hal::SensorSink* sink = nullptr;
  midaas::hal::SensorSource* source = nullptr;
  // Carried across phases: the subscriber rejects a sequence that goes backwards.
  std::uint64_t* sequence = nullptr;
};

void run_loop_phase(const BenchLoopOptions& o, const midaas::fcs::FcsConfig& config,
                    const midaas::fcs::SensorConsistencyBasis& consistency,
                    const SensorPorts& sensor_ports, double seconds, bool& real_time,
                    LoopFigures& f) {
  using namespace midaas;
  ActuatorWiring actuators = wire_actuators(o);
  hal::loopback::LoopbackPilotLink pilot;
  auto slot = std::make_unique<fcs::GainSlot>();
  auto ring = std::make_unique<fcs::TelemetryRing>();
  platform::MonotonicClock clock;
  const Nanoseconds period{std::llround(config.loop.period_s * 1e9)};
  platform::PeriodicTimer timer(clock, period);
  platform::TickAudit audit(timer);
  fcs::LoopPorts ports{&actuators.flight(), sensor_ports.source, &pilot.source(),
                       slot.get(),          ring.get(),          &clock};
  auto loop = std::make_unique<fcs::FlightLoop>(config, ports);
  loop->use_sensor_consistency(consistency);
  slot->publish(rank_three_gain(config.loop.sensor_count));

  const auto steps = static_cast<std::size_t>(std::llround(seconds / config.loop.period_s));
  std::vector<StepRecord> records(steps + 1);
  std::vector<std::int64_t> frame_times;  // tap: kernel timestamp of each command frame
  frame_times.reserve(steps + 64);
  std::size_t done = 0;
  std::atomic<bool> stop{false};

  // Sensor units: their own clock at the loop rate x 1.001.
  std::thread publisher([&] {
    bool rt = true;
    run_rt(o, o.io_cpu, o.io_priority, rt, [&] {
      platform::MonotonicClock pclock;
      platform::PeriodicTimer ptimer(pclock, Nanoseconds{period.count() + period.count() / 1000});
      ptimer.start();
      hal::SensorSample s;
      s.count = static_cast<std::uint32_t>(config.loop.sensor_count);
      for (std::size_t i = 0; i < s.count; ++i)
        s.valid.set(i);
      while (!stop.load(std::memory_order_relaxed)) {
        const auto tick = ptimer.wait_next();
        const double t = 1e-9 * static_cast<double>(tick.woke.count());
        for (std::size_t i = 0; i < s.count; ++i)
          s.values[i] = 0.01 * std::sin(t * static_cast<double>(i + 1));
        s.sequence = ++*sensor_ports.sequence;
        s.publish_time_ns = now_ns();
        sensor_ports.sink->publish(s);
      }
    });
  });
  // Actuator ECUs: answer every command with feedback (position and rate), drain telemetry,
  // and on SocketCAN timestamp every command frame on the tap.
  std::thread ecus([&] {
    bool rt = true;
    run_rt(o, o.io_cpu, o.io_priority - 1, rt, [&] {
      hal::ActuatorCommand cmd;
      std::array<double, fcs::kSurfaces> last{};
      std::int64_t last_ns = now_ns();
      hal::can::CanFrame frame;
      auto service = [&] {
        while (actuators.plant().poll(now_ns(), cmd)) {
          const std::int64_t t = now_ns();
          const double dt = std::max(1e-4, 1e-9 * static_cast<double>(t - last_ns));
          for (std::size_t i = 0; i < fcs::kSurfaces; ++i) {
            hal::SurfaceReport r;
            r.position_rad = cmd.position_rad[i];
            r.rate_rad_s = (cmd.position_rad[i] - last[i]) / dt;
            r.status = hal::actuator_status::kEngaged;
            r.time_ns = t;
            actuators.plant().send_feedback(hal::surface_at(i), r);
            last[i] = cmd.position_rad[i];
          }
          last_ns = t;
        }
        if (actuators.tap() != nullptr) {
          while (actuators.tap()->receive(frame) == hal::can::RxStatus::kFrame) {
            if (hal::can::classify(frame) == hal::can::FrameKind::kCommand)
              frame_times.push_back(frame.timestamp_ns);
          }
        }
        ring->drain([](const fcs::TelemetryRecord&) {});
      };
      while (!stop.load(std::memory_order_relaxed)) {
        service();
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      service();
    });
  });

  // The loop. Wait for this phase's first sample so no step starts on the previous one's.
  const std::int64_t phase_start = now_ns();
  const std::int64_t give_up = phase_start + 2'000'000'000;
  hal::SensorSample probe;
  while (!(sensor_ports.source->latest(probe) && probe.publish_time_ns >= phase_start) &&
         now_ns() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  run_rt(o, o.cpu, o.priority, real_time, [&] {
    timer.start();
    loop->start(timer.origin().count());
    while (done < steps) {
      const auto tick = timer.wait_next();
      audit.observe(tick);
      loop->step(tick);
      const fcs::TelemetryRecord& r = loop->last_record();
      StepRecord& rec = records[done++];
      rec.woke_ns = tick.woke.count();
      rec.sent_ns = tick.woke.count() + r.compute_ns;
      if (r.sensor_age_ns != std::numeric_limits<std::int64_t>::max())
        rec.publish_ns = tick.woke.count() - r.sensor_age_ns;
      // DDS receive time of that sample, if the newest in the slot is still it (read twice:
      // the DDS thread may store a newer one between the two fields).
      const hal::LinkStatistics a = sensor_ports.source->stats();
      const hal::LinkStatistics b = sensor_ports.source->stats();
      if (a.last_sequence == b.last_sequence && a.last_receive_time_ns == b.last_receive_time_ns &&
          a.last_sequence == r.sensor_sequence && a.last_receive_time_ns > 0)
        rec.receive_ns = a.last_receive_time_ns;
      if (loop->gains().mode() != fcs::GainMode::kMidaas && done * period.count() > 1'100'000'000)
        ++f.not_midaas;  // after the 1 s fade-in every step should carry G
    }
  });
  stop.store(true);
  publisher.join();
  ecus.join();

  f.lateness.merge(timer.lateness());
  f.compute.merge(loop->compute_time().histogram());
  f.steps += done;
  f.missed += timer.missed_periods();
  f.overruns += timer.overruns();
  f.audit_violations += audit.violations() + (audit.agrees_with_timer() ? 0 : 1);
  f.send_failures += loop->counters().send_failures.load();
  for (std::size_t i = 0; i < fcs::kSurfaces; ++i)
    f.flagged_surfaces += loop->surface_flags(i) != 0 ? 1 : 0;
  const bool matched = frame_times.size() == done;
  if (actuators.tap() != nullptr && !matched)
    f.frames_unmatched += 1;
  for (std::size_t k = 0; k < done; ++k) {
    const StepRecord& r = records[k];
    f.step.record(Nanoseconds{r.sent_ns - r.woke_ns});
    if (r.publish_ns < 0)
      continue;
    f.end_to_end.record(Nanoseconds{r.sent_ns - r.publish_ns});
    if (r.receive_ns >= 0) {
      f.dds_delivery.record(Nanoseconds{r.receive_ns - r.publish_ns});
      f.slot_wait.record(Nanoseconds{r.woke_ns - r.receive_ns});
      f.pipeline.record(Nanoseconds{(r.receive_ns - r.publish_ns) + (r.sent_ns - r.woke_ns)});
    }
    if (actuators.tap() != nullptr && matched)
      f.bus_end_to_end.record(Nanoseconds{frame_times[k] - r.publish_ns});
  }
  f.dds_published = sensor_ports.sink->stats().published;
  f.dds_received = sensor_ports.source->stats().received;
}

// Step compute with warm caches: the same loop, HAL and G, steps run back to back on the loop
// core (each tick stamped now), sensors and ECU answers served from the same thread between
// steps. The difference to the real-time figure is what the cache loses while the loop sleeps
// and other work runs on its core.
DurationHistogram warm_compute(const BenchLoopOptions& o, const midaas::fcs::FcsConfig& config,
                               const midaas::fcs::SensorConsistencyBasis& consistency,
                               std::size_t steps, bool& real_time) {
  using namespace midaas;
  hal::loopback::LoopbackActuatorLink actuators;
  hal::loopback::LoopbackSensorLink sensors;
  auto slot = std::make_unique<fcs::GainSlot>();
  platform::MonotonicClock clock;
  fcs::LoopPorts ports{
      &actuators.flight_side(), &sensors.source(), nullptr, slot.get(), nullptr, &clock};
  auto loop = std::make_unique<fcs::FlightLoop>(config, ports);
  loop->use_sensor_consistency(consistency);
  slot->publish(rank_three_gain(config.loop.sensor_count));
  run_rt(o, o.cpu, o.priority, real_time, [&] {
    hal::SensorSample s;
    s.count = static_cast<std::uint32_t>(config.loop.sensor_count);
    for (std::size_t i = 0; i < s.count; ++i)
      s.valid.set(i);
    hal::ActuatorCommand cmd;
    loop->start(now_ns());
    for (std::size_t k = 0; k < steps; ++k) {
      s.sequence = k + 1;
      s.publish_time_ns = now_ns();
      for (std::size_t i = 0; i < s.count; ++i)
        s.values[i] = 0.01 * std::sin(1e-3 * static_cast<double>(k * (i + 1)));
      sensors.sink().publish(s);
      platform::PeriodicTimer::Tick tick;
      tick.step = k;
      tick.woke = Nanoseconds{now_ns()};
      tick.deadline = tick.woke;
      loop->step(tick);
      while (actuators.plant_side().poll(now_ns(), cmd)) {
        for (std::size_t i = 0; i < fcs::kSurfaces; ++i) {
          hal::SurfaceReport r;
          r.position_rad = cmd.position_rad[i];
          r.status = hal::actuator_status::kEngaged;
          r.time_ns = now_ns();
          actuators.plant_side().send_feedback(hal::surface_at(i), r);
        }
      }
    }
  });
  return loop->compute_time().histogram();
}

// ---- the command ----------------------------------------------------------------------------

void print_row(const char* name, std::uint64_t wakes, double p50, double p99, double p999,
               double max, std::uint64_t missed) {
  auto cell = [](double v) {
    char b[32];
    if (v < 0)
      std::snprintf(b, sizeof b, "%10s", "beyond");
    else
      std::snprintf(b, sizeof b, "%10.1f", v);
    return std::string(b);
  };
  std::printf("%-22s %8llu %s %s %s %s %9llu\n", name, static_cast<unsigned long long>(wakes),
              cell(p50).c_str(), cell(p99).c_str(), cell(p999).c_str(), cell(max).c_str(),
              static_cast<unsigned long long>(missed));
}

void print_histogram_row(const char* name, const DurationHistogram& h, std::uint64_t missed) {
  print_row(name, h.count(), us(h.percentile(0.5)), us(h.percentile(0.99)), us(h.percentile(0.999)),
            us(h.max()), missed);
}

void run(const BenchLoopOptions& o) {
  if (!(o.rate_hz >= 10.0 && o.rate_hz <= 10'000.0))
    fail("--rate " + CLI::detail::to_string(o.rate_hz) + " Hz is outside 10..10000");
  if (!(o.seconds >= 1.0 && o.seconds <= 3600.0))
    fail("--seconds must be within 1..3600");
  if (o.rounds < 1 || o.rounds > 100)
    fail("--rounds must be within 1..100");
  if (o.io_priority < 2 || o.io_priority >= o.priority)
    fail("--io-priority must be within 2..(--priority - 1): the loop must preempt the IO threads");
  auto loaded = midaas::fcs::load_fcs_config(o.fcs_config);
  if (!loaded.ok())
    fail(loaded.error().message);
  midaas::fcs::FcsConfig config = loaded.value();
  config.loop.period_s = 1.0 / o.rate_hz;
  config.loop.sensor_count = 81;
  // The loop as configured: with the sensor consistency check when the config names models.
  auto consistency = midaas::fcs::configured_sensor_consistency(config.health, 81);
  if (!consistency.ok())
    fail(consistency.error().message);
  const midaas::fcs::SensorConsistencyBasis basis =
      *consistency ? (*consistency)->basis : midaas::fcs::SensorConsistencyBasis{};
  if (*consistency)
    std::printf("%s\n", (*consistency)->summary.c_str());
  const double slice = o.seconds / o.rounds;
  const auto period_us = static_cast<std::int64_t>(std::llround(1e6 / o.rate_hz));
  const int ct_seconds = std::max(1, static_cast<int>(std::lround(slice)));

  // Sensors: DDS on a loopback-only domain of its own, or the in-process slot.
  std::unique_ptr<midaas::hal::SensorSink> dds_sink;
  std::unique_ptr<midaas::hal::SensorSource> dds_source;
  midaas::hal::loopback::LoopbackSensorLink slot_link;
  std::uint64_t sequence = 0;
  SensorPorts sensors{&slot_link.sink(), &slot_link.source(), &sequence};
  std::string sensor_path = "in-process slot (--no-dds)";
  bool real_time = true;
  if (o.dds) {
    midaas::hal::dds::DdsLinkConfig dds;
    dds.domain_id = 100 + static_cast<std::uint32_t>(getpid() % 120);
    dds.sensor_topic = "midaas_bench_sensors_" + std::to_string(getpid());
    dds.config_xml = midaas::hal::dds::loopback_config_xml();
    std::string error;
    // Opened on an IO-core real-time thread: Cyclone's threads inherit its core and priority.
    run_rt(o, o.io_cpu, o.io_priority, real_time, [&] {
      auto sink = midaas::hal::dds::open_sensor_publisher(dds);
      auto source = midaas::hal::dds::open_sensor_subscriber(dds);
      if (!sink.ok() || !source.ok()) {
        error = !sink.ok() ? sink.error().message : source.error().message;
        return;
      }
      dds_sink = std::move(sink.value());
      dds_source = std::move(source.value());
    });
    if (!error.empty())
      fail("DDS: " + error + " (--no-dds measures without it)");
    sensors = {dds_sink.get(), dds_source.get(), &sequence};
    sensor_path = "Cyclone DDS, loopback-only domain " + std::to_string(dds.domain_id);
  }

  std::printf(
      "bench loop: %g Hz (period %lld us), %d rounds of %.1f s each for bare loop, %s, "
      "flight loop; SCHED_FIFO %d on CPU %d, IO threads FIFO %d on CPU %d\n",
      o.rate_hz, static_cast<long long>(period_us), o.rounds, slice,
      o.cyclictest ? "cyclictest" : "(no cyclictest)", o.priority, o.cpu, o.io_priority, o.io_cpu);
  std::printf(
      "loop: 81 sensors x 3 surfaces + throttle, SAS + dense rank-3 MIDAAS G; sensors: "
      "%s; actuators: %s\n",
      sensor_path.c_str(),
      o.can.empty() ? "loopback HAL (real CAN codec, in-process bus)"
                    : ("SocketCAN " + o.can).c_str());
  std::fflush(stdout);

  midaas::platform::BareLoopResult bare;
  CyclictestFigures ct;
  LoopFigures loop;
  for (int round = 0; round < o.rounds; ++round) {
    run_rt(o, o.cpu, o.priority, real_time, [&] {
      midaas::platform::run_bare_loop(Nanoseconds{period_us * 1000},
                                      Nanoseconds{std::llround(slice * 1e9)}, bare);
    });
    if (o.cyclictest && ct.error.empty())
      run_cyclictest(o, ct_seconds, period_us, ct);
    run_loop_phase(o, config, basis, sensors, slice, real_time, loop);
  }

  const auto warm_steps = static_cast<std::size_t>(std::min(20000.0, 2.0 * o.seconds * o.rate_hz));
  const DurationHistogram warm = warm_compute(o, config, basis, warm_steps, real_time);

  if (!real_time)
    std::printf("NOTE: real-time set-up was refused (see warnings): figures are NOT real-time\n");
  std::printf("\nwake lateness (wake - deadline) [us]\n");
  std::printf("%-22s %8s %10s %10s %10s %10s %9s\n", "", "wakes", "p50", "p99", "p99.9", "max",
              "missed");
  print_histogram_row("bare clock_nanosleep", bare.lateness, bare.missed_periods);
  if (ct.ran) {
    print_row("cyclictest", ct.total(), ct.percentile(0.5), ct.percentile(0.99),
              ct.percentile(0.999), static_cast<double>(ct.max_us), 0);
  } else if (o.cyclictest) {
    std::printf("%-22s not run: %s\n", "cyclictest", ct.error.c_str());
  }
  print_histogram_row("flight loop", loop.lateness, loop.missed);
  if (ct.ran)
    std::printf(
        "(cyclictest: 1 us buckets up to %lld us, \"beyond\" past that; missed = periods "
        "skipped after a wake later than a period; cyclictest does not skip)\n",
        static_cast<long long>(cyclictest_buckets(period_us)));

  std::printf(
      "\nflight loop [us]                  count        p50        p99      p99.9        "
      "max\n");
  auto line = [](const char* name, const DurationHistogram& h) {
    std::printf("%-30s %9llu %10.1f %10.1f %10.1f %10.1f\n", name,
                static_cast<unsigned long long>(h.count()), us(h.percentile(0.5)),
                us(h.percentile(0.99)), us(h.percentile(0.999)), us(h.max()));
  };
  line("step compute (wake -> sent)", loop.compute);
  line("  same, warm, back to back", warm);
  line("publication -> frame on bus", loop.end_to_end);
  if (loop.dds_delivery.count() > 0) {
    line("  DDS delivery (write -> slot)", loop.dds_delivery);
    line("  wait in slot for the step", loop.slot_wait);
  }
  line("  step (wake -> frame sent)", loop.step);
  if (loop.pipeline.count() > 0)
    line("DDS delivery + step (no wait)", loop.pipeline);
  if (!o.can.empty()) {
    if (loop.frames_unmatched == 0)
      line("publication -> kernel rx stamp", loop.bus_end_to_end);
    else
      std::printf("%-30s tap saw a different number of command frames than steps ran\n",
                  "publication -> kernel rx stamp");
  }
  std::printf(
      "(publication -> frame includes the wait for the next step: the sensor clock runs "
      "at the loop rate x 1.001, so the phase sweeps the whole period)\n");
  if (o.can.empty())
    std::printf(
        "(vcan path: run in the UML guest: tools/uml-run -- build/bin/midaas bench loop "
        "--can vcan0)\n");

  const double compute_p999 = us(loop.compute.percentile(0.999));
  std::printf("\ntargets (benchmark, not test):\n");
  std::printf("  step compute p99.9 %.1f us <= 20 us: %s\n", compute_p999,
              compute_p999 <= 20.0 ? "met" : "NOT met");
  if (ct.ran) {
    const double ct_p99 = ct.percentile(0.99);
    const double loop_p99 = us(loop.lateness.percentile(0.99));
    if (ct_p99 < 0) {
      std::printf("  lateness p99 vs cyclictest: cyclictest's p99 is beyond its histogram\n");
    } else {
      const double ratio = loop_p99 / std::max(1.0, ct_p99);
      std::printf("  lateness p99 %.1f us <= 1.2 x cyclictest %.1f us: %.2fx, %s\n", loop_p99,
                  ct_p99, ratio, ratio <= 1.2 ? "met" : "NOT met");
    }
  }
  std::printf(
      "checks: %llu steps, %llu missed periods in %llu overruns, timer audit violations "
      "%llu, send failures %llu, flagged surfaces %llu, steps without G %llu; DDS %llu "
      "published, %llu received\n",
      static_cast<unsigned long long>(loop.steps), static_cast<unsigned long long>(loop.missed),
      static_cast<unsigned long long>(loop.overruns),
      static_cast<unsigned long long>(loop.audit_violations),
      static_cast<unsigned long long>(loop.send_failures),
      static_cast<unsigned long long>(loop.flagged_surfaces),
      static_cast<unsigned long long>(loop.not_midaas),
      static_cast<unsigned long long>(loop.dds_published),
      static_cast<unsigned long long>(loop.dds_received));

  if (!o.json.empty()) {
    std::ofstream js(o.json);
    auto h = [&js](const char* key, const DurationHistogram& d) {
      js << "  \"" << key << "\": {\"count\": " << d.count()
         << ", \"p50_us\": " << us(d.percentile(0.5)) << ", \"p99_us\": " << us(d.percentile(0.99))
         << ", \"p999_us\": " << us(d.percentile(0.999)) << ", \"max_us\": " << us(d.max())
         << "},\n";
    };
    js << "{\n  \"rate_hz\": " << o.rate_hz
       << ",\n  \"real_time\": " << (real_time ? "true" : "false") << ",\n";
    h("bare_lateness", bare.lateness);
    h("loop_lateness", loop.lateness);
    h("compute", loop.compute);
    h("compute_warm", warm);
    h("end_to_end", loop.end_to_end);
    h("dds_delivery", loop.dds_delivery);
    h("delivery_plus_step", loop.pipeline);
    if (ct.ran)
      js << "  \"cyclictest\": {\"count\": " << ct.total() << ", \"p50_us\": " << ct.percentile(0.5)
         << ", \"p99_us\": " << ct.percentile(0.99) << ", \"p999_us\": " << ct.percentile(0.999)
         << ", \"max_us\": " << ct.max_us << "},\n";
    js << "  \"steps\": " << loop.steps << ", \"missed\": " << loop.missed << "\n}\n";
  }
}

void setup(CLI::App& root) {
  CLI::App& bench = midaas::cli::command_group(root, "bench", "Measure timing and speed");
  auto o = std::make_shared<BenchLoopOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "loop",
      "Flight-loop lateness beside cyclictest and a bare loop, step compute time, and "
      "sensor-publication -> actuator-frame latency, in one run");
  cmd->add_option("--rate", o->rate_hz, "Loop rate in Hz")->capture_default_str();
  cmd->add_option("--seconds", o->seconds, "Measured time per contender (split into rounds)")
      ->capture_default_str();
  cmd->add_option("--rounds", o->rounds, "Alternating rounds of bare / cyclictest / loop")
      ->capture_default_str();
  cmd->add_option("--cpu", o->cpu, "Core of the loop (and of the bare loop and cyclictest)")
      ->capture_default_str();
  cmd->add_option("--priority", o->priority, "SCHED_FIFO priority of the loop")
      ->capture_default_str();
  cmd->add_option("--io-cpu", o->io_cpu, "Core of the sensor publisher, ECUs and DDS threads")
      ->capture_default_str();
  cmd->add_option("--io-priority", o->io_priority, "SCHED_FIFO priority of the IO threads")
      ->capture_default_str();
  cmd->add_option("--can", o->can,
                  "SocketCAN interface for the actuators (e.g. vcan0 in tools/uml-run); "
                  "default: the loopback HAL");
  cmd->add_flag("!--no-dds", o->dds, "Sensors through the in-process slot instead of DDS");
  cmd->add_flag("!--no-cyclictest", o->cyclictest, "Do not run cyclictest");
  cmd->add_option("--fcs-config", o->fcs_config, "Flight computer configuration")
      ->capture_default_str();
  cmd->add_flag("--allow-non-rt", o->allow_non_rt,
                "Run anyway when SCHED_FIFO / affinity / mlockall are refused (prints them)");
  cmd->add_option("--json", o->json, "Also write the figures to this JSON file");
  cmd->callback([o] { run(*o); });
}

const midaas::cli::Registration reg{&setup};

}  // namespace
