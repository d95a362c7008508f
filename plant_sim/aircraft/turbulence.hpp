#pragma once
// Dryden turbulence (MIL-F-8785C section 3.7.2; the same forms in MIL-HDBK-1797 appendix A):
// the gust velocity spectra as shaping filters from white noise, and the intensity of moderate
// turbulence at an altitude, for the simulator's gusts and the model export's declared
// disturbance filter (one source for both).
//
// Medium/high-altitude model (above 2,000 ft): scale lengths L_u = L_v = L_w = 1,750 ft, and the
// RMS intensity from the probability-of-exceedance chart (MIL-F-8785C Figure 7, MIL-HDBK-1797
// Figure 265); "moderate" is the 1e-3 curve. Below 2,000 ft the specification has a low-altitude
// model (intensity from the wind at 20 ft, L growing with altitude); this product uses the
// medium/high-altitude forms there too, with the chart's lowest entry (500 ft).

#include <Eigen/Dense>

#include "adapt/lti/activity_model.hpp"

namespace midaas::plant {

inline constexpr double kDrydenScaleLength_m = 533.4;  // 1,750 ft

// One gust component as a 2-state filter (the longitudinal one uses one state; the second
// decays on its own): driven by white noise of unit two-sided intensity, its output has RMS sigma.
//   longitudinal: H_u(s) = sigma sqrt(2 L / (pi V)) / (1 + tau s)
//   lateral, vertical: H(s) = sigma sqrt(L / (pi V)) (1 + sqrt(3) tau s) / (1 + tau s)^2
// with tau = L / V and the spectra normalised so that the one-sided integral is sigma^2; unit
// two-sided intensity then needs the factor sqrt(pi) on H.
struct DrydenComponent {
  Eigen::Matrix2d A;
  Eigen::Vector2d B;
  Eigen::RowVector2d C;
};
DrydenComponent dryden_component(bool longitudinal, double sigma, double L, double V);

// RMS gust intensity (m/s) of moderate turbulence (probability of exceedance 1e-3) at an
// altitude (m), interpolated linearly in the chart's altitudes and held at its ends.
double moderate_turbulence_sigma(double altitude_m);

// The three components (u, v, w, body axes) as one shaping filter: 6 states, 3 unit white-noise
// inputs, 3 outputs, no feed-through.
lti::ShapingFilter dryden_shaping_filter(double sigma, double L, double V);

}  // namespace midaas::plant
