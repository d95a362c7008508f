// midaas-plant: the aircraft process. Plays the three actuator ECUs on CAN and the sensor units
// (and the scripted pilot stick) on DDS around the plant_sim simulator.
//
//   midaas-plant [--scenario FILE] [--config full-stores] [--condition C] [--can vcan0]
//                [--dds-domain 0] [--dds-loopback] [--mode realtime|lockstep] [--duration S]
//                [--freeze SURFACE:T] [--unplug SURFACE:T] [--sensor-nan CHANNEL:T]
//                [--stores-change CONFIGURATION:T] [--summary out.json]
//                [--throttle-trim 0.5] [--roll-rate-per-stick 1] [--pitch-rate-per-stick 0.3]
//
// realtime: CLOCK_MONOTONIC frames at the scenario rate; each frame applies the newest command,
// steps, publishes. lockstep: publish frame k, wait for the flight computer's command for it,
// step: the run is repeatable bit for bit.
#include <CLI/CLI.hpp>

#include <algorithm>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include <poll.h>

#include "hal/can/can_ecu_bus.hpp"
#include "hal/can/socketcan_transport.hpp"
#include "hal/dds/dds_link.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"
#include "plant_sim/node/plant_station.hpp"
#include "platform/core/blas_threads.hpp"
#include "platform/timing/monotonic_clock.hpp"
#include "platform/timing/periodic_timer.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop.store(true);
}

int fail(const std::string& message) {
  std::fprintf(stderr, "midaas-plant: %s\n", message.c_str());
  return 2;
}

// NAME:TIME_S, split at the last colon.
bool split_timed(const std::string& text, std::string& name, double& t) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0)
    return false;
  name = text.substr(0, colon);
  try {
    std::size_t used = 0;
    t = std::stod(text.substr(colon + 1), &used);
    return used == text.size() - colon - 1;
  } catch (...) {
    return false;
  }
}

bool surface_named(const std::string& name, midaas::plant::Surface& s) {
  if (name == "stabilator") {
    s = midaas::plant::Surface::stabilator;
  } else if (name == "aileron") {
    s = midaas::plant::Surface::aileron;
  } else if (name == "rudder") {
    s = midaas::plant::Surface::rudder;
  } else {
    return false;
  }
  return true;
}

bool parse_timed(const std::string& text, midaas::plant::Surface& s, double& t) {
  std::string name;
  return split_timed(text, name, t) && surface_named(name, s);
}

}  // namespace

