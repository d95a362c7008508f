// midaas-fcs: the flight computer process. The composition root: the only place that names
// concrete transports (SocketCAN actuators, Cyclone DDS sensors and pilot) and reads the gain
// file (.mat via adapt/lti). The loop runs on its own SCHED_FIFO thread pinned to its core with
// memory locked, taken first: without them it refuses to fly (unless --allow-non-rt or
// loop.allow_non_rt); telemetry is written by a normal thread draining the SPSC ring.
//
//   midaas-fcs [--config fcs.json] [--gains G.mat] [--can vcan0] [--dds-domain 0]
//              [--dds-loopback] [--duration S] [--telemetry run.csv] [--summary out.json]
//              [--allow-non-rt] [--lockstep] [--adapt adaptation.json [--adapt-log run.jsonl]
//              [--adapt-cpu N]]
// With --adapt the adaptation thread flies along and publishes its status on DDS
// (topic midaas_adaptation_status; `midaas status` prints it); SIGUSR1 asks it for a new
// identification (an operator request).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "fcs/app/adaptation_link.hpp"
#include "fcs/app/gain_file.hpp"
#include "fcs/app/lockstep_pilot_wait.hpp"
#include "fcs/app/loop_thread.hpp"
#include "fcs/app/sensor_consistency_setup.hpp"
#include "fcs/app/service_heartbeat.hpp"
#include "fcs/app/telemetry_writer.hpp"
#include "fcs/app/timed_requests.hpp"
#include "fcs/config/fcs_config.hpp"
#include "fcs/loop/flight_loop.hpp"
#include "hal/can/can_actuator_bus.hpp"
#include "hal/can/socketcan_transport.hpp"
#include "hal/dds/dds_link.hpp"
#include "platform/service/service_notifier.hpp"
#include "platform/timing/monotonic_clock.hpp"
#include "platform/timing/periodic_timer.hpp"
#include "platform/timing/stepped_clock.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop.store(true);
}

// SIGUSR1: an operator request for a new identification (the thread's request is one atomic).
std::atomic<midaas::adaptation::AdaptationThread*> g_adaptation{nullptr};
void on_request(int) {
  if (auto* thread = g_adaptation.load())
    thread->request_cycle();
}

