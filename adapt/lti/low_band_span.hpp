#pragma once
// The directions a model's outputs can take below a frequency: the span of its frequency
// response H(jw) = C (jw I - A)^-1 [B Bw] + [D Dw] over (0, band], outputs scaled; of several
// models (configurations the aircraft may be in), the span of them all. Output feedback
// through the same inputs leaves the span unchanged, so it holds for the open and for every
// closed loop. Its complement is analytic redundancy between the outputs: what the
// sensor consistency check (fcs/health/sensor_consistency_monitor.hpp) watches.

#include <Eigen/Dense>
#include <vector>

#include "adapt/lti/state_space.hpp"
#include "platform/core/result.hpp"

namespace midaas::lti {

struct LowBandSpan {
  Eigen::MatrixXd basis;    // p x r, orthonormal columns, in the scaled outputs
  Eigen::VectorXd outside;  // p: 1 - |row of basis|^2, each output's share outside the span
};

struct DisturbedModel {
  StateSpace sys;
  Disturbances disturbances;  // may be empty
};

struct LowBandSpanOptions {
  double band_hz = 2.0;
  // H sampled at `points` frequencies evenly up to band_hz * overlap (a low-pass does not cut
  // off at its corner).
  int points = 24;
  double overlap = 1.5;
  // A singular value of the stacked responses below this share of the largest is no direction.
  double relative_tolerance = 1e-6;
};

// scale: p, each output is divided by it (its noise RMS: then the span's complement is in noise
// units). Errors name the problem: no model, models with different outputs, a bad scale, a
// band past Nyquist, a response not finite (a pole on the sampled axis).
Result<LowBandSpan> low_band_span(const std::vector<DisturbedModel>& models,
                                  const Eigen::VectorXd& scale,
                                  const LowBandSpanOptions& options = {});

}  // namespace midaas::lti
