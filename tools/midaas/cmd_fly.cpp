// `midaas fly --aircraft fa18c --config full-stores --gains G.mat|none --seconds T
//   [--scenario FILE] [--fcs-config fcs.json] [--out run.csv] [--summary run.json]
//   [--adapt adaptation.json [--adapt-log run.jsonl] [--cycle-latency S]
//    [--adapt-request-at T]...]`
// A lockstep flight through the real flight loop (midaas::fcs FlightLoop on a SteppedClock and
// the platform PeriodicTimer) and the plant node's station over the loopback HAL (real CAN
// codec, in-process frame bus): bit-for-bit repeatable. Prints per problem mode the truth
// damping (open loop / with G on the truth model) and the RMS modal velocity, the flexible
// acceleration RMS, the rigid-body tracking error and the loop's compute time. With --adapt the
// flight computer's adaptation thread flies along (fly_adaptation.hpp).
#include <CLI/CLI.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fcs/app/closed_loop.hpp"
#include "fcs/app/gain_file.hpp"
#include "fcs/app/sensor_consistency_setup.hpp"
#include "fcs/app/telemetry_writer.hpp"
#include "fcs/app/timed_requests.hpp"
#include "fcs/config/dimensions.hpp"
#include "fcs/config/fcs_config.hpp"
#include "fcs/loop/flight_loop.hpp"
#include "hal/loopback/loopback_links.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"
#include "plant_sim/node/plant_station.hpp"
#include "plant_sim/sim/scenario.hpp"
#include "platform/timing/periodic_timer.hpp"
#include "platform/timing/stepped_clock.hpp"
#include "tools/midaas/command.hpp"
#include "tools/midaas/fly_adaptation.hpp"

namespace {

struct FlyOptions {
  std::string aircraft = "fa18c";
  std::string configuration = "full-stores";
  std::string condition;
  std::string gains = "none";
  double seconds = 20.0;
  std::string scenario = MIDAAS_PLANT_SCENARIO_DIR "/tracking_task.json";
  std::string fcs_config = MIDAAS_FCS_DEFAULT_CONFIG;
  std::string out;
  std::string summary;
  std::string freeze;    // "surface:time"
  std::string unplug;    // "surface:time"
  std::string modes_of;  // gain file whose design modes are the table's problem modes
  std::string pilot = "attitude";
  std::string adapt;  // adaptation config: the adaptation thread flies along
  std::string adapt_log;
  double cycle_latency_s = 1.0;
  // Operator (or stores-management) requests for a new identification, at these flight times.
  std::vector<double> adapt_requests_s;
};

[[noreturn]] void fail(const std::string& message, int code = 2) {
  std::fprintf(stderr, "midaas fly: %s\n", message.c_str());
  throw midaas::cli::CommandFailed(code);
}

midaas::plant::Surface parse_surface(const std::string& s, const char* flag) {
  if (s == "stabilator")
    return midaas::plant::Surface::stabilator;
  if (s == "aileron")
    return midaas::plant::Surface::aileron;
  if (s == "rudder")
    return midaas::plant::Surface::rudder;
  fail(std::string(flag) + ": unknown surface \"" + s + "\" (stabilator, aileron, rudder)");
}

std::pair<midaas::plant::Surface, double> parse_timed_surface(const std::string& text,
                                                              const char* flag) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) {
    fail(std::string(flag) + ": expected SURFACE:TIME_S, got \"" + text + "\"");
  }
  return {parse_surface(text.substr(0, colon), flag), std::stod(text.substr(colon + 1))};
}

double damping_of(std::complex<double> p) {
  return -p.real() / std::abs(p);
}

