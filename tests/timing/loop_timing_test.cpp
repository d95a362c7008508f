// Timing of the real loop on 2 cores (label timing, ~50 s). At 250 Hz and at 1 kHz, on core 1
// with SCHED_FIFO 80, while core 0 runs the flight computer's real adaptation thread cycling
// (SSID of a 20 s, 81-sensor window, MIDAAS synthesis inside the envelope; adaptation_job.hpp)
// and the plant side (sensor publication, ECU answers, a bus tap), we run side by side on core 1,
// in short slices,
//   - the FlightLoop (81 sensors, SAS + a dense 3-mode-like G) over the loopback HAL (real CAN
//     codec and buses) on the platform PeriodicTimer, and
//   - a bare clock_nanosleep(TIMER_ABSTIME) loop (the floor the VM gives any program) on the same
//     grid shifted by half a period, one priority above the loop so that the loop's forced
//     overruns do not delay it: a host stall of the core hits both in the same way, where in
//     alternating slices a burst of stalls could fall mostly into one kind of slice (CI saw bare
//     p99 114 and 137 us against the loop's 279 and 283 us, where runs usually give both
//     250-640 us),
// and assert only what the code controls:
//   - no heap allocation in the loop thread;
//   - every missed period counted and followed by a clean resume (two overruns of 2.5 periods
//     are forced in every slice, one on its last step unless a host stall already skipped it,
//     besides what the host causes): TickAudit over every tick (deadline on the grid, never
//     early, step gap == 1 + missed, no catch-up step), the timer's counters equal to the
//     audit's, the loop's counters equal to what it was given;
//   - every step's command reached the plant exactly once, in order: the k-th command frame on
//     the bus decodes to the k-th step's command (telemetry) with alive counter k mod 16, and the
//     ECU accepted exactly one command per step with nothing dropped;
//   - loop lateness p50 and p99 within 1.5x + 50 us of the bare loop's beside it.
// Never an absolute latency: host stalls of several ms happen on the shared VM and hit both.
// Figures are printed and written to timing_loop_<rate>.json in the build tree.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <thread>
#include <vector>

#include "fcs/loop/flight_loop.hpp"
#include "hal/can/codec.hpp"
#include "hal/loopback/loopback_links.hpp"
#include "platform/rt/rt_thread.hpp"
#include "platform/testing/allocation_counter.hpp"
#include "platform/timing/bare_loop.hpp"
#include "platform/timing/monotonic_clock.hpp"
#include "platform/timing/periodic_timer.hpp"
#include "platform/timing/tick_audit.hpp"
#include "tests/timing/adaptation_job.hpp"

namespace midaas::fcs {
namespace {

using platform::DurationHistogram;
using platform::Nanoseconds;

constexpr int kLoopCpu = 1;
constexpr int kJobCpu = 0;
constexpr int kLoopPriority = 80;
// The plant side is real-time too (below the loop): frames must not pile up while the job and
// other builds keep core 0 busy, or the bus queues would overflow for reasons outside the loop.
constexpr int kPlantPriority = 60;
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
// A sanitizer's mlockall locks nothing and returns 0; the set-up reads VmLck back and refuses.
constexpr bool kLockMemory = false;
#else
constexpr bool kLockMemory = true;
#endif

std::int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1'000'000'000LL + ts.tv_nsec;
}

platform::RtConfig rt_config(int cpu, int priority) {
  platform::RtConfig rt;
  rt.fifo_priority = priority;
  rt.cpu = cpu;
  rt.lock_memory = kLockMemory;
  rt.allow_non_rt = true;  // a refusal is reported; the timing is then not real-time
  return rt;
}

FcsConfig timing_config(double period_s) {
  FcsConfig c;
  c.loop.period_s = period_s;
  c.loop.sensor_count = 81;
  c.sas.roll = {.stick_to_rate = 1.0, .stick_to_surface = 0.0, .kp = 0.13, .ki = 0.08};
  c.sas.pitch = {.stick_to_rate = 0.3, .stick_to_surface = 0.0, .kp = -0.32, .ki = -0.36};
  c.sas.yaw_damper_gain = -0.68;
  c.health.sensor_stale_s = 1.0;  // the plant thread may be delayed; staleness is not under test
  c.health.feedback_timeout_s = 1.0;
  return c;
}

// A dense G of rank 3 (three modes' K_i L_i), every entry non-zero: the compute cost of a 3-mode
// MIDAAS gain on 81 sensors.
GainSet three_mode_gain() {
  GainSet g;
  g.version = 1;
  g.inputs = kInputs;
  g.sensors = 81;
  g.valid = true;
  for (std::size_t mode = 0; mode < 3; ++mode) {
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      const double k = 0.05 * std::cos(static_cast<double>(3 * mode + i + 1));
      for (std::size_t j = 0; j < 81; ++j) {
        g.at(i, j) += k * 0.02 * std::sin(static_cast<double>((mode + 1) * (j + 1)));
      }
    }
  }
  return g;
}

