#include "plant_sim/node/plant_station.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace midaas::plant::node {

Result<PlantStation> PlantStation::create(const AircraftConfig& aircraft, Scenario scenario,
                                          const std::string& configuration,
                                          const std::string& condition,
                                          const StationOptions& options,
                                          std::vector<EcuOutage> outages) {
  // The pilot flies through the flight computer: take the segments off the surface path.
  std::vector<PilotSegment> segments = std::move(scenario.pilot);
  scenario.pilot.clear();
  const std::uint64_t seed = scenario.options.seed;
  auto runner = ScenarioRunner::create(aircraft, scenario, configuration, condition);
  if (!runner.ok()) {
    return runner.error();
  }
  PlantStation station(std::move(runner.value()), PilotTask(std::move(segments), seed), options,
                       std::move(outages));
  return station;
}

PlantStation::PlantStation(ScenarioRunner runner, PilotTask pilot, StationOptions options,
                           std::vector<EcuOutage> outages)
    : runner_(std::move(runner)),
      pilot_(std::move(pilot)),
      options_(options),
      outages_(std::move(outages)) {
  const AircraftModel& m = runner_.simulator().model();
  for (std::size_t i = 0; i < m.channels.size(); ++i) {
    const std::string& q = m.channels[i].quantity;
    if (q == "ax" || q == "ay" || q == "az") {
      accel_rows_.push_back(static_cast<int>(i));
    }
  }
  for (std::size_t k = 0; k < m.modes.size(); ++k) {  // three per mode, in mode order
    flex_states_.push_back(m.layout.eta(static_cast<int>(k)));
    flex_states_.push_back(m.layout.eta_dot(static_cast<int>(k)));
    flex_states_.push_back(m.layout.aero_lag(static_cast<int>(k)));
  }
  mode_sq_.assign(m.modes.size(), 0.0);
  mode_accel_sq_.assign(m.modes.size(), 0.0);
  command_.throttle = options_.throttle_trim;
  update_pilot();
}

void PlantStation::update_pilot() {
  const Simulator& sim = runner_.simulator();
  const PilotInput in = pilot_.sample(sim.time());
  const auto clamp1 = [](double v) { return std::clamp(v, -1.0, 1.0); };
  if (options_.pilot_model == PilotModel::attitude) {
    // The pilot sees the true attitude (the horizon) and flies the target bar.
    const Eigen::VectorXd& x = sim.state();
    target_[0] = in.axis[0] * options_.pitch_target_per_axis;
    target_[1] = in.axis[1] * options_.roll_target_per_axis;
    pilot_cmd_.stick_pitch =
        clamp1(options_.pitch_stick_per_rad * (target_[0] - x(StateLayout::theta)));
    pilot_cmd_.stick_roll =
        clamp1(options_.roll_stick_per_rad * (target_[1] - x(StateLayout::phi)));
  } else {
    pilot_cmd_.stick_pitch = clamp1(in.axis[0] * options_.stick_per_rad);
    pilot_cmd_.stick_roll = clamp1(in.axis[1] * options_.stick_per_rad);
  }
  pilot_cmd_.pedal = clamp1(in.axis[2] * options_.stick_per_rad);
  pilot_cmd_.throttle = options_.throttle_trim;
}

void PlantStation::judge(const Eigen::VectorXd& x, double flex_peak) {
  const StateLayout& L = runner_.simulator().model().layout;
  FlightTruth& k = peaks_;
  k.max_body_rate = std::max({k.max_body_rate, std::fabs(x(StateLayout::p)),
                              std::fabs(x(StateLayout::q)), std::fabs(x(StateLayout::r))});
  k.max_attitude =
      std::max({k.max_attitude, std::fabs(x(StateLayout::theta)), std::fabs(x(StateLayout::phi))});
  k.max_flex_accel = std::max(k.max_flex_accel, flex_peak);
  for (int m = 0; m < L.mode_count; ++m) {
    k.max_modal_velocity = std::max(k.max_modal_velocity, std::fabs(x(L.eta_dot(m))));
  }
  k.max_thrust_n = std::max(k.max_thrust_n, std::fabs(x(L.thrust)));
  if (!k.stable) {
    return;  // the first reason is the one reported
  }
  const double t = runner_.simulator().time();
  const auto over = [&](double v, double bound, const char* what, const char* unit) {
    if (v <= bound) {  // also false for NaN
      return false;
    }
    char text[160];
    std::snprintf(text, sizeof text, "%s %.4g %s exceeds %.4g at t = %.3f s", what, v, unit, bound,
                  t);
    k.verdict = text;
    k.stable = false;
    return true;
  };
  const StationOptions& o = options_;
  if (!x.allFinite()) {
    k.stable = false;
    k.verdict = "non-finite state at t = " + std::to_string(t) + " s";
    return;
  }
  (void)(over(k.max_body_rate, o.max_body_rate, "body rate", "rad/s") ||
         over(k.max_attitude, o.max_attitude, "attitude", "rad") ||
         over(k.max_flex_accel, o.max_flex_accel, "flexible acceleration", "m/s^2") ||
         over(k.max_modal_velocity, o.max_modal_velocity, "modal velocity", "1/s"));
}

