// The flight computer's config (fcs/config): parse_fcs_config on JSON text.
#include <cmath>

#include "fcs/config/fcs_config.hpp"
#include "tests/fuzz/input_targets.hpp"
#include "tests/fuzz/loader_verdict.hpp"

namespace midaas::test {
namespace {

// What the loop relies on without checking again (fcs/config/fcs.json documents the ranges).
std::string check_config(const fcs::FcsConfig& c) {
  const fcs::SasConfig& s = c.sas;
  for (std::size_t channel :
       {s.roll_rate_channel, s.pitch_rate_channel, s.yaw_rate_channel, s.speed_channel}) {
    if (channel >= c.loop.sensor_count)
      return "SAS channel " + std::to_string(channel) + " beyond sensor_count " +
             std::to_string(c.loop.sensor_count);
  }
  if (c.loop.sensor_count < 1 || c.loop.sensor_count > fcs::kMaxSensors)
    return "sensor_count out of range";
  if (!(c.loop.period_s >= 1e-4 && c.loop.period_s <= 1.0))
    return "period_s out of range";
  for (const fcs::InputLimit& l : c.limits) {
    if (!std::isfinite(l.min) || !std::isfinite(l.max) || !(l.min < l.max) || !(l.rate > 0.0))
      return "an input limit is not finite with min < max and rate > 0";
  }
  for (double v : {s.roll.kp, s.roll.ki, s.pitch.kp, s.pitch.ki, s.yaw_damper_gain,
                   s.yaw_washout_tau_s, s.throttle_kp, s.throttle_ki, c.gains.fade_time_s,
                   c.health.sensor_stale_s, c.health.feedback_timeout_s}) {
    if (!std::isfinite(v))
      return "a gain or time is not finite";
  }
  return "";
}

}  // namespace

std::string fuzz_fcs_config(const std::uint8_t* data, std::size_t size) {
  return judge_text(data, size, "fcs.json", fcs::parse_fcs_config, check_config);
}

}  // namespace midaas::test
