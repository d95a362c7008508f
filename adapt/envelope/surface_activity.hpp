#pragma once
// Surface activity a static output feedback adds in turbulence and sensor noise (ALGORITHM.md
// section 10). The design model (airframe + actuators, no SAS) is closed with u = -G (y + n),
// augmented with the disturbance shaping filter, and one Lyapunov equation
// A_a P + P A_a' + B_a W B_a' = 0 gives the stationary covariance. In that loop only G drives the
// actuators, so the RMS of each actuator's deflection and rate state is exactly what G adds.
// White sensor noise through a static gain has a finite RMS only behind the actuator dynamics:
// the actuator states, never the command.
//
// The rigid body is left out: its invariant subspace carries no actuator state (an actuator is
// driven by its command alone), and G keeps it out of the blends (L C V = 0), so the stationary
// covariance is taken on the non-rigid quotient (W' A W, W' B, C W), as the LQR does. A model
// whose integrators or unstable rigid modes would make the full covariance infinite is judged
// the same way.

#include <Eigen/Dense>

#include <string>
#include <vector>

#include "adapt/lti/activity_model.hpp"
#include "adapt/lti/state_space.hpp"
#include "adapt/synthesis/model/rigid_body.hpp"
#include "adapt/synthesis/verdict/verdict.hpp"
#include "platform/core/result.hpp"

namespace midaas::envelope {

// The fixed parts of the activity loop in the non-rigid coordinates (rigid body out, filter
// states in). With the feedback M = (I + G D)^-1 G the loop is
//   x' = (A - Bu M C) x + (Bw - Bu M Z) [xi; n],  [xi; n] white with `intensity`,
// and each surface's deflection and rate are two rows of `actuator_rows`.
struct ActivityQuotient {
  Eigen::MatrixXd A, Bu, C, Bw, Z, D;
  Eigen::VectorXd intensity;
  Eigen::MatrixXd actuator_rows;   // surface k: rows 2k (deflection), 2k + 1 (rate)
  Eigen::Index filter_states = 0;  // the last states: the shaping filter, which G does not drive
  Result<Eigen::MatrixXd> feedback(
      const Eigen::MatrixXd& G) const;  // M; fails for I + G D singular
};

// Everything of one model that does not change with G: built once, evaluated per candidate.
class SurfaceActivity {
 public:
  // sys: continuous model; disturbances: its Bw/Dw (may be empty); activity: what it declares
  // (needs actuator states; the filter and the noise are each optional).
  static Result<SurfaceActivity> create(const lti::StateSpace& sys,
                                        const lti::Disturbances& disturbances,
                                        const lti::ActivityModel& activity, double rigid_max_rad_s);

  // Per surface (inputs with actuator states, in input order): RMS deflection and rate with G.
  // Fails when the non-rigid closed loop is not stable (the RMS is unbounded).
  Result<std::vector<synthesis::SurfaceActivityFigure>> evaluate(const Eigen::MatrixXd& G) const;

  const ActivityQuotient& quotient() const { return q_; }
  // The figures from the variances of quotient().actuator_rows (any path to the covariance).
  Result<std::vector<synthesis::SurfaceActivityFigure>> figures(
      const Eigen::VectorXd& variances) const;

 private:
  ActivityQuotient q_;
  std::vector<std::string> surfaces_;
  Eigen::MatrixXd limits_;  // per surface: position, rate authority
};

// Worst share of authority used at the given multiple of sigma (3 sigma by default) over every
// surface, position and rate, and the name of that bound ("stabilator_cmd rate").
struct ActivityMargin {
  double worst_share = 0.0;
  std::string binding;
};
ActivityMargin activity_share(const std::vector<synthesis::SurfaceActivityFigure>& figures,
                              double sigmas);

}  // namespace midaas::envelope