void PlantStation::publish(hal::SensorSink& sensors, hal::PilotSink* pilot,
                           hal::ActuatorEcuBus& ecus, std::int64_t now_ns) {
  const Simulator& sim = runner_.simulator();
  const SensorFrame& f = sim.frame();
  const std::int64_t k = sim.step_count();
  sample_.sequence = static_cast<std::uint64_t>(k) + 1;
  sample_.publish_time_ns = now_ns;
  sample_.count =
      static_cast<std::uint32_t>(std::min<Eigen::Index>(f.values.size(), hal::kMaxSensors));
  for (std::uint32_t i = 0; i < sample_.count; ++i) {
    sample_.values[i] = f.values(i);
    sample_.valid.set(i, f.valid[i] != 0);
  }
  // The pilot's sample first: a lockstep flight computer steps as soon as the sensor sample
  // lands, and takes the newest pilot sample it holds then (published after, it sometimes came
  // a frame late, and two lockstep runs flew different stick histories).
  if (pilot != nullptr) {
    pilot_cmd_.sequence = sample_.sequence;
    pilot_cmd_.publish_time_ns = now_ns;
    pilot->publish(pilot_cmd_);
  }
  sensors.publish(sample_);
  const double t = sim.time();
  for (const EcuOutage& o : outages_) {
    if (t >= o.time_s) {
      silent_[static_cast<std::size_t>(o.surface)] = true;
    }
  }
  for (int s = 0; s < kSurfaceCount; ++s) {
    if (silent_[static_cast<std::size_t>(s)]) {
      continue;
    }
    const SurfaceState st = sim.surface(static_cast<Surface>(s));
    hal::SurfaceReport r;
    r.position_rad = st.position;
    r.rate_rad_s = st.rate;
    r.status = hal::actuator_status::kEngaged;
    r.time_ns = now_ns;
    ecus.send_feedback(hal::surface_at(static_cast<std::size_t>(s)), r);
    if (options_.heartbeat_every > 0 && k % options_.heartbeat_every == 0) {
      ecus.send_heartbeat(hal::surface_at(static_cast<std::size_t>(s)),
                          hal::NodeState::kOperational, now_ns);
    }
  }
}

bool PlantStation::receive(hal::ActuatorEcuBus& ecus, std::int64_t now_ns) {
  hal::ActuatorCommand cmd;
  if (!ecus.poll(now_ns, cmd)) {
    return false;
  }
  command_ = cmd;
  ++commands_;
  return true;
}

void PlantStation::advance() {
  Commands c;
  for (std::size_t s = 0; s < static_cast<std::size_t>(kSurfaceCount); ++s) {
    if (!silent_[s]) {
      applied_[s] = command_.position_rad[s];  // an unplugged ECU holds what it had
    }
    c.surface[s] = applied_[s];
  }
  c.throttle = command_.throttle - options_.throttle_trim;

  // Truth, measured on the frame the command acts on (before the step, as the fcs saw it).
  const Simulator& sim = runner_.simulator();
  const Eigen::VectorXd& x = sim.state();
  const Eigen::MatrixXd& C = sim.model().continuous.C;
  double flex = 0.0;
  double flex_peak = 0.0;
  const double per_row = accel_rows_.empty() ? 0.0 : 1.0 / static_cast<double>(accel_rows_.size());
  for (const int row : accel_rows_) {
    double a = 0.0;
    for (std::size_t m = 0; m < mode_accel_sq_.size(); ++m) {
      double own = 0.0;  // this mode's share: its eta, eta_dot and aero-lag states
      for (std::size_t i = 3 * m; i < 3 * m + 3; ++i) {
        const double term = C(row, flex_states_[i]) * x(flex_states_[i]);
        a += term;
        own += term;
      }
      mode_accel_sq_[m] += own * own * per_row;
    }
    flex += a * a;
    flex_peak = std::max(flex_peak, std::fabs(a));
  }
  flex_sq_ += accel_rows_.empty() ? 0.0 : flex / static_cast<double>(accel_rows_.size());
  for (std::size_t m = 0; m < mode_sq_.size(); ++m) {
    const double v = sim.modal_velocity(static_cast<int>(m));
    mode_sq_[m] += v * v;
  }
  if (options_.pilot_model == PilotModel::attitude) {
    const double e_theta = target_[0] - x(StateLayout::theta);
    const double e_phi = target_[1] - x(StateLayout::phi);
    track_sq_ += e_theta * e_theta + e_phi * e_phi;
  } else {
    const double ep = options_.roll_rate_per_stick * pilot_cmd_.stick_roll - x(StateLayout::p);
    const double eq = options_.pitch_rate_per_stick * pilot_cmd_.stick_pitch - x(StateLayout::q);
    track_sq_ += ep * ep + eq * eq;
  }
  judge(x, flex_peak);
  ++frames_;

  runner_.step(c);
  update_pilot();
}

FlightTruth PlantStation::truth() const {
  FlightTruth t = peaks_;
  t.frames = frames_;
  const double n = frames_ > 0 ? static_cast<double>(frames_) : 1.0;
  t.flex_accel_rms = std::sqrt(flex_sq_ / n);
  for (double s : mode_sq_) {
    t.mode_velocity_rms.push_back(std::sqrt(s / n));
  }
  for (double s : mode_accel_sq_) {
    t.mode_accel_rms.push_back(std::sqrt(s / n));
  }
  t.tracking_rms = std::sqrt(track_sq_ / n);
  t.commands_received = commands_;
  return t;
}

}  // namespace midaas::plant::node
