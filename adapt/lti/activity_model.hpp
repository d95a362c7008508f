#pragma once
// What a model file may declare so that the surface activity a feedback adds can be judged
// (ALGORITHM.md section 10): a shaping filter from unit white noise to the disturbance inputs
// (turbulence), white sensor noise, and which states are each surface's actuator deflection and
// deflection rate with the authority the surface has. Model-file variables (.mat and JSON):
//   disturbance_filter_A/_B/_C/_D   xf' = Af xf + Bf xi, w = Cf xf + Df xi, xi unit white noise
//                                   (E[xi(t) xi(s)'] = I delta(t - s)), w the q disturbances
//   sensor_noise                    p x 1: RMS of each sensor's white noise per sample ...
//   sensor_noise_rate_hz            ... at this sample rate (two-sided intensity sigma^2 / rate)
//   actuator_states                 m x 2: 1-based deflection and rate state of each input
//                                   (0 0: the input has no actuator, e.g. throttle)
//   actuator_limits                 m x 2: position authority (rad) and rate authority (rad/s)

#include <Eigen/Dense>

#include "adapt/lti/state_space.hpp"
#include "platform/core/result.hpp"

namespace midaas::lti {

struct ShapingFilter {
  Eigen::MatrixXd A, B, C, D;  // nf x nf, nf x r, q x nf, q x r
  bool empty() const { return C.rows() == 0 && D.rows() == 0 && A.rows() == 0; }
};

struct ActivityModel {
  ShapingFilter disturbance_filter;  // outputs: the model's disturbance inputs, in order
  Eigen::VectorXd sensor_noise;      // p, or empty: noise-free sensors
  double sensor_noise_rate_hz = 0.0;
  Eigen::MatrixXi actuator_states;  // m x 2, 0-based; -1: no actuator
  Eigen::MatrixXd actuator_limits;  // m x 2

  bool has_actuators() const { return actuator_states.rows() > 0; }
  // Two-sided intensity of each sensor's noise (sigma^2 / rate), p; zero when none declared.
  Eigen::VectorXd noise_intensity(Eigen::Index outputs) const;
};

// Checks the declaration against the model and its q disturbances: shapes, finite entries,
// state indices in range, positive limits, a noise rate with the noise. Names the variable.
Status validate(const ActivityModel& a, const StateSpace& sys, Eigen::Index disturbances,
                const std::string& where);

}  // namespace midaas::lti