int main(int argc, char** argv) {
  namespace plant = midaas::plant;
  namespace platform = midaas::platform;
  platform::set_blas_threads(platform::default_blas_threads());  // it shares the cores too
  CLI::App app{"midaas-plant: the reference aircraft on CAN (actuator ECUs) and DDS (sensors)"};
  std::string scenario_path = MIDAAS_PLANT_SCENARIO_DIR "/tracking_task.json";
  std::string configuration = "full-stores";
  std::string condition;
  std::string can_iface = "vcan0";
  int dds_domain = 0;
  bool dds_loopback = false;
  std::string mode = "realtime";
  double duration = 0.0;
  std::string freeze, unplug, stores_change, sensor_nan, summary_path;
  plant::node::StationOptions so;
  app.add_option("--scenario", scenario_path, "plant_sim scenario (pilot task, faults)");
  app.add_option("--config", configuration, "aircraft configuration");
  app.add_option("--condition", condition, "flight condition");
  app.add_option("--can", can_iface, "SocketCAN interface");
  app.add_option("--dds-domain", dds_domain, "DDS domain");
  app.add_flag("--dds-loopback", dds_loopback, "restrict DDS to the loopback interface");
  app.add_option("--mode", mode, "realtime or lockstep")
      ->check(CLI::IsMember({"realtime", "lockstep"}));
  app.add_option("--duration", duration, "seconds of flight, 0 = until SIGINT/SIGTERM");
  app.add_option("--freeze", freeze, "freeze SURFACE:TIME_S (plant_sim fault)");
  app.add_option("--unplug", unplug, "the ECU of SURFACE stops answering at TIME_S");
  app.add_option("--stores-change", stores_change,
                 "the stores become CONFIGURATION at TIME_S (a release: CONFIGURATION:TIME_S)");
  app.add_option("--sensor-nan", sensor_nan,
                 "sensor CHANNEL reads NaN from TIME_S on (CHANNEL:TIME_S, plant_sim fault)");
  app.add_option("--summary", summary_path, "truth summary JSON written at exit");
  app.add_option("--throttle-trim", so.throttle_trim, "lever position of zero thrust increment");
  app.add_option("--roll-rate-per-stick", so.roll_rate_per_stick, "for the tracking error");
  int lockstep_wait_ms = 200;
  app.add_option("--lockstep-wait-ms", lockstep_wait_ms,
                 "lockstep: wall time a frame waits for its command before passing without it");
  double lockstep_give_up_s = 30.0;
  app.add_option("--lockstep-give-up", lockstep_give_up_s,
                 "lockstep: seconds without any command before the plant gives up");
  int pilot_every = 1;
  app.add_option("--pilot-every", pilot_every,
                 "realtime: publish the pilot stick every N frames (1 = every frame; lockstep "
                 "publishes it with every frame, and the flight computer waits for it)");
  const int cost_every = 10;
  std::string pilot_model = "attitude";
  app.add_option("--pilot", pilot_model,
                 "attitude (pilot tracks attitude targets) or open-loop (scripted stick)")
      ->check(CLI::IsMember({"attitude", "open-loop"}));
  app.add_option("--pitch-rate-per-stick", so.pitch_rate_per_stick, "for the tracking error");
  CLI11_PARSE(app, argc, argv);
  if (mode == "lockstep" && pilot_every != 1)
    return fail("--pilot-every " + std::to_string(pilot_every) +
                ": lockstep publishes the pilot stick with every frame (a lockstep flight "
                "computer waits for the frame's stick, so the flight is repeatable)");
  so.pilot_model = pilot_model == "open-loop" ? plant::node::PilotModel::open_loop
                                              : plant::node::PilotModel::attitude;

  auto scenario = plant::load_scenario(scenario_path);
  if (!scenario.ok())
    return fail(scenario.error().message);
  // The timed faults and changes the options add, as scenario events.
  using EventType = plant::ScenarioEvent::Type;
  struct TimedOption {
    const char* flag;
    const std::string& text;
    EventType type;
    const char* form;
  };
  for (const TimedOption& o :
       {TimedOption{"--freeze", freeze, EventType::freeze_surface, "SURFACE:TIME_S"},
        TimedOption{"--stores-change", stores_change, EventType::configuration,
                    "CONFIGURATION:TIME_S"},
        TimedOption{"--sensor-nan", sensor_nan, EventType::sensor_nan, "CHANNEL:TIME_S"}}) {
    if (o.text.empty())
      continue;
    plant::ScenarioEvent e;
    e.type = o.type;
    e.field = o.flag;
    std::string name;
    bool ok = split_timed(o.text, name, e.time_s);
    if (ok && o.type == EventType::configuration)
      e.configuration = name;
    else if (ok && o.type == EventType::sensor_nan)
      e.channel = name;  // the runner names an unknown one
    else if (ok)
      ok = surface_named(name, e.surface);
    if (!ok)
      return fail(std::string(o.flag) + ": expected " + o.form + ", got \"" + o.text + "\"");
    scenario->events.push_back(e);
  }
  // The options' events join the scenario's in time order (the runner applies them in order).
  std::stable_sort(scenario->events.begin(), scenario->events.end(),
                   [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
  std::vector<plant::node::EcuOutage> outages;
  if (!unplug.empty()) {
    plant::node::EcuOutage o;
    if (!parse_timed(unplug, o.surface, o.time_s)) {
      return fail("--unplug: expected SURFACE:TIME_S, got \"" + unplug + "\"");
    }
    outages.push_back(o);
  }
  const double rate = scenario->options.rate_hz;
  auto station = plant::node::PlantStation::create(plant::reference_aircraft_config(),
                                                   std::move(scenario.value()), configuration,
                                                   condition, so, outages);
  if (!station.ok())
    return fail(station.error().message);

  midaas::hal::can::CanBusConfig can_cfg;
  can_cfg.interface = can_iface;
  auto transport = midaas::hal::can::SocketCanTransport::open(
      can_iface, midaas::hal::can::socketcan_options(can_cfg));
  if (!transport.ok())
    return fail(transport.error().message);
  midaas::hal::can::CanEcuBus ecus(*transport.value(), can_cfg);
  midaas::hal::dds::DdsLinkConfig dds_cfg;
  dds_cfg.domain_id = static_cast<std::uint32_t>(dds_domain);
  if (dds_loopback)
    dds_cfg.config_xml = midaas::hal::dds::loopback_config_xml();
  auto sensors = midaas::hal::dds::open_sensor_publisher(dds_cfg);
  if (!sensors.ok())
    return fail(sensors.error().message);
  auto pilot = midaas::hal::dds::open_pilot_publisher(dds_cfg);
  if (!pilot.ok())
    return fail(pilot.error().message);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto frames = duration > 0 ? static_cast<std::int64_t>(duration * rate + 0.5) : -1;
  platform::MonotonicClock clock;
  const auto period = platform::Nanoseconds(static_cast<std::int64_t>(1e9 / rate));
  std::int64_t lockstep_timeouts = 0;
  std::int64_t t0_ns = 0;  // CLOCK_MONOTONIC of simulation time 0 (realtime)
  platform::DurationHistogram cost_rx, cost_sim, cost_pub;  // realtime phases, sampled
  std::uint64_t wakes = 0;
  std::uint64_t missed = 0;
  double lateness_p50_us = 0.0, lateness_p99_us = 0.0;
  if (mode == "realtime") {
    platform::PeriodicTimer timer(clock, period);
    timer.start();
    t0_ns = timer.origin().count();
    while (!g_stop.load() && (frames < 0 || station->frame() < frames)) {
      const auto tick = timer.wait_next();
      // Every cost_every-th wake is timed by phase (each clock read is a syscall: ~0.2 ms in
      // the UML guest, so not on every frame).
      const bool timed = cost_every > 0 && ++wakes % cost_every == 0;
      station->receive(ecus, tick.woke.count());
      const auto t_rx = timed ? clock.now() : tick.woke;
      // The aircraft does not wait: a missed period still passes its frames (holding the
      // command), so simulation time stays on the wall clock.
      for (std::uint64_t k = 0; k <= tick.missed_periods; ++k) {
        station->advance();
      }
      const auto t_sim = timed ? clock.now() : tick.woke;
      // Stamped with the wake time (no extra clock read); the frame is the state at the wake.
      const bool with_pilot = pilot_every <= 1 || wakes % pilot_every == 0;
      station->publish(*sensors.value(), with_pilot ? pilot.value().get() : nullptr, ecus,
                       tick.woke.count());
      if (timed) {
        const auto t_pub = clock.now();
        cost_rx.record(t_rx - tick.woke);
        cost_sim.record(t_sim - t_rx);
        cost_pub.record(t_pub - t_sim);
      }
    }
    missed = timer.missed_periods();
    lateness_p50_us = timer.lateness().percentile(0.5).count() * 1e-3;
    lateness_p99_us = timer.lateness().percentile(0.99).count() * 1e-3;
  } else {
    // Lockstep time: frame k is stamped k * period; the next frame waits for a command.
    // Before the first command the frame is republished every wait (DDS discovery, a slow
    // flight computer start); after it, a command missing for lockstep_wait_ms (lost, or the
    // bus is off) lets the frame pass holding the last command: the aircraft does not stop, and
    // the flight computer sees the next frame. No command for lockstep_give_up_s: failure.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    bool flying = false;
    auto last_command = std::chrono::steady_clock::now();
    while (!g_stop.load() && (frames < 0 || station->frame() < frames)) {
      const std::int64_t t = station->frame() * period.count();
      station->publish(*sensors.value(), pilot.value().get(), ecus, t);
      const auto begin = std::chrono::steady_clock::now();
      bool got = false;
      while (!g_stop.load() && !(got = station->receive(ecus, t))) {
        // Block on the CAN socket (a polling sleep loop costs the UML guest a syscall pair per
        // turn, ~0.4 ms of its only CPU); any frame, a signal or 10 ms wakes it.
        pollfd pfd{transport.value()->fd(), POLLIN, 0};
        ::poll(&pfd, 1, 10);
        const auto now = std::chrono::steady_clock::now();
        if (now - last_command > std::chrono::duration<double>(lockstep_give_up_s)) {
          return fail("lockstep: no command from the flight computer for " +
                      std::to_string(lockstep_give_up_s) + " s (frame " +
                      std::to_string(station->frame()) + ")");
        }
        if (now - begin > std::chrono::milliseconds(lockstep_wait_ms)) {
          break;
        }
      }
      if (got) {
        flying = true;
        last_command = std::chrono::steady_clock::now();
        station->advance();
      } else if (flying) {
        ++lockstep_timeouts;
        station->advance();
      }
    }
  }

  const plant::node::FlightTruth truth = station->truth();
  std::printf(
      "midaas-plant: %lld frames, %llu commands, flex accel RMS %.6g, tracking RMS %.6g, "
      "%s%s\n",
      static_cast<long long>(truth.frames),
      static_cast<unsigned long long>(truth.commands_received), truth.flex_accel_rms,
      truth.tracking_rms, truth.stable ? "stable" : "UNSTABLE: ", truth.verdict.c_str());
  if (!summary_path.empty()) {
    nlohmann::json j;
    j["frames"] = truth.frames;
    j["commands"] = truth.commands_received;
    j["flex_accel_rms"] = truth.flex_accel_rms;
    j["tracking_rms"] = truth.tracking_rms;
    j["configuration"] = station->model().configuration;  // at the end: after any release
    j["stable"] = truth.stable;
    j["verdict"] = truth.verdict;
    j["max_body_rate"] = truth.max_body_rate;
    j["max_attitude"] = truth.max_attitude;
    j["max_flex_accel"] = truth.max_flex_accel;
    j["max_modal_velocity"] = truth.max_modal_velocity;
    j["max_thrust_n"] = truth.max_thrust_n;
    j["mode_velocity_rms"] = truth.mode_velocity_rms;
    std::vector<double> mode_hz;  // the modes of the model flown at the end, in config order
    for (const auto& m : station->model().modes)
      mode_hz.push_back(m.hz);
    j["mode_hz"] = mode_hz;
    j["mode_accel_rms"] = truth.mode_accel_rms;
    j["lockstep_timeouts"] = lockstep_timeouts;
    j["t0_monotonic_ns"] = t0_ns;
    j["missed_periods"] = missed;
    const midaas::hal::BusStatistics& b = ecus.stats();
    j["can"] = {{"tx", b.tx_frames},
                {"tx_overflow", b.tx_overflow},
                {"rx_accepted", b.rx_frames},
                {"rx_overflow", b.rx_overflow},
                {"drop_dlc", b.drop_dlc},
                {"drop_crc", b.drop_crc},
                {"drop_counter_repeated", b.drop_counter_repeated},
                {"drop_counter_jump", b.drop_counter_jump},
                {"drop_unknown_id", b.drop_unknown_id},
                {"error_frames", b.rx_error_frames}};
    j["lateness_us"] = {{"p50", lateness_p50_us}, {"p99", lateness_p99_us}};
    const auto us = [](const platform::DurationHistogram& h) {
      return nlohmann::json{{"p50", h.percentile(0.5).count() * 1e-3},
                            {"p99", h.percentile(0.99).count() * 1e-3}};
    };
    j["cost_us"] = {{"receive", us(cost_rx)}, {"advance", us(cost_sim)}, {"publish", us(cost_pub)}};
    std::ofstream(summary_path) << j.dump(2) << "\n";
  }
  return 0;
}