void run(const FlyOptions& o) {
  namespace fcs = midaas::fcs;
  namespace plant = midaas::plant;
  if (o.aircraft != "fa18c") {
    fail("--aircraft: only the reference aircraft fa18c is built in");
  }
  auto cfg = fcs::load_fcs_config(o.fcs_config);
  if (!cfg.ok())
    fail(cfg.error().message);
  auto scenario = plant::load_scenario(o.scenario);
  if (!scenario.ok())
    fail(scenario.error().message);
  if (o.seconds <= 0.0)
    fail("--seconds must be positive");
  if (!o.freeze.empty()) {
    const auto [s, t] = parse_timed_surface(o.freeze, "--freeze");
    plant::ScenarioEvent e;
    e.type = plant::ScenarioEvent::Type::freeze_surface;
    e.time_s = t;
    e.surface = s;
    e.field = "--freeze";
    scenario->events.push_back(e);
  }
  std::vector<midaas::plant::node::EcuOutage> outages;
  if (!o.unplug.empty()) {
    const auto [s, t] = parse_timed_surface(o.unplug, "--unplug");
    outages.push_back({s, t});
  }
  const double period = cfg->loop.period_s;
  scenario->options.rate_hz = 1.0 / period;

  plant::node::StationOptions so;
  so.throttle_trim = cfg->sas.throttle_trim;
  so.roll_rate_per_stick = cfg->sas.roll.stick_to_rate;
  so.pitch_rate_per_stick = cfg->sas.pitch.stick_to_rate;
  so.pilot_model = o.pilot == "open-loop" ? plant::node::PilotModel::open_loop
                                          : plant::node::PilotModel::attitude;
  auto station = plant::node::PlantStation::create(plant::reference_aircraft_config(),
                                                   std::move(scenario.value()), o.configuration,
                                                   o.condition, so, outages);
  if (!station.ok())
    fail(station.error().message);
  const plant::AircraftModel& model = station->model();
  const std::size_t p = model.channels.size();
  if (p != cfg->loop.sensor_count) {
    fail(o.fcs_config + ": loop.sensor_count is " + std::to_string(cfg->loop.sensor_count) +
         ", the aircraft has " + std::to_string(p) + " channels");
  }

  std::unique_ptr<fcs::GainFile> gains;
  if (o.gains != "none") {
    auto g = fcs::read_gain_file(o.gains, p, 1);
    if (!g.ok())
      fail(g.error().message);
    gains = std::make_unique<fcs::GainFile>(std::move(g.value()));
  }

  // The wiring the composition root does, with loopback links and lockstep time.
  midaas::hal::loopback::LoopbackActuatorLink actuators;
  midaas::hal::loopback::LoopbackSensorLink sensors;
  midaas::hal::loopback::LoopbackPilotLink pilot;
  auto slot = std::make_unique<fcs::GainSlot>();
  auto ring = std::make_unique<fcs::TelemetryRing>();
  midaas::platform::SteppedClock clock;
  const auto period_ns = midaas::platform::Nanoseconds(static_cast<std::int64_t>(period * 1e9));
  midaas::platform::PeriodicTimer timer(clock, period_ns);
  fcs::LoopPorts ports;
  ports.actuators = &actuators.flight_side();
  ports.sensors = &sensors.source();
  ports.pilot = &pilot.source();
  ports.gains = slot.get();
  ports.telemetry = ring.get();
  ports.clock = &clock;
  std::unique_ptr<midaas::cli::FlightAdaptation> adaptation;
  if (!o.adapt.empty()) {
    auto a = midaas::cli::FlightAdaptation::create(o.adapt, cfg.value(), p, o.cycle_latency_s,
                                                   o.adapt_log, *slot);
    if (!a.ok())
      fail(a.error().message);
    adaptation = std::move(a).value();
    ports.excitation = &adaptation->excitation();
  }
  auto loop = std::make_unique<fcs::FlightLoop>(cfg.value(), ports);
  auto consistency = fcs::configured_sensor_consistency(cfg->health, p);
  if (!consistency.ok())
    fail(consistency.error().message);
  if (*consistency) {
    std::printf("%s\n", (*consistency)->summary.c_str());
    loop->use_sensor_consistency((*consistency)->basis);
  }
  if (gains) {
    slot->publish(gains->set);
  }
  fcs::TelemetryWriter writer;
  if (!o.out.empty()) {
    if (auto s = writer.open(o.out, p); !s.ok())
      fail(s.error().message);
  }
  if (adaptation) {
    writer.forward_to(&adaptation->link());
    if (auto s = adaptation->start(); !s.ok())
      fail(s.error().message);
  }

  timer.start(midaas::platform::Nanoseconds{0});
  loop->start(0);
  const auto steps = static_cast<std::int64_t>(std::llround(o.seconds / period));
  midaas::platform::DurationHistogram compute;
  std::int64_t first_flag_step[fcs::kSurfaces] = {-1, -1, -1};
  // Steps whose sent command sits on a position limit or moved by the full rate limit.
  std::array<std::int64_t, fcs::kSurfaces> saturated_steps{};
  std::array<double, fcs::kSurfaces> previous_command{};
  // Each mode's eta_dot RMS per second of flight (a scenario's span is any run of them), from the
  // station's running sums of squares.
  const auto block_steps = std::max<std::int64_t>(1, std::llround(1.0 / period));
  std::vector<std::vector<double>> velocity_blocks(station->mode_velocity_squares().size());
  std::vector<double> block_start_sums = station->mode_velocity_squares();
  fcs::TimedRequests requests(o.adapt_requests_s);
  for (std::int64_t k = 0; k < steps; ++k) {
    const std::int64_t t_ns = timer.deadline(timer.next_step()).count();
    if (adaptation && requests.due(static_cast<double>(t_ns) * 1e-9))
      adaptation->link().thread().request_cycle();
    station->publish(sensors.sink(), &pilot.sink(), actuators.plant_side(), t_ns);
    const auto tick = timer.wait_next();
    // Compute time on the host clock: the lockstep clock does not move inside a step.
    const auto begin = std::chrono::steady_clock::now();
    loop->step(tick);
    compute.record(std::chrono::duration_cast<midaas::platform::Nanoseconds>(
        std::chrono::steady_clock::now() - begin));
    // Lockstep: the plant steps only once the command of this step is on the bus.
    if (!station->receive(actuators.plant_side(), t_ns)) {
      fail("lockstep broken: no command frame for step " + std::to_string(k), 3);
    }
    station->advance();
    const fcs::TelemetryRecord& r = loop->last_record();
    for (std::size_t i = 0; i < fcs::kSurfaces; ++i) {
      if (first_flag_step[i] < 0 && r.surface_flags[i] != 0)
        first_flag_step[i] = k;
      const fcs::InputLimit& l = cfg->limits[i];
      const double c = r.command[i];
      const bool at_rate =
          k > 0 && std::fabs(c - previous_command[i]) >= l.rate * period * (1.0 - 1e-9);
      if (c >= l.max || c <= l.min || at_rate)
        ++saturated_steps[i];
      previous_command[i] = c;
    }
    writer.drain(*ring);
    if ((k + 1) % block_steps == 0) {
      const std::vector<double>& sums = station->mode_velocity_squares();
      for (std::size_t m = 0; m < sums.size(); ++m) {
        velocity_blocks[m].push_back(
            std::sqrt((sums[m] - block_start_sums[m]) / static_cast<double>(block_steps)));
      }
      block_start_sums = sums;
    }
  }
  writer.stop();
  if (adaptation)
    adaptation->stop();
  const plant::node::FlightTruth truth = station->truth();
  // Judged on the truth the flight ended in (configuration, condition and damage events switch it).
  const plant::AircraftModel& flown = station->model();

  // Truth damping: the model's structural poles open loop, and in the loop as it runs (SAS and
  // G, discrete at the loop step), followed through the gain homotopy, not matched by distance.
  std::vector<std::complex<double>> open;
  for (const auto& m : flown.modes)
    open.push_back(m.pole);
  Eigen::MatrixXd G_loop = Eigen::MatrixXd::Zero(fcs::kInputs, static_cast<Eigen::Index>(p));
  if (gains) {
    G_loop = gains->G;
  }
  if (adaptation)
    G_loop = adaptation->flown_gains();
  auto tracked = fcs::track_closed_loop_poles(flown.continuous, cfg->sas, G_loop, period, open);
  if (!tracked.ok())
    fail(tracked.error().message);
  const std::vector<std::complex<double>>& closed = tracked.value();
  // Problem modes: those the gain set (or --modes-of) was designed for, else the three least
  // damped.
  std::vector<double> design_hz;
  if (adaptation) {
    design_hz = adaptation->flown_targets_hz();
  } else if (gains) {
    design_hz = gains->mode_hz;
  } else if (!o.modes_of.empty()) {
    auto g = fcs::read_gain_file(o.modes_of, p, 1);
    if (!g.ok())
      fail(g.error().message);
    design_hz = g->mode_hz;
  }
  std::vector<std::size_t> problem;
  if (!design_hz.empty()) {
    for (double hz : design_hz) {
      std::size_t best = 0;
      for (std::size_t i = 1; i < flown.modes.size(); ++i) {
        if (std::fabs(flown.modes[i].hz - hz) < std::fabs(flown.modes[best].hz - hz))
          best = i;
      }
      problem.push_back(best);
    }
  } else {
    std::vector<std::size_t> idx(flown.modes.size());
    for (std::size_t i = 0; i < idx.size(); ++i)
      idx[i] = i;
    std::sort(idx.begin(), idx.end(),
              [&](auto a, auto b) { return flown.modes[a].damping < flown.modes[b].damping; });
    for (std::size_t i = 0; i < idx.size() && i < 3; ++i)
      problem.push_back(idx[i]);
  }

  // Stability, judged twice: the closed-loop eigenvalues of the truth model with the loop's
  // linear laws (SAS + G at the loop step), and the flight's physical peaks (body rates,
  // attitude, flexible accelerations, modal velocities) within the station's bounds.
  auto eig = fcs::closed_loop_verdict(flown.continuous, cfg->sas, G_loop, period);
  if (!eig.ok())
    fail(eig.error().message);
  const bool stable = eig->stable && truth.stable;
  std::printf("flight: %s %s, %s, %.1f s at %.0f Hz, gains %s\n", o.aircraft.c_str(),
              o.configuration.c_str(), flown.condition.c_str(), o.seconds, 1.0 / period,
              gains ? o.gains.c_str() : "none (SAS only)");
  std::printf("%-34s %6s %10s %12s %12s %12s\n", "problem mode", "Hz", "zeta open",
              gains ? "zeta SAS+G" : "zeta SAS", "eta_dot RMS", "accel RMS");
  for (std::size_t i : problem) {
    std::printf("%-34s %6.2f %10.4f %12.4f %12.6g %12.6g\n", flown.modes[i].label.c_str(),
                flown.modes[i].hz, damping_of(open[i]), damping_of(closed[i]),
                truth.mode_velocity_rms[i], truth.mode_accel_rms[i]);
  }
  std::printf("flexible acceleration RMS (ax/ay/az, %zu ch)  %.6g m/s^2\n", p / 3,
              truth.flex_accel_rms);
  // Which mode the accelerometers mostly see: the problem modes need not dominate it.
  const auto largest = static_cast<std::size_t>(
      std::max_element(truth.mode_accel_rms.begin(), truth.mode_accel_rms.end()) -
      truth.mode_accel_rms.begin());
  if (largest < flown.modes.size()) {
    std::printf("  largest share: %s %.2f Hz, accel RMS %.4g m/s^2\n",
                flown.modes[largest].label.c_str(), flown.modes[largest].hz,
                truth.mode_accel_rms[largest]);
  }
  std::printf("rigid-body tracking error RMS %s %.6g %s\n",
              o.pilot == "open-loop" ? "(p, q)          " : "(theta, phi)    ", truth.tracking_rms,
              o.pilot == "open-loop" ? "rad/s" : "rad");
  std::printf("closed-loop poles (truth, SAS%s, %.0f Hz)   spectral radius %.6f, %d neutral%s\n",
              gains ? " + G" : "", 1.0 / period, eig->spectral_radius, eig->neutral,
              eig->stable ? "" : (" -- " + eig->reason).c_str());
  std::printf(
      "peaks: body rate %.3g rad/s, attitude %.3g rad, flex accel %.3g m/s^2, "
      "eta_dot %.3g, thrust %.3g N\n",
      truth.max_body_rate, truth.max_attitude, truth.max_flex_accel, truth.max_modal_velocity,
      truth.max_thrust_n);
  std::printf(
      "steps at a position or rate limit            stabilator %lld, aileron %lld, "
      "rudder %lld\n",
      static_cast<long long>(saturated_steps[0]), static_cast<long long>(saturated_steps[1]),
      static_cast<long long>(saturated_steps[2]));
  std::printf("closed loop stable                         %s%s\n", stable ? "yes" : "NO",
              truth.stable ? "" : (" -- " + truth.verdict).c_str());
  std::printf("loop compute p50 / p99 / max               %.1f / %.1f / %.1f us (host clock)\n",
              compute.percentile(0.5).count() * 1e-3, compute.percentile(0.99).count() * 1e-3,
              compute.max().count() * 1e-3);
  for (std::size_t i = 0; i < fcs::kSurfaces; ++i) {
    if (first_flag_step[i] >= 0) {
      std::printf("surface %zu flagged at t = %.3f s (flags 0x%02x)\n", i,
                  first_flag_step[i] * period, loop->surface_flags(i));
    }
  }
  // The adopted set on the truth the flight ended in (a stores release switches it).
  nlohmann::json adapted;
  if (adaptation) {
    auto a = adaptation->judge_on_truth(flown, cfg->sas, period);
    if (!a.ok())
      fail(a.error().message);
    adapted = std::move(a).value();
  }
  if (!o.summary.empty()) {
    nlohmann::json j;
    if (adaptation)
      j["adaptation"] = adapted;
    j["gains"] = gains ? o.gains : "none";
    j["seconds"] = o.seconds;
    j["stable"] = stable;
    j["eigen_stable"] = eig->stable;
    j["spectral_radius"] = eig->spectral_radius;
    j["neutral_poles"] = eig->neutral;
    j["peaks_stable"] = truth.stable;
    j["verdict"] = truth.verdict;
    j["max_body_rate"] = truth.max_body_rate;
    j["max_attitude"] = truth.max_attitude;
    j["max_flex_accel"] = truth.max_flex_accel;
    j["compute_p50_us"] = compute.percentile(0.5).count() * 1e-3;
    j["flex_accel_rms"] = truth.flex_accel_rms;
    j["tracking_rms"] = truth.tracking_rms;
    j["compute_p99_us"] = compute.percentile(0.99).count() * 1e-3;
    nlohmann::json modes = nlohmann::json::array();
    // The flight's truth for mode i; the problem modes also carry their damping.
    auto mode_json = [&](std::size_t i) {
      return nlohmann::json{{"label", flown.modes[i].label},
                            {"hz", flown.modes[i].hz},
                            {"eta_dot_rms", truth.mode_velocity_rms[i]},
                            {"accel_rms", truth.mode_accel_rms[i]}};
    };
    for (std::size_t i : problem) {
      nlohmann::json m = mode_json(i);
      m["zeta_open"] = damping_of(open[i]);
      m["zeta_closed"] = damping_of(closed[i]);
      modes.push_back(m);
    }
    j["modes"] = modes;
    nlohmann::json all = nlohmann::json::array();
    for (std::size_t i = 0; i < flown.modes.size(); ++i) {
      nlohmann::json m = mode_json(i);
      if (i < velocity_blocks.size())
        m["eta_dot_rms_per_s"] = velocity_blocks[i];
      all.push_back(m);
    }
    j["all_modes"] = all;
    nlohmann::json flags = nlohmann::json::object();  // by surface command name; -1: never
    for (std::size_t i = 0; i < fcs::kSurfaces; ++i) {
      flags[fcs::kInputNames[i]] = first_flag_step[i] >= 0 ? first_flag_step[i] * period : -1.0;
    }
    j["surface_flag_time_s"] = flags;
    j["saturated_steps"] = saturated_steps;
    std::ofstream(o.summary) << j.dump(2) << "\n";
  }
  if (!stable) {
    throw midaas::cli::CommandFailed(4);
  }
}

