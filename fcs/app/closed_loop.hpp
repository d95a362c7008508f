#pragma once
// The loop's linear laws as matrices, to judge closed-loop stability on a truth model the way
// the loop really runs: the SAS of StabilityAugmentation (every sensor valid, stick centred, no
// limit active, washout primed) as a discrete state space on the sensor vector, closed together
// with a MIDAAS G around the plant discretised by ZOH at the loop step (lockstep timing: the
// command computed from frame k acts over frame k). Composition-root code: it allocates.

#include <Eigen/Dense>
#include <complex>
#include <cstddef>
#include <string>
#include <vector>

#include "adapt/lti/state_space.hpp"
#include "fcs/config/fcs_config.hpp"
#include "platform/core/result.hpp"

namespace midaas::fcs {

// z+ = A z + B y, u = C z + D y; u has kInputs rows (the throttle row is the increment about
// trim); states: roll, pitch and speed integrators, previous yaw rate, previous washout output.
struct SasLinearModel {
  Eigen::MatrixXd A, B, C, D;
};
SasLinearModel sas_linear_model(const SasConfig& config, double dt_s, std::size_t sensors);

struct ClosedLoopVerdict {
  std::vector<std::complex<double>> poles;  // discrete closed-loop eigenvalues
  double spectral_radius = 0.0;             // max |z| over the poles that are not neutral
  int neutral = 0;                          // poles at z = 1 (pure integrators: attitude)
  bool stable = false;                      // every other pole strictly inside the unit circle
  std::string reason;                       // the worst pole when not stable
};

// plant: continuous truth model (kInputs inputs, the loop's sensors as outputs, D may be
// non-zero: the accelerometers); G: kInputs x sensors, u = -G y (zero matrix for SAS only).
// neutral_tol: |z - 1| below which a pole counts as a pure integrator.
Result<ClosedLoopVerdict> closed_loop_verdict(const lti::StateSpace& plant, const SasConfig& sas,
                                              const Eigen::MatrixXd& G, double dt_s,
                                              double neutral_tol = 1e-7);

// The continuous-equivalent poles s = log(z) / dt of the closed loop that continue `seeds`
// (continuous poles, e.g. the open-loop structural modes): matched by distance on the SAS-only
// loop (the SAS barely moves structural poles), then followed while G is scaled 0 -> 1 in
// `steps` (nearest continuation at each step, so close modes are not swapped).
Result<std::vector<std::complex<double>>> track_closed_loop_poles(
    const lti::StateSpace& plant, const SasConfig& sas, const Eigen::MatrixXd& G, double dt_s,
    const std::vector<std::complex<double>>& seeds, int steps = 20);

}  // namespace midaas::fcs