// One command as the plant saw it on the bus, and one as the loop recorded it.
struct WireCommand {
  std::array<double, kSurfaces> position{};
  double throttle = 0.0;
  std::uint8_t counter = 0;
};
struct StepCommand {
  std::uint64_t step = 0;
  std::array<double, kSurfaces> position{};
  double throttle = 0.0;
};

struct LoopSliceResult {
  DurationHistogram lateness;
  DurationHistogram bare;            // the bare loop beside it
  std::uint64_t bare_deadlines = 0;  // it woke for or counted missed
  DurationHistogram compute;
  std::uint64_t run = 0;            // steps executed
  std::uint64_t missed_in_run = 0;  // Tick::missed_periods of executed steps
  std::uint64_t missed_total = 0, overruns = 0;
  std::uint64_t audit_violations = 0;
  bool audit_agrees = false;
  std::uint64_t allocations = 0;
  bool forced_mid = false, forced_last = false;      // the two forced overruns happened
  std::uint64_t first_missed = 0, final_missed = 0;  // skips before the first / by the last tick
  std::uint64_t loop_steps = 0, loop_missed = 0, loop_last_step = 0;
  std::uint64_t first_run_step = 0, last_run_step = 0;
  std::uint64_t send_failures = 0, telemetry_dropped = 0;
  std::uint64_t ecu_accepted = 0, ecu_dropped = 0, tap_overflow = 0;
  // Per-command comparison.
  std::uint64_t wire_commands = 0, recorded_commands = 0;
  std::uint64_t order_mismatches = 0, content_mismatches = 0, counter_mismatches = 0;
  bool rt_ok = false;
};

void compare_commands(const std::vector<std::uint64_t>& run_steps,
                      const std::vector<StepCommand>& recorded,
                      const std::vector<WireCommand>& wire, LoopSliceResult& out) {
  out.wire_commands = wire.size();
  out.recorded_commands = recorded.size();
  const std::size_t n = std::min(wire.size(), recorded.size());
  for (std::size_t k = 0; k < recorded.size(); ++k) {
    if (k >= run_steps.size() || recorded[k].step != run_steps[k]) {
      ++out.order_mismatches;  // telemetry lost, duplicated or reordered a step
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const WireCommand& w = wire[k];
    const StepCommand& c = recorded[k];
    bool same = hal::can::quantize_throttle(c.throttle) == w.throttle;
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      same = same && hal::can::quantize_command_position(c.position[i]) == w.position[i];
    }
    if (!same) {
      ++out.content_mismatches;
    }
    if (w.counter != ((wire[0].counter + k) & 0x0F)) {
      ++out.counter_mismatches;  // a frame lost or repeated on the wire
    }
  }
}