void setup(CLI::App& root) {
  auto opts = std::make_shared<FlyOptions>();
  CLI::App* cmd = root.add_subcommand(
      "fly", "Lockstep flight: the real fcs loop and the plant over the loopback HAL");
  cmd->add_option("--aircraft", opts->aircraft, "aircraft (fa18c)");
  cmd->add_option("--config", opts->configuration, "aircraft configuration (full-stores, ...)");
  cmd->add_option("--condition", opts->condition, "flight condition (default: the aircraft's)");
  cmd->add_option("--gains", opts->gains, "gain file G.mat, or none for SAS only");
  cmd->add_option("--seconds", opts->seconds, "flight time");
  cmd->add_option("--scenario", opts->scenario, "plant_sim scenario (pilot task, faults)");
  cmd->add_option("--fcs-config", opts->fcs_config, "flight computer config");
  cmd->add_option("--out", opts->out, "telemetry CSV");
  cmd->add_option("--summary", opts->summary, "summary JSON");
  cmd->add_option("--freeze", opts->freeze, "freeze SURFACE:TIME_S (plant fault)");
  cmd->add_option("--unplug", opts->unplug, "ECU of SURFACE:TIME_S stops answering");
  cmd->add_option("--modes-of", opts->modes_of,
                  "gain file naming the problem modes of the table (when flying SAS only)");
  cmd->add_option("--pilot", opts->pilot,
                  "attitude (pilot tracks attitude targets) or open-loop (scripted stick)")
      ->check(CLI::IsMember({"attitude", "open-loop"}));
  cmd->add_option("--adapt", opts->adapt,
                  "adaptation config: the flight computer's adaptation thread flies along");
  cmd->add_option("--adapt-log", opts->adapt_log, "adaptation run log (JSON lines)");
  cmd->add_option("--cycle-latency", opts->cycle_latency_s,
                  "flight seconds from a cycle's trigger to its outcome (repeatable runs)");
  cmd->add_option("--adapt-request-at", opts->adapt_requests_s,
                  "an operator request for a new identification at T s (repeatable; e.g. the "
                  "stores-management system's release discrete)");
  cmd->callback([opts] { run(*opts); });
}

const midaas::cli::Registration reg{&setup};

}  // namespace
