#pragma once
// Position and rate limits per model input, applied to the final command u each step. Reports
// which limit is active so the SAS integrators can stop winding up against it.

#include <algorithm>
#include <array>
#include <cstddef>

#include "fcs/config/dimensions.hpp"
#include "fcs/config/fcs_config.hpp"
#include "fcs/sas/pi_loop.hpp"

namespace midaas::fcs {

class InputLimiter {
 public:
  void configure(const std::array<InputLimit, kInputs>& limits, double dt_s) {
    limits_ = limits;
    dt_ = dt_s;
    reset({});
  }
  // Sets the previous command (the rate limit's memory), e.g. to trim at engagement.
  void reset(const std::array<double, kInputs>& previous) {
    for (std::size_t i = 0; i < kInputs; ++i) {
      prev_[i] = std::clamp(previous[i], limits_[i].min, limits_[i].max);
    }
    delivered_ = prev_;
    sat_.fill(Saturation::kNone);
  }

  // Limits `u` in place and records saturation per input.
  void apply(std::array<double, kInputs>& u) {
    for (std::size_t i = 0; i < kInputs; ++i) {
      const InputLimit& l = limits_[i];
      const double max_step = l.rate * dt_;
      double v = u[i];
      Saturation s = Saturation::kNone;
      if (v > prev_[i] + max_step) {
        v = prev_[i] + max_step;
        s = Saturation::kUpper;
      } else if (v < prev_[i] - max_step) {
        v = prev_[i] - max_step;
        s = Saturation::kLower;
      }
      if (v >= l.max) {
        v = l.max;
        s = Saturation::kUpper;
      } else if (v <= l.min) {
        v = l.min;
        s = Saturation::kLower;
      }
      u[i] = v;
      prev_[i] = v;
      sat_[i] = s;
    }
  }

  // After the send. A command that never left (bus off, link down) is not what the actuators
  // hold: the rate limit counts from the last one that did, so the first command after an
  // outage is within one rate step of it, not a jump by everything computed meanwhile.
  void sent(bool delivered) {
    if (delivered) {
      delivered_ = prev_;
    } else {
      prev_ = delivered_;
    }
  }

  const std::array<Saturation, kInputs>& saturation() const { return sat_; }
  // The rate limit's memory: after sent(), the last command that left.
  const std::array<double, kInputs>& previous() const { return prev_; }

 private:
  std::array<InputLimit, kInputs> limits_{};
  std::array<double, kInputs> prev_{};
  std::array<double, kInputs> delivered_{};
  std::array<Saturation, kInputs> sat_{};
  double dt_ = 0.0;
};

}  // namespace midaas::fcs