// The loop with its HAL for one slice: a plant thread on core 0 publishes sensor samples,
// answers every command, drains telemetry and taps the bus; the loop thread and the bare loop
// run on core 1.
LoopSliceResult loop_slice(double period_s, std::int64_t slice_ns) {
  LoopSliceResult out;
  const FcsConfig cfg = timing_config(period_s);
  hal::loopback::LoopbackActuatorLink actuators;
  hal::loopback::LoopbackSensorLink sensors;
  hal::loopback::LoopbackPilotLink pilot;
  auto slot = std::make_unique<GainSlot>();
  auto ring = std::make_unique<TelemetryRing>();
  platform::MonotonicClock clock;
  const auto period = Nanoseconds(static_cast<std::int64_t>(std::llround(period_s * 1e9)));
  platform::PeriodicTimer timer(clock, period);
  platform::TickAudit audit(timer);
  LoopPorts ports{
      &actuators.flight_side(), &sensors.source(), &pilot.source(), slot.get(), ring.get(), &clock};
  auto loop = std::make_unique<FlightLoop>(cfg, ports);
  slot->publish(three_mode_gain());

  const auto capacity = static_cast<std::size_t>(slice_ns / period.count()) + 16;
  std::vector<std::uint64_t> run_steps(capacity);  // written by the loop thread, sized here
  std::vector<StepCommand> recorded;
  std::vector<WireCommand> wire;
  recorded.reserve(capacity);
  wire.reserve(capacity);

  std::atomic<bool> loop_done{false};
  std::atomic<bool> plant_ready{false};
  auto plant_body = [&] {
    hal::SensorSample s;
    s.count = 81;
    for (std::size_t i = 0; i < 81; ++i) {
      s.valid.set(i);
    }
    hal::ActuatorCommand cmd;
    hal::can::CanFrame frame;
    auto drain_all = [&] {
      while (actuators.plant_side().poll(now_ns(), cmd)) {
        out.ecu_accepted = cmd.step;  // the ECU's count of accepted commands
        for (std::size_t i = 0; i < kSurfaces; ++i) {
          hal::SurfaceReport r;
          r.position_rad = cmd.position_rad[i];
          r.status = hal::actuator_status::kEngaged;
          r.time_ns = now_ns();
          actuators.plant_side().send_feedback(hal::surface_at(i), r);
        }
      }
      // Every frame on the bus, in order: the command frames are the per-command record.
      while (actuators.tap().receive(frame) == hal::can::RxStatus::kFrame) {
        hal::can::CommandPayload p;
        if (hal::can::classify(frame) == hal::can::FrameKind::kCommand &&
            hal::can::decode_command(frame, p) == hal::can::DecodeError::kNone) {
          wire.push_back({p.position_rad, p.throttle, p.counter});
        }
      }
      ring->drain([&](const TelemetryRecord& r) {
        StepCommand c;
        c.step = r.step;
        for (std::size_t i = 0; i < kSurfaces; ++i) {
          c.position[i] = r.command[i];
        }
        c.throttle = r.command[kThrottle];
        recorded.push_back(c);
      });
    };
    plant_ready.store(true);
    while (!loop_done.load(std::memory_order_acquire)) {
      s.sequence += 1;
      s.publish_time_ns = now_ns();
      for (std::size_t i = 0; i < 81; ++i) {
        s.values[i] = 0.01 * std::sin(1e-9 * static_cast<double>(s.publish_time_ns) * (i + 1));
      }
      sensors.sink().publish(s);
      drain_all();
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    drain_all();  // the loop has stopped: everything it sent is on the bus now
  };
  auto plant = platform::start_rt_thread(rt_config(kJobCpu, kPlantPriority), plant_body);
  if (!plant.ok()) {
    ADD_FAILURE() << "plant thread: " << plant.error().message;
    return out;
  }
  while (!plant_ready.load()) {
    std::this_thread::yield();
  }

  // Both grids start a few periods after both threads are up: each waits for the origin after
  // its real-time set-up, so that neither records its start-up as lateness.
  std::atomic<int> ready{0};
  std::atomic<std::int64_t> origin_ns{0};
  const auto wait_for_origin = [&] {
    ready.fetch_add(1);
    origin_ns.wait(0);
    return Nanoseconds(origin_ns.load());
  };
  platform::BareLoopResult bare;
  auto bare_thread = platform::start_rt_thread(rt_config(kLoopCpu, kLoopPriority + 1), [&] {
    const Nanoseconds origin = wait_for_origin();
    platform::run_bare_loop(origin + period / 2, period, origin + Nanoseconds(slice_ns), bare);
  });
  auto t = platform::start_rt_thread(rt_config(kLoopCpu, kLoopPriority), [&] {
    const Nanoseconds origin = wait_for_origin();
    const Nanoseconds end = origin + Nanoseconds(slice_ns);
    timer.start(origin);
    loop->start(origin.count());
    platform::ScopedAllocationCheck check;
    while (true) {
      const auto tick = timer.wait_next();
      audit.observe(tick);  // every tick, also the one that ends the slice
      if (tick.deadline >= end || out.run == run_steps.size()) {
        out.final_missed = tick.missed_periods;
        break;
      }
      loop->step(tick);
      run_steps[out.run] = tick.step;
      if (out.run == 0) {
        out.first_run_step = tick.step;
        out.first_missed = tick.missed_periods;
      } else {
        out.missed_in_run += tick.missed_periods;
      }
      out.last_run_step = tick.step;
      ++out.run;
      // Forced overruns, so the skip-and-resume path runs in every slice whatever the host
      // does: step 50 and the slice's last step take 2.5 periods (the latter is the boundary
      // of issue 5: its skip is counted by the tick that ends the slice).
      const bool last = tick.deadline + period >= end;
      if (out.run == 50 || last) {
        const std::int64_t until = tick.woke.count() + 5 * period.count() / 2;
        while (now_ns() < until) {
        }
        (last ? out.forced_last : out.forced_mid) = true;
      }
    }
    out.allocations = check.allocations();
  });
  const int started = (bare_thread.ok() ? 1 : 0) + (t.ok() ? 1 : 0);
  while (ready.load() < started) {
    std::this_thread::yield();
  }
  origin_ns.store(clock.now().count() + 4 * period.count());
  origin_ns.notify_all();
  for (auto* thread : {&bare_thread, &t}) {
    if (thread->ok()) {
      thread->value().thread.join();
    } else {
      ADD_FAILURE() << "loop or bare-loop thread: " << thread->error().message;
    }
  }
  out.rt_ok = t.ok() && t->report.fifo_applied && t->report.affinity_applied && bare_thread.ok() &&
              bare_thread->report.fifo_applied && bare_thread->report.affinity_applied;
  out.bare = bare.lateness;
  out.bare_deadlines = bare.wakes + bare.missed_periods;
  loop_done.store(true, std::memory_order_release);
  plant->thread.join();

  run_steps.resize(out.run);
  out.lateness = timer.lateness();
  out.compute = loop->compute_time().histogram();
  out.missed_total = timer.missed_periods();
  out.overruns = timer.overruns();
  out.audit_violations = audit.violations();
  out.audit_agrees = audit.agrees_with_timer();
  out.loop_steps = loop->counters().steps.load();
  out.loop_missed = loop->counters().missed_periods.load();
  out.loop_last_step = loop->counters().last_step.load();
  out.send_failures = loop->counters().send_failures.load();
  out.telemetry_dropped = loop->counters().telemetry_dropped.load();
  out.ecu_dropped = actuators.plant_side().stats().dropped();
  out.tap_overflow = actuators.tap().receive_overflows();
  compare_commands(run_steps, recorded, wire, out);
  return out;
}

double us(Nanoseconds ns) {
  return static_cast<double>(ns.count()) * 1e-3;
}

struct RateFigures {
  DurationHistogram bare, loop, compute;
  std::uint64_t steps = 0, missed = 0, overruns = 0;
};

void check_slice(const LoopSliceResult& r, std::int64_t period_ns, std::int64_t slice_ns,
                 int slice) {
  SCOPED_TRACE("slice " + std::to_string(slice));
  // The bare loop ran the whole slice: its deadlines origin + period / 2 + k period < end.
  EXPECT_EQ(r.bare_deadlines,
            static_cast<std::uint64_t>((slice_ns - period_ns / 2 + period_ns - 1) / period_ns));
  EXPECT_EQ(r.allocations, 0u) << "the loop thread allocated";
  // The forced overruns (2.5 periods each: at least 2 periods missed) were counted, the last one
  // by the tick that ended the slice. A host stall can skip the slice's last step before it
  // runs (the next tick is already past the end): then that tick counts the host's skip.
  EXPECT_TRUE(r.forced_mid);
  EXPECT_GE(r.overruns, 2u);
  EXPECT_GE(r.missed_in_run, 2u);
  EXPECT_GE(r.final_missed, r.forced_last ? 2u : 1u) << (r.forced_last ? "forced" : "host skip");
  // Timer: every tick on the grid, never early, gaps == 1 + counted misses, no catch-up step;
  // its counters tell the same story as the ticks it handed out.
  EXPECT_EQ(r.audit_violations, 0u);
  EXPECT_TRUE(r.audit_agrees);
  // Loop counters: the steps it ran, the misses among them, the last step.
  EXPECT_EQ(r.loop_steps, r.run);
  EXPECT_EQ(r.loop_last_step, r.last_run_step);
  EXPECT_EQ(r.loop_missed, r.first_missed + r.missed_in_run);
  // Run steps span exactly the steps run plus the periods counted missed between them; the
  // periods skipped before the first and by the tick that ended the slice complete the timer's.
  EXPECT_EQ(r.last_run_step - r.first_run_step + 1, r.run + r.missed_in_run);
  EXPECT_EQ(r.missed_total, r.first_missed + r.missed_in_run + r.final_missed);
  // Plant: every step's command arrived exactly once, in order, nothing dropped anywhere.
  EXPECT_EQ(r.send_failures, 0u);
  EXPECT_EQ(r.telemetry_dropped, 0u);
  EXPECT_EQ(r.tap_overflow, 0u);
  EXPECT_EQ(r.recorded_commands, r.run);
  EXPECT_EQ(r.wire_commands, r.run) << "command frames on the bus != steps run";
  EXPECT_EQ(r.ecu_accepted, r.run) << "commands the ECU accepted != steps run";
  EXPECT_EQ(r.ecu_dropped, 0u);
  EXPECT_EQ(r.order_mismatches, 0u);
  EXPECT_EQ(r.content_mismatches, 0u) << "a frame did not carry its step's command";
  EXPECT_EQ(r.counter_mismatches, 0u);
}

void run_rate(double rate_hz, int slices, std::int64_t slice_ns, const char* name) {
  test::AdaptationJob job(kJobCpu);
  const double period_s = 1.0 / rate_hz;
  RateFigures f;
  bool rt_ok = true;
  for (int i = 0; i < slices; ++i) {
    const LoopSliceResult r = loop_slice(period_s, slice_ns);
    rt_ok = rt_ok && r.rt_ok;
    check_slice(r, std::llround(period_s * 1e9), slice_ns, i);
    f.bare.merge(r.bare);
    f.loop.merge(r.lateness);
    f.compute.merge(r.compute);
    f.steps += r.run;
    f.missed += r.missed_total;
    f.overruns += r.overruns;
  }
  if (!rt_ok) {
    // Root on two cores gets both: a refusal there is a broken set-up, not a host to tolerate.
    if (geteuid() == 0 && std::thread::hardware_concurrency() >= 2)
      ADD_FAILURE() << "SCHED_FIFO / affinity refused to root on a machine with two cores";
    std::printf("note: SCHED_FIFO / affinity refused: timing figures are not real-time\n");
  }
  std::printf(
      "%s: bare lateness p50 %.1f p99 %.1f p99.9 %.1f max %.1f us | loop lateness p50 %.1f p99 "
      "%.1f p99.9 %.1f max %.1f us | compute p50 %.1f p99 %.1f p99.9 %.1f max %.1f us | %llu "
      "steps, %llu missed periods in %llu overruns | adaptation thread: %llu cycles (%llu "
      "adopted, %llu refused, %llu failed)\n",
      name, us(f.bare.percentile(0.5)), us(f.bare.percentile(0.99)), us(f.bare.percentile(0.999)),
      us(f.bare.max()), us(f.loop.percentile(0.5)), us(f.loop.percentile(0.99)),
      us(f.loop.percentile(0.999)), us(f.loop.max()), us(f.compute.percentile(0.5)),
      us(f.compute.percentile(0.99)), us(f.compute.percentile(0.999)), us(f.compute.max()),
      static_cast<unsigned long long>(f.steps), static_cast<unsigned long long>(f.missed),
      static_cast<unsigned long long>(f.overruns),
      static_cast<unsigned long long>(job.counts().cycles),
      static_cast<unsigned long long>(job.counts().adopted),
      static_cast<unsigned long long>(job.counts().refused),
      static_cast<unsigned long long>(job.counts().failed));
  std::ofstream(std::string(MIDAAS_BINARY_DIR) + "/timing_loop_" + name + ".json")
      << "{\"bare_p50_us\": " << us(f.bare.percentile(0.5))
      << ", \"bare_p99_us\": " << us(f.bare.percentile(0.99))
      << ", \"bare_p999_us\": " << us(f.bare.percentile(0.999))
      << ", \"bare_max_us\": " << us(f.bare.max())
      << ", \"loop_p50_us\": " << us(f.loop.percentile(0.5))
      << ", \"loop_p99_us\": " << us(f.loop.percentile(0.99))
      << ", \"loop_p999_us\": " << us(f.loop.percentile(0.999))
      << ", \"loop_max_us\": " << us(f.loop.max())
      << ", \"compute_p50_us\": " << us(f.compute.percentile(0.5))
      << ", \"compute_p999_us\": " << us(f.compute.percentile(0.999)) << ", \"steps\": " << f.steps
      << ", \"missed\": " << f.missed << ", \"overruns\": " << f.overruns << "}\n";
  // The load was real: the adaptation thread completed cycles while the loop ran.
  EXPECT_TRUE(job.started());
  EXPECT_GE(job.counts().cycles, 1u);
  // The loop adds no jitter of its own beyond the floor measured in the same run.
  EXPECT_LE(us(f.loop.percentile(0.5)), 1.5 * us(f.bare.percentile(0.5)) + 50.0);
  EXPECT_LE(us(f.loop.percentile(0.99)), 1.5 * us(f.bare.percentile(0.99)) + 50.0);
}

// 40 slices of 0.5 s per rate: 20 s, 5000 wakes of each loop at 250 Hz.
TEST(LoopTiming, At250HzBesideBareLoopUnderLoad) {
  run_rate(250.0, 40, 500'000'000, "250hz");
}

TEST(LoopTiming, At1kHzBesideBareLoopUnderLoad) {
  run_rate(1000.0, 40, 500'000'000, "1khz");
}

}  // namespace
}  // namespace midaas::fcs
