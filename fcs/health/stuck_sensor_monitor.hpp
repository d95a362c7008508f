#pragma once
// A channel whose value repeats exactly over sensor_stuck_s of new samples is stuck: real sensors
// carry noise, so an exact repeat that long is a held output (a latched converter, a unit that
// repeats one channel's last reading). The channel is flagged kStuck and zeroed like the
// validator's flags until its value moves again. Counted over new samples only: the same sample
// seen twice is the validator's staleness, not a stuck channel. Fixed size, no allocation.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fcs/config/dimensions.hpp"
#include "fcs/config/fcs_config.hpp"
#include "fcs/health/channel_flags.hpp"
#include "fcs/health/sensor_validator.hpp"

namespace midaas::fcs {

class StuckSensorMonitor {
 public:
  void configure(const HealthConfig& config, double period_s, std::size_t sensors) {
    repeats_limit_ = config.sensor_stuck_s > 0.0
                         ? static_cast<std::uint32_t>(std::ceil(config.sensor_stuck_s / period_s))
                         : 0;
    sensors_ = sensors;
  }

  // raw: this step's values; new_sample: not the sample of the previous step.
  void apply(const double* raw, bool new_sample, ValidatedSensors& out) {
    if (repeats_limit_ == 0)
      return;
    for (std::size_t i = 0; i < sensors_; ++i) {
      if (new_sample) {
        repeats_[i] = raw[i] == last_[i] ? repeats_[i] + 1 : 0;
        last_[i] = raw[i];
      }
      if (repeats_[i] < repeats_limit_)
        continue;
      if (out.flags[i] == 0)
        ++out.flagged;
      out.flags[i] |= sensor_flag::kStuck;
      out.usable[i] = false;
      out.y[i] = 0.0;
    }
  }

 private:
  std::array<double, kMaxSensors> last_{};
  std::array<std::uint32_t, kMaxSensors> repeats_{};
  std::uint32_t repeats_limit_ = 0;  // 0: off
  std::size_t sensors_ = 0;
};

}  // namespace midaas::fcs
