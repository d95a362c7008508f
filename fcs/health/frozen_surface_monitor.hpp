#pragma once
// Frozen-surface detection. A healthy actuator follows its command like its nominal model (second
// order, natural frequency actuator_bandwidth_rad_s, damping actuator_damping); the monitor runs
// that model, discretised exactly at the loop step, on the commands the loop sent, and compares
// the model's position and rate with the measured ones. When both disagree beyond their
// thresholds for frozen_window_s without a break, the surface is declared frozen (latched until
// reset(): a resynthesis or the operator brings it back). Requiring both keeps a command step
// (large rate error, small position error) or a slow drift (the reverse) from raising it.
// A measurement that matches the model's state of up to frozen_feedback_lag_s earlier agrees:
// an ECU samples on its own clock, and a frame a step late from a surface moving at its rate
// limit is 7 mrad off the model's newest state (a healthy aileron was latched frozen so over
// vcan). A frozen surface stays away from every recent state: detection takes at most that
// lag longer.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fcs/config/dimensions.hpp"
#include "fcs/config/fcs_config.hpp"

namespace midaas::fcs {

class FrozenSurfaceMonitor {
 public:
  void configure(const HealthConfig& config, double dt_s);

  // Once per step: `sent` is the command sent on the previous step, the measurements are the
  // newest feedback (taken after `sent` acted for one step). fresh[i] false: no new measurement
  // this step (a lost frame): the surface's counter neither grows nor resets.
  void update(const std::array<double, kSurfaces>& sent,
              const std::array<double, kSurfaces>& measured_position,
              const std::array<double, kSurfaces>& measured_rate,
              const std::array<bool, kSurfaces>& fresh);

  void reset(std::size_t surface) {
    frozen_[surface] = false;
    count_[surface] = 0;
  }
  bool frozen(std::size_t surface) const { return frozen_[surface]; }

 private:
  static constexpr std::size_t kHistory = kMaxFeedbackLagSteps + 1;
  // Whether surface i's measurement is off the model's state `lag` steps back, in both position
  // and rate.
  bool disagrees(std::size_t i, std::size_t lag, double position, double rate) const;

  double pos_threshold_ = 0.0;
  double rate_threshold_ = 0.0;
  std::uint32_t window_steps_ = 1;
  std::size_t lag_steps_ = 0;
  // x_{k+1} = phi x_k + gamma u_k for x = (position, rate).
  double phi_[2][2] = {{1.0, 0.0}, {0.0, 1.0}};
  double gamma_[2] = {0.0, 0.0};
  bool primed_ = false;
  // The model's states of the last kHistory steps, a ring with the newest at newest_.
  std::array<std::array<double, kSurfaces>, kHistory> model_pos_{};
  std::array<std::array<double, kSurfaces>, kHistory> model_rate_{};
  std::size_t newest_ = 0;
  std::array<std::uint32_t, kSurfaces> count_{};
  std::array<bool, kSurfaces> frozen_{};
};

}  // namespace midaas::fcs
