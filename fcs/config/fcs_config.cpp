#include "fcs/config/fcs_config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace midaas::fcs {
namespace {

using nlohmann::json;

// Reads optional keys of one JSON object, remembering the first error with its full key path.
class Reader {
 public:
  Reader(const json& node, std::string path, std::string* error)
      : node_(node), path_(std::move(path)), error_(error) {}

  Reader child(const char* key) const {
    static const json kEmpty = json::object();
    const std::string path = path_ + "." + key;
    if (!node_.contains(key)) {
      return Reader(kEmpty, path, error_);
    }
    const json& sub = node_.at(key);
    if (!sub.is_object()) {
      fail(path, "must be an object");
      return Reader(kEmpty, path, error_);
    }
    return Reader(sub, path, error_);
  }

  void number(const char* key, double& out, double lo, double hi) const {
    if (!node_.contains(key)) {
      return;
    }
    const json& v = node_.at(key);
    if (!v.is_number()) {
      fail(path_ + "." + key, "must be a number");
      return;
    }
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi) {
      std::ostringstream what;
      what << "is " << x << ", must be in [" << lo << ", " << hi << "]";
      fail(path_ + "." + key, what.str());
      return;
    }
    out = x;
  }

  template <class Int>
  void integer(const char* key, Int& out, long long lo, long long hi) const {
    if (!node_.contains(key)) {
      return;
    }
    const json& v = node_.at(key);
    if (!v.is_number_integer()) {
      fail(path_ + "." + key, "must be an integer");
      return;
    }
    // An unsigned beyond long long would wrap to a negative that may pass the range check.
    const bool too_big =
        v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi);
    const long long x = too_big ? hi : v.get<long long>();
    if (too_big || x < lo || x > hi) {
      fail(path_ + "." + key, "is " + v.dump() + ", must be in [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "]");
      return;
    }
    out = static_cast<Int>(x);
  }

  void boolean(const char* key, bool& out) const {
    if (!node_.contains(key)) {
      return;
    }
    if (!node_.at(key).is_boolean()) {
      fail(path_ + "." + key, "must be true or false");
      return;
    }
    out = node_.at(key).get<bool>();
  }

  void text(const char* key, std::string& out) const {
    if (!node_.contains(key)) {
      return;
    }
    if (!node_.at(key).is_string()) {
      fail(path_ + "." + key, "must be a string");
      return;
    }
    out = node_.at(key).get<std::string>();
  }

  void texts(const char* key, std::vector<std::string>& out) const {
    if (!node_.contains(key)) {
      return;
    }
    const json& v = node_.at(key);
    if (!v.is_array() ||
        !std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_string(); })) {
      fail(path_ + "." + key, "must be an array of strings");
      return;
    }
    out = v.get<std::vector<std::string>>();
  }

  void fail(const std::string& path, const std::string& what) const {
    if (error_->empty()) {
      *error_ = path + " " + what;
    }
  }

 private:
  const json& node_;
  std::string path_;
  std::string* error_;
};

constexpr double kBig = 1.0e9;

void read_axis(const Reader& r, PiAxisConfig& a) {
  r.number("stick_to_rate", a.stick_to_rate, -kBig, kBig);
  r.number("stick_to_surface", a.stick_to_surface, -kBig, kBig);
  r.number("kp", a.kp, -kBig, kBig);
  r.number("ki", a.ki, -kBig, kBig);
}

