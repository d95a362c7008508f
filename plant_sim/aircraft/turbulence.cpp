#include "plant_sim/aircraft/turbulence.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace midaas::plant {
namespace {

constexpr double kFoot = 0.3048;

// MIL-F-8785C Figure 7, probability of exceedance 1e-3 (moderate): altitude (ft), RMS (ft/s).
constexpr std::array<double, 12> kChartAltitude_ft = {500,   1750,  3750,  7500,  15000, 25000,
                                                      35000, 45000, 55000, 65000, 75000, 80000};
constexpr std::array<double, 12> kModerateSigma_ft_s = {8.6, 9.6, 10.6, 10.1, 8.0, 6.6,
                                                        5.0, 4.2, 2.7,  0.0,  0.0, 0.0};

}  // namespace

DrydenComponent dryden_component(bool longitudinal, double sigma, double L, double V) {
  const double tau = L / V;
  DrydenComponent c;
  c.A.setZero();
  c.B.setZero();
  c.C.setZero();
  if (longitudinal) {
    c.A << -1 / tau, 0, 0, -1;
    c.B << 1 / tau, 0;
    c.C << sigma * std::sqrt(2 * L / V), 0;
  } else {
    const double k = sigma * std::sqrt(L / V);
    c.A << 0, 1, -1 / (tau * tau), -2 / tau;
    c.B << 0, 1;
    c.C << k / (tau * tau), k * std::sqrt(3.0) * tau / (tau * tau);
  }
  return c;
}

double moderate_turbulence_sigma(double altitude_m) {
  const double h = altitude_m / kFoot;
  if (h <= kChartAltitude_ft.front())
    return kModerateSigma_ft_s.front() * kFoot;
  for (std::size_t i = 1; i < kChartAltitude_ft.size(); ++i) {
    if (h <= kChartAltitude_ft[i]) {
      const double t =
          (h - kChartAltitude_ft[i - 1]) / (kChartAltitude_ft[i] - kChartAltitude_ft[i - 1]);
      return (kModerateSigma_ft_s[i - 1] +
              t * (kModerateSigma_ft_s[i] - kModerateSigma_ft_s[i - 1])) *
             kFoot;
    }
  }
  return kModerateSigma_ft_s.back() * kFoot;
}

lti::ShapingFilter dryden_shaping_filter(double sigma, double L, double V) {
  lti::ShapingFilter f;
  f.A = Eigen::MatrixXd::Zero(6, 6);
  f.B = Eigen::MatrixXd::Zero(6, 3);
  f.C = Eigen::MatrixXd::Zero(3, 6);
  f.D = Eigen::MatrixXd::Zero(3, 3);
  for (int k = 0; k < 3; ++k) {
    const DrydenComponent c = dryden_component(k == 0, sigma, L, V);
    f.A.block<2, 2>(2 * k, 2 * k) = c.A;
    f.B.block<2, 1>(2 * k, k) = c.B;
    f.C.block<1, 2>(k, 2 * k) = c.C;
  }
  return f;
}

}  // namespace midaas::plant
