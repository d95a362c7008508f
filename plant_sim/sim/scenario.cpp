#include "plant_sim/sim/scenario.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "plant_sim/aircraft/json_reader.hpp"
#include "plant_sim/aircraft/try.hpp"

namespace midaas::plant {

using detail::check_positive;
using detail::check_range;
using detail::JsonReader;

namespace {

const std::set<std::string> kTopLevel = {
    "description", "aircraft",   "configuration", "condition",    "damage", "seed",  "rate_hz",
    "substeps",    "excitation", "turbulence",    "sensor_noise", "pilot",  "events"};

Result<Surface> surface_of(const JsonReader& r, const std::string& key) {
  PLANT_TRY(s, r.text(key));
  Surface out{};
  if (!surface_from_name(s, out))
    return r.error(key, "unknown surface \"" + s + "\" (stabilator, aileron, rudder)");
  return out;
}

Result<DamageSpec> damage_of(const JsonReader& r, const std::string& key) {
  PLANT_TRY(text, r.text(key));
  auto d = parse_damage(text);
  if (!d)
    return r.error(
        key, "expected none, left:LOSS or right:LOSS with LOSS in (0, 0.8], got \"" + text + "\"");
  return d;
}

Result<PilotSegment> parse_segment(const JsonReader& r) {
  PilotSegment s;
  PLANT_TRY(type, r.text("type"));
  PLANT_TRY(axis, r.text("axis"));
  if (type == "tracking") {
    s.type = PilotSegment::Type::tracking;
  } else if (type == "doublet") {
    s.type = PilotSegment::Type::doublet;
  } else if (type == "sweep") {
    s.type = PilotSegment::Type::sweep;
  } else if (type == "step") {
    s.type = PilotSegment::Type::step;
  } else {
    return r.error("type",
                   "unknown pilot segment \"" + type + "\" (tracking, doublet, sweep, step)");
  }
  if (axis == "pitch") {
    s.axis = PilotAxis::pitch;
  } else if (axis == "roll") {
    s.axis = PilotAxis::roll;
  } else if (axis == "yaw") {
    s.axis = PilotAxis::yaw;
  } else {
    return r.error("axis", "unknown axis \"" + axis + "\" (pitch, roll, yaw)");
  }
  PLANT_TRY(start, r.number("start_s", 0.0));
  PLANT_CHECK(check_range(r, "start_s", start, 0.0, 1e6));
  PLANT_TRY(amp, r.number("amplitude_rad"));
  PLANT_CHECK(check_range(r, "amplitude_rad", amp, -0.5, 0.5));
  s.start_s = start;
  s.amplitude = amp;
  if (s.type == PilotSegment::Type::doublet) {
    PLANT_TRY(hp, r.number("half_period_s", 0.5));
    // Below a millisecond the doublet ends before it starts (start + 2 hp rounds to start).
    PLANT_CHECK(check_range(r, "half_period_s", hp, 1e-3, 1e4));
    s.half_period_s = hp;
    s.end_s = start + 2 * hp;
  } else {
    PLANT_TRY(end, r.number("end_s"));
    if (!(end > start))
      return r.error("end_s", "must be after start_s");
    s.end_s = end;
  }
  if (s.type == PilotSegment::Type::tracking) {
    PLANT_TRY(hmin, r.number("hold_min_s", 1.0));
    PLANT_TRY(hmax, r.number("hold_max_s", 3.0));
    PLANT_CHECK(check_range(r, "hold_min_s", hmin, 0.05, 1e4));
    PLANT_CHECK(check_range(r, "hold_max_s", hmax, hmin, 1e4));
    s.hold_min_s = hmin;
    s.hold_max_s = hmax;
  }
  if (s.type == PilotSegment::Type::sweep) {
    PLANT_TRY(f0, r.number("f0_hz"));
    PLANT_TRY(f1, r.number("f1_hz"));
    PLANT_CHECK(check_range(r, "f0_hz", f0, 0.0, 125.0));
    PLANT_CHECK(check_range(r, "f1_hz", f1, 0.0, 125.0));
    s.f0_hz = f0;
    s.f1_hz = f1;
  }
  return s;
}

Result<ScenarioEvent> parse_event(const JsonReader& r) {
  ScenarioEvent e;
  e.field = r.path();
  PLANT_TRY(t, r.number("time_s"));
  PLANT_CHECK(check_range(r, "time_s", t, 0.0, 1e6));
  e.time_s = t;
  PLANT_TRY(type, r.text("type"));
  using T = ScenarioEvent::Type;
  const std::map<std::string, T> types = {{"freeze_surface", T::freeze_surface},
                                          {"float_surface", T::float_surface},
                                          {"release_surface", T::release_surface},
                                          {"sensor_dropout", T::sensor_dropout},
                                          {"sensor_stuck", T::sensor_stuck},
                                          {"sensor_nan", T::sensor_nan},
                                          {"sensor_bias", T::sensor_bias},
                                          {"sensor_restore", T::sensor_restore},
                                          {"configuration", T::configuration},
                                          {"condition", T::condition},
                                          {"damage", T::damage}};
  const auto it = types.find(type);
  if (it == types.end()) {
    std::string known;
    for (const auto& [k, v] : types)
      known += (known.empty() ? "" : ", ") + k;
    return r.error("type", "unknown event \"" + type + "\" (" + known + ")");
  }
  e.type = it->second;
  switch (e.type) {
    case T::freeze_surface:
    case T::float_surface:
    case T::release_surface: {
      PLANT_TRY(s, surface_of(r, "surface"));
      e.surface = s;
      if (e.type == T::freeze_surface && r.has("position_rad")) {
        PLANT_TRY(p, r.number("position_rad"));
        PLANT_CHECK(check_range(r, "position_rad", p, -0.6, 0.6));
        e.value = p;
      }
      break;
    }
    case T::sensor_dropout:
    case T::sensor_stuck:
    case T::sensor_nan:
    case T::sensor_bias:
    case T::sensor_restore: {
      PLANT_TRY(ch, r.text("channel"));
      e.channel = ch;
      // A bias needs its offset; a stuck channel holds its current value unless told one.
      if (e.type == T::sensor_bias || (e.type == T::sensor_stuck && r.has("value"))) {
        PLANT_TRY(v, r.number("value"));
        e.value = v;
      }
      break;
    }
    case T::configuration: {
      PLANT_TRY(c, r.text("configuration"));
      e.configuration = c;
      break;
    }
    case T::condition: {
      // A named condition of the aircraft, or one of the event's own (a q-bar ramp).
      if (r.has("condition")) {
        PLANT_TRY(c, r.text("condition"));
        e.condition.name = c;
        break;
      }
      PLANT_TRY(h, r.number("altitude_m"));
      PLANT_CHECK(check_range(r, "altitude_m", h, -500.0, 20000.0));
      PLANT_TRY(m, r.number("mach"));
      PLANT_CHECK(check_range(r, "mach", m, 0.05, 2.0));
      // Named by its field as well, so two events close enough to print alike stay apart.
      char name[48];
      std::snprintf(name, sizeof name, "%.0f m M %.3f", h, m);
      e.condition = {std::string(name) + " (" + e.field + ")", "", h, m};
      break;
    }
    case T::damage: {
      PLANT_TRY(d, damage_of(r, "damage"));
      e.damage = d;
      break;
    }
  }
  return e;
}

}  // namespace

Result<Scenario> parse_scenario(const std::string& json_text, const std::string& source) {
  PLANT_TRY(doc, detail::parse_json_text(json_text, source));
  const JsonReader root(doc, source, "");
  if (!doc.is_object())
    return root.error("a scenario must be a JSON object");
  PLANT_TRY(keys, root.keys());
  for (const auto& k : keys) {
    if (!kTopLevel.count(k))
      return root.error(k, "unknown field");
  }
  Scenario s;
  s.source = source;
  PLANT_TRY(cfg, root.text("configuration", ""));
  PLANT_TRY(cond, root.text("condition", ""));
  s.configuration = cfg;
  s.condition = cond;
  if (root.has("damage")) {
    PLANT_TRY(d, damage_of(root, "damage"));
    s.damage = d;
  }
  PLANT_TRY(seed, root.number("seed", 1.0));
  if (!(seed >= 0 && seed < 9.007199254740992e15 &&
        seed == static_cast<double>(static_cast<std::uint64_t>(seed)))) {
    return root.error("seed", "must be a non-negative integer");
  }
  s.options.seed = static_cast<std::uint64_t>(seed);
  PLANT_TRY(rate, root.number("rate_hz", 250.0));
  PLANT_CHECK(check_range(root, "rate_hz", rate, 10.0, 10000.0));
  s.options.rate_hz = rate;
  PLANT_TRY(sub, root.number("substeps", 4.0));
  PLANT_CHECK(check_range(root, "substeps", sub, 1.0, 1000.0));
  if (sub != static_cast<double>(static_cast<int>(sub)))
    return root.error("substeps", "must be an integer");
  s.options.substeps = static_cast<int>(sub);

  if (root.has("excitation")) {
    PLANT_TRY(ex, root.object("excitation"));
    PLANT_TRY(rms, ex.number("rms_rad"));
    PLANT_CHECK(check_range(ex, "rms_rad", rms, 0.0, 0.1));
    PLANT_TRY(bw, ex.number("bandwidth_hz", 25.0));
    PLANT_CHECK(check_range(ex, "bandwidth_hz", bw, 0.1, 0.45 * rate));
    PLANT_TRY(start, ex.number("start_s", 0.0));
    PLANT_TRY(end, ex.number("end_s", 1e300));
    if (!(end > start))
      return ex.error("end_s", "must be after start_s");
    s.excitation.rms_rad = rms;
    s.excitation.bandwidth_hz = bw;
    s.excitation_start_s = start;
    s.excitation_end_s = end;
    if (ex.has("surfaces")) {
      PLANT_TRY(list, ex.array("surfaces"));
      s.excitation.surfaces = {false, false, false};
      for (const auto& item : list) {
        if (!item.node().is_string())
          return item.error("must be a surface name");
        const std::string n = item.node().get<std::string>();
        if (n == "stabilator") {
          s.excitation.surfaces[0] = true;
        } else if (n == "aileron") {
          s.excitation.surfaces[1] = true;
        } else if (n == "rudder") {
          s.excitation.surfaces[2] = true;
        } else {
          return item.error("unknown surface \"" + n + "\" (stabilator, aileron, rudder)");
        }
      }
    }
  }
  if (root.has("turbulence")) {
    PLANT_TRY(tu, root.object("turbulence"));
    PLANT_TRY(sigma, tu.number("sigma_m_s"));
    PLANT_CHECK(check_range(tu, "sigma_m_s", sigma, 0.0, 20.0));
    PLANT_TRY(L, tu.number("scale_length_m", 533.4));
    PLANT_CHECK(check_range(tu, "scale_length_m", L, 1.0, 10000.0));
    s.turbulence = {sigma, L};
  }
  if (root.has("sensor_noise")) {
    PLANT_TRY(sn, root.object("sensor_noise"));
    PLANT_TRY(nr, sn.number("rate_rad_s", 0.0));
    PLANT_TRY(nv, sn.number("velocity_m_s", 0.0));
    PLANT_TRY(na, sn.number("accel_m_s2", 0.0));
    PLANT_TRY(br, sn.number("rate_bias_rad_s", 0.0));
    PLANT_TRY(bv, sn.number("velocity_bias_m_s", 0.0));
    PLANT_TRY(ba, sn.number("accel_bias_m_s2", 0.0));
    PLANT_CHECK(check_range(sn, "rate_rad_s", nr, 0.0, 1.0));
    PLANT_CHECK(check_range(sn, "velocity_m_s", nv, 0.0, 10.0));
    PLANT_CHECK(check_range(sn, "accel_m_s2", na, 0.0, 50.0));
    s.noise_rate = nr, s.noise_velocity = nv, s.noise_accel = na;
    s.bias_rate = br, s.bias_velocity = bv, s.bias_accel = ba;
    if (sn.has("channels")) {
      PLANT_TRY(chs, sn.object("channels"));
      PLANT_TRY(names, chs.keys());
      for (const auto& n : names) {
        PLANT_TRY(c, chs.object(n));
        PLANT_TRY(sigma, c.number("sigma", 0.0));
        PLANT_CHECK(check_range(c, "sigma", sigma, 0.0, 50.0));
        PLANT_TRY(bias, c.number("bias", 0.0));
        s.channel_noise[n] = {sigma, bias};
      }
    }
  }
  if (root.has("pilot")) {
    PLANT_TRY(segs, root.array("pilot"));
    for (const auto& seg : segs) {
      PLANT_TRY(p, parse_segment(seg));
      s.pilot.push_back(p);
    }
  }
  if (root.has("events")) {
    PLANT_TRY(evs, root.array("events"));
    for (const auto& ev : evs) {
      PLANT_TRY(e, parse_event(ev));
      s.events.push_back(e);
    }
  }
  std::stable_sort(
      s.events.begin(), s.events.end(),
      [](const ScenarioEvent& a, const ScenarioEvent& b) { return a.time_s < b.time_s; });
  return s;
}

Result<Scenario> load_scenario(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    return make_error(file.string(), "cannot open scenario file");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_scenario(s.str(), file.string());
}

Result<ScenarioRunner> ScenarioRunner::create(const AircraftConfig& aircraft,
                                              const Scenario& scenario,
                                              const std::string& configuration,
                                              const std::string& condition) {
  const std::string cfg = configuration.empty() ? scenario.configuration : configuration;
  const std::string cond = condition.empty() ? scenario.condition : condition;
  auto base = build_aircraft(aircraft, cfg, cond, scenario.damage);
  if (!base)
    return make_error(scenario.source, base.error().message);
  PLANT_TRY(sim, Simulator::create(*base, scenario.options));
  ScenarioRunner run(std::move(sim), scenario);
  // Every model a configuration, condition or damage event switches to is built now, not
  // mid-run; a condition of the scenario's own joins a copy of the aircraft's under its field.
  AircraftConfig with_events = aircraft;
  std::string current_cfg = base->configuration, current_cond = base->condition;
  DamageSpec current_damage = scenario.damage;
  using T = ScenarioEvent::Type;
  for (const ScenarioEvent& e : scenario.events) {
    int model = -1, channel = -1;
    if (e.type == T::configuration || e.type == T::condition || e.type == T::damage) {
      if (e.type == T::configuration)
        current_cfg = e.configuration;
      if (e.type == T::condition) {
        current_cond = e.condition.name;
        if (e.condition.mach > 0.0)
          with_events.conditions.push_back(e.condition);
      }
      if (e.type == T::damage)
        current_damage = e.damage;
      auto m = build_aircraft(with_events, current_cfg, current_cond, current_damage);
      if (!m)
        return make_error(scenario.source + ": " + e.field, m.error().message);
      PLANT_TRY(index, run.sim_.add_model(*m));
      model = index;
    }
    if (!e.channel.empty() && e.channel != "all") {
      channel = base->output_index(e.channel);
      if (channel < 0) {
        return make_error(scenario.source + ": " + e.field + ".channel",
                          "no sensor channel \"" + e.channel + "\" (e.g. cg_q, wingtip_l_az)");
      }
    }
    run.event_model_.push_back(model);
    run.event_channel_.push_back(channel);
  }
  // Sensor noise and bias by quantity, then per-channel overrides.
  const auto p = base->continuous.outputs();
  Eigen::VectorXd sigma(p), bias(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    const int q = base->channels[static_cast<std::size_t>(i)].quantity_index;
    sigma(i) =
        q < 3 ? scenario.noise_rate : (q < 6 ? scenario.noise_velocity : scenario.noise_accel);
    bias(i) = q < 3 ? scenario.bias_rate : (q < 6 ? scenario.bias_velocity : scenario.bias_accel);
  }
  for (const auto& [name, noise] : scenario.channel_noise) {
    const int i = base->output_index(name);
    if (i < 0) {
      return make_error(scenario.source + ": sensor_noise.channels." + name,
                        "no sensor channel with that name");
    }
    sigma(i) = noise.sigma;
    bias(i) = noise.bias;
  }
  run.sim_.set_sensor_noise(sigma, bias);
  auto st = run.sim_.set_turbulence(scenario.turbulence);
  if (!st)
    return make_error(scenario.source + ": turbulence", st.error().message);
  auto ex = run.sim_.set_excitation(scenario.excitation);
  if (!ex)
    return make_error(scenario.source + ": excitation", ex.error().message);
  run.pilot_ = PilotTask(scenario.pilot, scenario.options.seed);
  return run;
}

void ScenarioRunner::apply(const ScenarioEvent& e) {
  using T = ScenarioEvent::Type;
  const std::size_t k = next_event_;
  const int channel = event_channel_[k];
  auto each_channel = [&](SensorFault f, std::optional<double> v) {
    if (channel >= 0) {
      sim_.set_sensor_fault(channel, f, v);
    } else {
      for (Eigen::Index i = 0; i < sim_.frame().values.size(); ++i) {
        sim_.set_sensor_fault(static_cast<int>(i), f, v);
      }
    }
  };
  switch (e.type) {
    case T::freeze_surface:
      sim_.freeze_surface(e.surface, e.value);
      break;
    case T::float_surface:
      sim_.float_surface(e.surface);
      break;
    case T::release_surface:
      sim_.release_surface(e.surface);
      break;
    case T::sensor_dropout:
      each_channel(SensorFault::dropout, std::nullopt);
      break;
    case T::sensor_stuck:
      each_channel(SensorFault::stuck, e.value);
      break;
    case T::sensor_nan:
      each_channel(SensorFault::nan, std::nullopt);
      break;
    case T::sensor_bias:
      each_channel(SensorFault::bias, e.value);
      break;
    case T::sensor_restore:
      each_channel(SensorFault::none, std::nullopt);
      break;
    case T::configuration:
    case T::condition:
    case T::damage:
      (void)sim_.switch_model(event_model_[k]);
      break;
  }
}

const SensorFrame& ScenarioRunner::step(const Commands& extra) {
  const double t = sim_.time();
  while (next_event_ < scenario_.events.size() &&
         scenario_.events[next_event_].time_s <= t + 1e-9) {
    apply(scenario_.events[next_event_]);
    ++next_event_;
  }
  sim_.enable_excitation(t >= scenario_.excitation_start_s && t < scenario_.excitation_end_s);
  last_pilot_ = PilotTask::to_commands(pilot_.sample(t));
  Commands c = extra;
  for (int s = 0; s < kSurfaceCount; ++s) {
    c.surface[static_cast<std::size_t>(s)] += last_pilot_.surface[static_cast<std::size_t>(s)];
  }
  return sim_.step(c);
}

}  // namespace midaas::plant