void read_config(const Reader& root, FcsConfig& c) {
  const Reader loop = root.child("loop");
  loop.number("period_s", c.loop.period_s, 1.0e-4, 1.0);
  loop.integer("cpu", c.loop.cpu, -1, 1023);
  loop.integer("priority", c.loop.priority, 1, 99);
  loop.integer("sensor_count", c.loop.sensor_count, 1, static_cast<long long>(kMaxSensors));
  loop.boolean("allow_non_rt", c.loop.allow_non_rt);

  const Reader sas = root.child("sas");
  SasConfig& s = c.sas;
  sas.boolean("enabled", s.enabled);
  const long long last = static_cast<long long>(c.loop.sensor_count) - 1;
  sas.integer("roll_rate_channel", s.roll_rate_channel, 0, last);
  sas.integer("pitch_rate_channel", s.pitch_rate_channel, 0, last);
  sas.integer("yaw_rate_channel", s.yaw_rate_channel, 0, last);
  sas.integer("speed_channel", s.speed_channel, 0, last);
  // A default channel is checked too: a smaller sensor_count alone must not leave it outside.
  for (const auto& [key, channel] : {std::pair{"roll_rate_channel", s.roll_rate_channel},
                                     std::pair{"pitch_rate_channel", s.pitch_rate_channel},
                                     std::pair{"yaw_rate_channel", s.yaw_rate_channel},
                                     std::pair{"speed_channel", s.speed_channel}}) {
    if (static_cast<long long>(channel) > last) {
      root.fail(std::string("sas.") + key, "is " + std::to_string(channel) +
                                               ", beyond loop.sensor_count " +
                                               std::to_string(c.loop.sensor_count));
    }
  }
  read_axis(sas.child("roll"), s.roll);
  read_axis(sas.child("pitch"), s.pitch);
  const Reader yaw = sas.child("yaw");
  yaw.number("damper_gain", s.yaw_damper_gain, -kBig, kBig);
  yaw.number("washout_tau_s", s.yaw_washout_tau_s, 1.0e-3, 1.0e3);
  yaw.number("stick_to_surface", s.rudder_stick_to_surface, -kBig, kBig);
  const Reader thr = sas.child("auto_throttle");
  thr.boolean("enabled", s.auto_throttle);
  thr.number("speed_ref", s.speed_ref, -kBig, kBig);
  thr.number("kp", s.throttle_kp, -kBig, kBig);
  thr.number("ki", s.throttle_ki, -kBig, kBig);
  thr.number("trim", s.throttle_trim, -kBig, kBig);

  const Reader limits = root.child("limits");
  for (std::size_t i = 0; i < kInputs; ++i) {
    const Reader l = limits.child(kInputNames[i]);
    InputLimit& lim = c.limits[i];
    l.number("min", lim.min, -kBig, kBig);
    l.number("max", lim.max, -kBig, kBig);
    l.number("rate", lim.rate, 1.0e-9, kBig);
    if (lim.min >= lim.max) {
      root.fail(std::string("limits.") + kInputNames[i], "min must be below max");
    }
  }

  const Reader h = root.child("health");
  HealthConfig& hc = c.health;
  h.number("sensor_stale_s", hc.sensor_stale_s, 1.0e-5, 10.0);
  h.number("sensor_abs_limit", hc.sensor_abs_limit, 1.0e-9, kBig);
  h.number("sensor_stuck_s", hc.sensor_stuck_s, 0.0, 60.0);
  h.number("feedback_timeout_s", hc.feedback_timeout_s, 1.0e-5, 10.0);
  h.number("frozen_position_threshold", hc.frozen_position_threshold, 0.0, kBig);
  h.number("frozen_rate_threshold", hc.frozen_rate_threshold, 0.0, kBig);
  h.number("frozen_window_s", hc.frozen_window_s, 0.0, 10.0);
  h.number("frozen_feedback_lag_s", hc.frozen_feedback_lag_s, 0.0, 1.0);
  h.number("actuator_bandwidth_rad_s", hc.actuator_bandwidth_rad_s, 1.0e-3, 1.0e5);
  h.number("actuator_damping", hc.actuator_damping, 0.05, 10.0);
  h.boolean("sas_only_on_fault", hc.sas_only_on_fault);
  h.texts("sensor_consistency_models", hc.sensor_consistency_models);
  h.number("sensor_consistency_hz", hc.sensor_consistency_hz, 1.0e-3, 1.0e4);
  h.number("sensor_consistency_sigma", hc.sensor_consistency_sigma, 0.0, kBig);
  h.number("sensor_consistency_s", hc.sensor_consistency_s, 0.0, 10.0);
  if (steps_covering(hc.frozen_feedback_lag_s, c.loop.period_s) > kMaxFeedbackLagSteps) {
    root.fail("health.frozen_feedback_lag_s",
              "must be at most " + std::to_string(kMaxFeedbackLagSteps) + " loop periods");
  }
  if (hc.sensor_consistency_hz >= 0.5 / c.loop.period_s) {
    root.fail("health.sensor_consistency_hz", "must be below the loop's Nyquist frequency");
  }

  const Reader g = root.child("gains");
  g.number("fade_time_s", c.gains.fade_time_s, 0.0, 1000.0);
  g.text("gain_file", c.gains.gain_file);

  const Reader e = root.child("excitation");
  e.number("bandwidth_hz", c.excitation.bandwidth_hz, 0.1, 1.0e4);
  e.number("max_rms_rad", c.excitation.max_rms_rad, 0.0, 1.0);
  e.integer("seed", c.excitation.seed, 0, std::numeric_limits<long long>::max());

  const Reader t = root.child("transport");
  t.text("can_interface", c.transport.can_interface);
  t.integer("dds_domain", c.transport.dds_domain, 0, 232);
  t.text("telemetry_file", c.transport.telemetry_file);
}

}  // namespace

Result<FcsConfig> parse_fcs_config(const std::string& json_text, const std::string& where) {
  json doc = json::parse(json_text, nullptr, /*allow_exceptions=*/false, /*ignore_comments=*/true);
  if (doc.is_discarded()) {
    return make_error(where, "not valid JSON");
  }
  if (!doc.is_object()) {
    return make_error(where, "top level must be an object");
  }
  FcsConfig config;
  std::string error;
  read_config(Reader(doc, "", &error), config);
  if (!error.empty()) {
    // Paths are built as ".loop.period_s"; drop the leading dot.
    return make_error(where, error.front() == '.' ? error.substr(1) : error);
  }
  return config;
}

Result<FcsConfig> load_fcs_config(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    return make_error(file.string(), "cannot open config file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_fcs_config(text.str(), file.string());
}

}  // namespace midaas::fcs
