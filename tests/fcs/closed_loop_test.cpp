// The closed-loop stability judge of `midaas fly` (fcs/app/closed_loop.hpp):
//   - the SAS as matrices reproduces StabilityAugmentation step for step (random sensor inputs,
//     stick centred, nothing saturated), so the eigenvalues judge the law the loop really runs;
//   - on the full aeroelastic reference aircraft at 250 Hz the shipped SAS gives a stable loop
//     with exactly two neutral poles (bank and pitch attitude: each PI integrator is minus an
//     attitude) and spectral radius 0.999387 (the auto-throttle/phugoid pole at s = -0.153),
//     recomputed here by a separate ZOH and closure of the model;
//   - a pitch loop of the wrong sign is judged unstable, and a wrongly sized G is refused;
//   - the pole tracker returns the open-loop structural poles exactly when nothing is closed,
//     and the SAS alone moves them little (it is designed on the rigid body).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "fcs/app/closed_loop.hpp"
#include "fcs/config/fcs_config.hpp"
#include "fcs/sas/stability_augmentation.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"

namespace midaas::fcs {
namespace {

FcsConfig shipped() {
  auto c = load_fcs_config(MIDAAS_FCS_DEFAULT_CONFIG);
  EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message);
  return c.value();
}

TEST(SasLinearModel, ReproducesTheLoopsSasStepForStep) {
  const FcsConfig cfg = shipped();
  const double dt = cfg.loop.period_s;
  constexpr std::size_t p = 81;
  const SasLinearModel m = sas_linear_model(cfg.sas, dt, p);
  StabilityAugmentation sas;
  sas.configure(cfg.sas, dt);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, 0.2);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(m.A.rows());
  std::array<double, p> y{};
  bool valid[p];
  std::fill(std::begin(valid), std::end(valid), true);
  const std::array<Saturation, kInputs> sat{};
  const std::array<bool, kInputs> held{};
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    for (double& v : y) {
      v = n(rng);
    }
    if (k == 0) {
      y[cfg.sas.yaw_rate_channel] = 0.0;  // the washout primes on its first sample
    }
    const Eigen::Map<const Eigen::VectorXd> yv(y.data(), p);
    const Eigen::VectorXd u = m.C * z + m.D * yv;
    z = m.A * z + m.B * yv;
    SasOutput out;
    sas.step(Stick{}, y.data(), valid, sat, held, out);
    for (std::size_t i = 0; i < kInputs; ++i) {
      worst = std::max(worst, std::fabs(out.feedback[i] - u(static_cast<Eigen::Index>(i))));
    }
  }
  EXPECT_LT(worst, 1e-12);
}

// The SAS-only loop's spectral radius computed apart from closed_loop_verdict: ZOH as the
// exponential of [[A B], [0 0]] dt, the SAS as matrices (equal to the loop's law, test above),
// closed directly (u = Cs z + Ds C x: the SAS reads no channel with feed-through, checked), the
// largest |z| of the poles that are not at z = 1.
double spectral_radius_of_sas_loop(const lti::StateSpace& plant, const FcsConfig& cfg) {
  const double dt = cfg.loop.period_s;
  const Eigen::Index n = plant.states(), m = plant.inputs();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = plant.A * dt;
  M.topRightCorner(n, m) = plant.B * dt;
  const Eigen::MatrixXd E = M.exp();
  const Eigen::MatrixXd Ad = E.topLeftCorner(n, n), Bd = E.topRightCorner(n, m);
  const SasLinearModel k = sas_linear_model(cfg.sas, dt, static_cast<std::size_t>(plant.outputs()));
  EXPECT_TRUE((k.D * plant.D).isZero(0.0)) << "the SAS reads a channel with feed-through";
  const Eigen::Index nz = k.A.rows();
  Eigen::MatrixXd Acl(n + nz, n + nz);
  Acl << Ad + Bd * k.D * plant.C, Bd * k.C, k.B * plant.C, k.A;
  double radius = 0.0;
  for (const std::complex<double> z : Acl.eigenvalues()) {
    if (std::abs(z - 1.0) >= 1e-7)
      radius = std::max(radius, std::abs(z));
  }
  return radius;
}