int fail(const std::string& message) {
  std::fprintf(stderr, "midaas-fcs: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fcs = midaas::fcs;
  namespace platform = midaas::platform;
  CLI::App app{"midaas-fcs: the MIDAAS flight computer (inner loop over SocketCAN + DDS)"};
  std::string config_path = MIDAAS_FCS_DEFAULT_CONFIG;
  std::string gains_path;
  std::string can_iface;
  int dds_domain = -1;
  bool dds_loopback = false;
  double duration = 0.0;
  std::string telemetry_path;
  std::string summary_path;
  bool allow_non_rt = false;
  bool lockstep = false;
  bool sas_only = false;
  std::string adapt_path, adapt_log;
  int adapt_cpu = -2;  // -2: the other core of a two-core target (0 when the loop has 1)
  app.add_option("--config", config_path, "flight computer config (fcs.json)");
  app.add_option("--gains", gains_path, "MIDAAS gain file G.mat (overrides gains.gain_file)");
  app.add_option("--can", can_iface, "SocketCAN interface (overrides transport.can_interface)");
  app.add_option("--dds-domain", dds_domain, "DDS domain (overrides transport.dds_domain)");
  app.add_flag("--dds-loopback", dds_loopback, "restrict DDS to the loopback interface");
  app.add_option("--duration", duration, "seconds to fly, 0 = until SIGINT/SIGTERM");
  app.add_option("--telemetry", telemetry_path, "telemetry CSV written at exit");
  app.add_option("--summary", summary_path, "summary JSON written at exit");
  app.add_flag("--allow-non-rt", allow_non_rt,
               "fly when SCHED_FIFO/affinity/mlock is refused (dev; also loop.allow_non_rt)");
  int cpu_override = -2;
  app.add_option("--cpu", cpu_override, "core of the loop thread (overrides loop.cpu; -1: no pin)");
  app.add_flag("--lockstep", lockstep,
               "step on each new sensor sample (stepped clock) instead of the real-time timer");
  app.add_flag("--sas-only", sas_only, "start with the MIDAAS gains faded out");
  app.add_option("--adapt", adapt_path,
                 "adaptation config: run the adaptation thread (identify, design, swap in flight)");
  app.add_option("--adapt-log", adapt_log, "adaptation run log (JSON lines)");
  app.add_option("--adapt-cpu", adapt_cpu,
                 "core of the adaptation thread (-1: no pin; default: the loop's other core)");
  std::vector<double> adapt_requests_s;
  app.add_option("--adapt-request-at", adapt_requests_s,
                 "with --lockstep: an operator request for a new identification at flight time T "
                 "s, as SIGUSR1 asks for one (repeatable)");
  CLI11_PARSE(app, argc, argv);
  if (!adapt_requests_s.empty() && (!lockstep || adapt_path.empty()))
    return fail("--adapt-request-at needs --lockstep and --adapt (in real time, send SIGUSR1)");

  auto cfg = fcs::load_fcs_config(config_path);
  if (!cfg.ok())
    return fail(cfg.error().message);
  fcs::FcsConfig& c = cfg.value();
  if (!gains_path.empty())
    c.gains.gain_file = gains_path;
  if (cpu_override >= -1)
    c.loop.cpu = cpu_override;
  if (!can_iface.empty())
    c.transport.can_interface = can_iface;
  if (dds_domain >= 0)
    c.transport.dds_domain = dds_domain;
  if (!telemetry_path.empty())
    c.transport.telemetry_file = telemetry_path;
  const std::size_t p = c.loop.sensor_count;

  platform::RtConfig rt;
  rt.fifo_priority = c.loop.priority;
  if (c.loop.cpu >= 0)
    rt.cpu = c.loop.cpu;
  rt.allow_non_rt = allow_non_rt || c.loop.allow_non_rt;
  auto loop_thread = fcs::LoopThread::start(rt);
  if (!loop_thread.ok()) {
    const std::string pin =
        c.loop.cpu >= 0 ? "CPU " + std::to_string(c.loop.cpu) + " from loop.cpu" : "no CPU pin";
    return fail("refusing to fly without its real-time settings (SCHED_FIFO " +
                std::to_string(c.loop.priority) + " from loop.priority, " + pin +
                ", mlockall): " + loop_thread.error().message +
                "; to fly without them (development only) pass --allow-non-rt or set "
                "loop.allow_non_rt in " +
                config_path);
  }
  for (const auto& w : loop_thread->report().warnings) {
    std::fprintf(stderr, "midaas-fcs: warning: %s\n", w.c_str());
  }
  auto notifier = platform::ServiceNotifier::from_environment();
  if (!notifier.ok())
    return fail(notifier.error().message);
  auto watchdog = platform::watchdog_interval_from_environment();
  if (!watchdog.ok())
    return fail(watchdog.error().message);

  // Everything is opened and sized here, before the loop starts.
  auto slot = std::make_unique<fcs::GainSlot>();
  if (!c.gains.gain_file.empty()) {
    auto g = fcs::read_gain_file(c.gains.gain_file, p, 1);
    if (!g.ok())
      return fail(g.error().message);
    slot->publish(g->set);
  }
  auto consistency = fcs::configured_sensor_consistency(c.health, p);
  if (!consistency.ok())
    return fail(consistency.error().message);
  if (*consistency)
    std::fprintf(stderr, "midaas-fcs: %s\n", (*consistency)->summary.c_str());
  midaas::hal::can::CanBusConfig can_cfg;
  can_cfg.interface = c.transport.can_interface;
  can_cfg.node_timeout_ns = static_cast<std::int64_t>(c.health.feedback_timeout_s * 1e9);
  auto transport = midaas::hal::can::SocketCanTransport::open(
      can_cfg.interface, midaas::hal::can::socketcan_options(can_cfg));
  if (!transport.ok())
    return fail(transport.error().message);
  midaas::hal::can::CanActuatorBus actuators(*transport.value(), can_cfg);
  midaas::hal::dds::DdsLinkConfig dds_cfg;
  dds_cfg.domain_id = static_cast<std::uint32_t>(c.transport.dds_domain);
  if (dds_loopback)
    dds_cfg.config_xml = midaas::hal::dds::loopback_config_xml();
  auto sensors = midaas::hal::dds::open_sensor_subscriber(dds_cfg);
  if (!sensors.ok())
    return fail(sensors.error().message);
  auto pilot = midaas::hal::dds::open_pilot_subscriber(dds_cfg);
  if (!pilot.ok())
    return fail(pilot.error().message);

  auto ring = std::make_unique<fcs::TelemetryRing>();
  fcs::TelemetryWriter writer;
  if (!c.transport.telemetry_file.empty()) {
    if (auto s = writer.open(c.transport.telemetry_file, p); !s.ok())
      return fail(s.error().message);
  }
  // The adaptation thread: fed by the telemetry drain, publishing into the gain slot.
  std::unique_ptr<midaas::hal::AdaptationStatusSink>
      station;  // outlives the link that publishes to it
  std::unique_ptr<fcs::AdaptationLink> adaptation;
  if (!adapt_path.empty()) {
    auto status = midaas::hal::dds::open_status_publisher(dds_cfg);
    if (!status.ok())
      return fail(status.error().message);
    station = std::move(status).value();
    fcs::AdaptationLink::Options o;
    o.station = station.get();
    o.config = adapt_path;
    o.log = adapt_log;
    o.cpu = adapt_cpu != -2 ? adapt_cpu : (c.loop.cpu == 0 ? 1 : (c.loop.cpu > 0 ? 0 : -1));
    // Lockstep: a cycle's outcome one second of flight time after its trigger (repeatable).
    if (lockstep)
      o.publish_after_samples = static_cast<std::uint64_t>(1.0 / c.loop.period_s + 0.5);
    auto a = fcs::AdaptationLink::create(o, c, p, *slot);
    if (!a.ok())
      return fail(a.error().message);
    adaptation = std::move(a).value();
    writer.forward_to(adaptation.get());
    if (auto s = adaptation->thread().start(); !s.ok())
      return fail(s.error().message);
  }
  platform::MonotonicClock mono;
  platform::SteppedClock stepped;
  platform::Clock& clock = lockstep ? static_cast<platform::Clock&>(stepped) : mono;
  const auto period = platform::Nanoseconds(static_cast<std::int64_t>(c.loop.period_s * 1e9));
  platform::PeriodicTimer timer(clock, period);
  fcs::LoopPorts ports;
  ports.actuators = &actuators;
  ports.sensors = sensors.value().get();
  ports.pilot = pilot.value().get();
  ports.gains = slot.get();
  ports.telemetry = ring.get();
  ports.clock = &clock;
  if (adaptation)
    ports.excitation = &adaptation->excitation();
  auto loop = std::make_unique<fcs::FlightLoop>(c, ports);
  if (*consistency)
    loop->use_sensor_consistency((*consistency)->basis);
  loop->request_sas_only(sas_only);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (adaptation) {
    g_adaptation.store(&adaptation->thread());
    std::signal(SIGUSR1, on_request);
  }
  writer.start(*ring);
  const std::uint64_t max_steps =
      duration > 0 ? static_cast<std::uint64_t>(duration / c.loop.period_s + 0.5) : 0;

  std::uint64_t pilot_late = 0;  // lockstep steps flown without their frame's stick
  auto body = [&] {
    if (!lockstep) {
      timer.start();
      loop->start(timer.origin().count());
      loop->run(timer, g_stop, max_steps);
      return;
    }
    // Lockstep: one step per new sensor sample, on the sample's own time stamp (the plant
    // node's stepped time), so two runs see the same inputs in the same order. The wait is a
    // short sleep: this mode is for repeatable batch runs, not for real-time timing.
    midaas::hal::SensorSample s;
    fcs::TimedRequests requests(adapt_requests_s);  // only with --adapt (checked above)
    std::uint64_t last_seq = 0;
    int backoff_us = 200;
    bool started = false;
    std::uint64_t done = 0;
    fcs::LockstepPilotWait pilot_of_frame(*pilot.value());
    const auto idle_limit = std::chrono::seconds(5);
    auto last_progress = std::chrono::steady_clock::now();
    while (!g_stop.load() && (max_steps == 0 || done < max_steps)) {
      if (!sensors.value()->latest(s) || s.sequence == last_seq) {
        // Back off from 0.2 ms to 2 ms: in the UML guest every sleep is a syscall pair costing
        // ~0.4 ms of its only CPU, which the plant needs to compute the next frame.
        std::this_thread::sleep_for(std::chrono::microseconds(backoff_us));
        backoff_us = std::min(2 * backoff_us, 2000);
        if (std::chrono::steady_clock::now() - last_progress > idle_limit)
          break;
        continue;
      }
      last_seq = s.sequence;
      backoff_us = 200;
      last_progress = std::chrono::steady_clock::now();
      if (!pilot_of_frame.arrived(s.sequence) && pilot_of_frame.missed() == 1) {
        std::fprintf(stderr, "midaas-fcs: lockstep frame %llu flew without its stick\n",
                     static_cast<unsigned long long>(s.sequence));
      }
      if (!started) {
        stepped.set(platform::Nanoseconds(s.publish_time_ns));
        timer.start(platform::Nanoseconds(s.publish_time_ns));
        loop->start(s.publish_time_ns);
        started = true;
      }
      stepped.set(platform::Nanoseconds(s.publish_time_ns));
      if (requests.due(static_cast<double>(s.publish_time_ns) * 1e-9))
        adaptation->thread().request_cycle();
      loop->step(timer.wait_next());
      ++done;
    }
    pilot_late = pilot_of_frame.missed();
  };
  {
    // Off the loop thread: systemd hears READY=1 after the first step and WATCHDOG=1 while the
    // loop keeps stepping.
    fcs::ServiceHeartbeat heartbeat(notifier.value(), loop->counters().steps, *watchdog);
    loop_thread->fly(body);
  }
  writer.stop();
  if (adaptation) {
    g_adaptation.store(nullptr);
    adaptation->thread().stop();
    std::printf("adaptation: %s\n",
                midaas::adaptation::describe(adaptation->thread().counts()).c_str());
  }

  const fcs::LoopCounters& n = loop->counters();
  const auto& late = timer.lateness();
  const auto& comp = loop->compute_time().histogram();
  const auto& bs = actuators.stats();
  std::printf("midaas-fcs: %llu steps, %llu missed periods (%llu overruns), send failures %llu\n",
              static_cast<unsigned long long>(n.steps.load()),
              static_cast<unsigned long long>(n.missed_periods.load()),
              static_cast<unsigned long long>(timer.overruns()),
              static_cast<unsigned long long>(n.send_failures.load()));
  std::printf("lateness p50 %.1f p99 %.1f max %.1f us; compute p50 %.1f p99.9 %.1f us\n",
              late.percentile(0.5).count() * 1e-3, late.percentile(0.99).count() * 1e-3,
              late.max().count() * 1e-3, comp.percentile(0.5).count() * 1e-3,
              comp.percentile(0.999).count() * 1e-3);
  std::printf("bus %s: tx %llu, rx %llu, error frames %llu, bus-off events %llu, dropped %llu\n",
              std::string(midaas::hal::bus_state_name(bs.state)).c_str(),
              static_cast<unsigned long long>(bs.tx_frames),
              static_cast<unsigned long long>(bs.rx_frames),
              static_cast<unsigned long long>(bs.rx_error_frames),
              static_cast<unsigned long long>(bs.bus_off_events),
              static_cast<unsigned long long>(bs.dropped()));
  nlohmann::json surfaces = nlohmann::json::array();
  for (std::size_t i = 0; i < fcs::kSurfaces; ++i) {
    const std::uint64_t first = n.first_flag_step[i].load();
    const bool flagged = first != std::numeric_limits<std::uint64_t>::max();
    if (flagged) {
      std::printf("surface %zu flagged first at step %llu (t = %.3f s), flags now 0x%02x\n", i,
                  static_cast<unsigned long long>(first), first * c.loop.period_s,
                  loop->surface_flags(i));
    }
    surfaces.push_back({{"flagged", flagged},
                        {"first_flag_time_s", flagged ? first * c.loop.period_s : -1.0},
                        {"flags", loop->surface_flags(i)}});
  }
  if (!summary_path.empty()) {
    nlohmann::json j;
    j["steps"] = n.steps.load();
    j["missed_periods"] = n.missed_periods.load();
    j["send_failures"] = n.send_failures.load();
    j["telemetry_dropped"] = n.telemetry_dropped.load();
    j["lateness_us"] = {{"p50", late.percentile(0.5).count() * 1e-3},
                        {"p99", late.percentile(0.99).count() * 1e-3},
                        {"max", late.max().count() * 1e-3}};
    j["compute_us"] = {{"p50", comp.percentile(0.5).count() * 1e-3},
                       {"p999", comp.percentile(0.999).count() * 1e-3}};
    j["bus"] = {{"state", std::string(midaas::hal::bus_state_name(bs.state))},
                {"error_frames", bs.rx_error_frames},
                {"bus_off_events", bs.bus_off_events},
                {"restarts", bs.restarts},
                {"tx_suppressed", bs.tx_suppressed},
                {"rx_frames", bs.rx_frames},
                {"dropped", bs.dropped()}};
    j["surfaces"] = surfaces;
    j["gain_version"] = n.gain_version.load();
    if (lockstep)
      j["lockstep_pilot_late"] = pilot_late;
    std::ofstream(summary_path) << j.dump(2) << "\n";
  }
  return 0;
}