TEST(ClosedLoopVerdict, ShippedSasOnTheReferenceAircraftIsStable) {
  const FcsConfig cfg = shipped();
  const plant::AircraftModel& a = plant::reference_aircraft();
  const Eigen::MatrixXd G = Eigen::MatrixXd::Zero(kInputs, a.continuous.outputs());
  auto v = closed_loop_verdict(a.continuous, cfg.sas, G, cfg.loop.period_s);
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_TRUE(v->stable) << v->reason;
  EXPECT_EQ(v->neutral, 2);
  const double radius = spectral_radius_of_sas_loop(a.continuous, cfg);
  EXPECT_NEAR(v->spectral_radius, radius, 1e-9);
  // The figure fcs/app/README.md quotes: the auto-throttle/phugoid pole at s = -0.153.
  EXPECT_NEAR(radius, 0.999387, 2e-6);
  EXPECT_NEAR(std::log(radius) / cfg.loop.period_s, -0.153, 5e-4);
  EXPECT_EQ(v->poles.size(), static_cast<std::size_t>(a.continuous.states() + 5));
}

TEST(ClosedLoopVerdict, WrongSignPitchLoopIsUnstable) {
  FcsConfig cfg = shipped();
  cfg.sas.pitch.kp = -cfg.sas.pitch.kp;
  cfg.sas.pitch.ki = -cfg.sas.pitch.ki;
  const plant::AircraftModel& a = plant::reference_aircraft();
  const Eigen::MatrixXd G = Eigen::MatrixXd::Zero(kInputs, a.continuous.outputs());
  auto v = closed_loop_verdict(a.continuous, cfg.sas, G, cfg.loop.period_s);
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_FALSE(v->stable);
  EXPECT_GT(v->spectral_radius, 1.0);
  EXPECT_NE(v->reason.find("outside the unit circle"), std::string::npos) << v->reason;
}

std::vector<std::complex<double>> structural_poles(const plant::AircraftModel& a) {
  std::vector<std::complex<double>> p;
  for (const auto& m : a.modes) {
    p.push_back(m.pole);
  }
  return p;
}

// The structural poles tracked in the loop of `sas` with no MIDAAS gain.
std::vector<std::complex<double>> tracked_without_g(const FcsConfig& cfg) {
  const plant::AircraftModel& a = plant::reference_aircraft();
  auto t = track_closed_loop_poles(a.continuous, cfg.sas,
                                   Eigen::MatrixXd::Zero(kInputs, a.continuous.outputs()),
                                   cfg.loop.period_s, structural_poles(a));
  EXPECT_TRUE(t.ok()) << (t.ok() ? "" : t.error().message);
  return t.ok() ? t.value() : std::vector<std::complex<double>>{};
}

TEST(TrackClosedLoopPoles, WithoutFeedbackTheyAreTheOpenLoopPolesExactly) {
  // ZOH maps lambda to exp(lambda h) and the tracker maps back with log / h: with no SAS and no
  // G the structural poles must come back unchanged (the known answer is the model's own).
  FcsConfig cfg = shipped();
  cfg.sas.enabled = false;
  const plant::AircraftModel& a = plant::reference_aircraft();
  const auto open = structural_poles(a);
  const auto t = tracked_without_g(cfg);
  ASSERT_EQ(t.size(), open.size());
  for (std::size_t i = 0; i < open.size(); ++i) {
    EXPECT_LT(std::abs(t[i] - open[i]), 1e-6 * std::abs(open[i])) << a.modes[i].label;
  }
}

TEST(TrackClosedLoopPoles, TheSasBarelyMovesTheStructuralModes) {
  const plant::AircraftModel& a = plant::reference_aircraft();
  const auto open = structural_poles(a);
  const auto t = tracked_without_g(shipped());
  ASSERT_EQ(t.size(), open.size());
  for (std::size_t i = 0; i < open.size(); ++i) {
    const double z_open = -open[i].real() / std::abs(open[i]);
    const double z_sas = -t[i].real() / std::abs(t[i]);
    EXPECT_NEAR(z_sas, z_open, 0.005) << a.modes[i].label;
    EXPECT_NEAR(std::abs(t[i]), std::abs(open[i]), 0.02 * std::abs(open[i])) << a.modes[i].label;
  }
}

TEST(ClosedLoopVerdict, WrongSizeGIsRefusedWithTheShape) {
  const FcsConfig cfg = shipped();
  const plant::AircraftModel& a = plant::reference_aircraft();
  auto v =
      closed_loop_verdict(a.continuous, cfg.sas, Eigen::MatrixXd::Zero(3, 80), cfg.loop.period_s);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.error().message.find("G is 3 x 80"), std::string::npos) << v.error().message;
}

}  // namespace
}  // namespace midaas::fcs
