// The simulator: exact ZOH, determinism, sensor consistency, limits, faults, configuration
// change, no allocation per step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "plant_sim/aircraft/reference_aircraft.hpp"
#include "plant_sim/sim/simulator.hpp"
#include "platform/testing/allocation_counter.hpp"

namespace midaas::plant {
namespace {

Simulator make_sim(SimulatorOptions o = {}) {
  auto s = Simulator::create(reference_aircraft(), o);
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
  return std::move(s).value();
}

Commands chirp(double t, double amp) {
  Commands c;
  const double phase = 2 * std::numbers::pi * (0.5 * t + 0.5 * 30.0 * t * t / 2.0);
  c.surface = {amp * std::sin(phase), amp * std::cos(phase), 0.5 * amp * std::sin(1.3 * phase)};
  c.throttle = 0.1;
  return c;
}

// Fine RK4 of the continuous model with the same held inputs: an independent integrator.
TEST(PlantSimulator, DiscretisationMatchesTheContinuousSolution) {
  Simulator sim = make_sim();
  const auto& ss = reference_aircraft().continuous;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(ss.states());
  const int frames = 125;   // 0.5 s
  const int rk_steps = 80;  // per 4 ms frame
  const double h = sim.frame_period() / rk_steps;
  double worst = 0, scale = 0;
  for (int k = 0; k < frames; ++k) {
    const Commands c = chirp(k * sim.frame_period(), 0.01);
    Eigen::Vector4d u(c.surface[0], c.surface[1], c.surface[2], c.throttle);
    const Eigen::VectorXd Bu = ss.B * u;
    for (int i = 0; i < rk_steps; ++i) {
      const Eigen::VectorXd k1 = ss.A * x + Bu;
      const Eigen::VectorXd k2 = ss.A * (x + 0.5 * h * k1) + Bu;
      const Eigen::VectorXd k3 = ss.A * (x + 0.5 * h * k2) + Bu;
      const Eigen::VectorXd k4 = ss.A * (x + h * k3) + Bu;
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    sim.step(c);
    worst = std::max(worst, (sim.state() - x).cwiseAbs().maxCoeff());
    scale = std::max(scale, x.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(scale, 1e-3);
  EXPECT_LT(worst, 1e-8 * scale) << "worst " << worst << " scale " << scale;
}

std::vector<double> run_noisy(std::uint64_t seed, int steps) {
  SimulatorOptions o;
  o.seed = seed;
  Simulator sim = make_sim(o);
  EXPECT_TRUE(sim.set_excitation({0.002, 20.0, {true, true, true}}).ok());
  EXPECT_TRUE(sim.set_turbulence({1.5, 533.4}).ok());
  sim.set_sensor_noise(Eigen::VectorXd::Constant(81, 0.01), Eigen::VectorXd::Constant(81, 0.001));
  std::vector<double> out;
  for (int k = 0; k < steps; ++k) {
    const SensorFrame& f = sim.step(chirp(k * 0.004, 0.005));
    out.insert(out.end(), f.values.data(), f.values.data() + f.values.size());
  }
  return out;
}

TEST(PlantSimulator, SameSeedSameBitsDifferentSeedDiffers) {
  const auto a = run_noisy(7, 300), b = run_noisy(7, 300), c = run_noisy(8, 300);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

// Acceleration channels = d/dt of the velocity channels + omega_rb x V0 at every location.
TEST(PlantSimulator, AccelerationIsTheDerivativeOfVelocityAtEveryLocation) {
  SimulatorOptions o;
  o.rate_hz = 4000;
  o.substeps = 1;
  Simulator sim = make_sim(o);
  const AircraftModel& m = reference_aircraft();
  const double dt = sim.frame_period(), V = m.air.airspeed;
  std::vector<Eigen::VectorXd> y;
  std::vector<Eigen::Vector2d> qr;
  for (int k = 0; k < 2000; ++k) {
    y.push_back(sim.step(chirp(k * dt, 0.01)).values);
    qr.emplace_back(sim.state()(StateLayout::q), sim.state()(StateLayout::r));
  }
  for (int l = 0; l < 9; ++l) {
    for (int axis = 0; axis < 3; ++axis) {
      const int vi = 9 * l + 3 + axis, ai = 9 * l + 6 + axis;
      double err = 0, peak = 0;
      for (std::size_t k = 1; k + 1 < y.size(); ++k) {
        const double dv = (y[k + 1](vi) - y[k - 1](vi)) / (2 * dt);
        const double transport = axis == 1 ? V * qr[k](1) : (axis == 2 ? -V * qr[k](0) : 0.0);
        err = std::max(err, std::abs(y[k](ai) - transport - dv));
        peak = std::max(peak, std::abs(y[k](ai)));
      }
      // The central difference of a response to frame-held (ZOH) commands carries O(dt) error at
      // the command steps (the accelerometer feed-through jumps there): 1 % of the peak.
      EXPECT_LT(err, 1e-2 * peak) << m.channels[static_cast<std::size_t>(ai)].name;
    }
  }
}

TEST(PlantSimulator, PositionAndRateLimitsHold) {
  Simulator sim = make_sim();
  const auto& act = reference_aircraft().actuators[0];
  double max_rate = 0, min_pos = 0;
  Commands c;
  c.surface[0] = -1.0;  // far beyond the stabilator's -24 deg
  for (int k = 0; k < 500; ++k) {
    sim.step(c);
    const SurfaceState s = sim.surface(Surface::stabilator);
    max_rate = std::max(max_rate, std::abs(s.rate));
    min_pos = std::min(min_pos, s.position);
  }
  EXPECT_LE(max_rate, act.rate_limit_rad_s + 1e-12);
  EXPECT_NEAR(max_rate, act.rate_limit_rad_s, 1e-9);  // the limit is reached
  EXPECT_GE(min_pos, act.position_min_rad - 1e-12);
  EXPECT_NEAR(sim.surface(Surface::stabilator).position, act.position_min_rad, 1e-9);
}

TEST(PlantSimulator, FrozenSurfaceStaysFrozenWhileCommandsChange) {
  Simulator sim = make_sim();
  for (int k = 0; k < 100; ++k)
    sim.step(chirp(k * 0.004, 0.02));
  sim.freeze_surface(Surface::aileron);
  const double held = sim.surface(Surface::aileron).position;
  for (int k = 100; k < 400; ++k) {
    sim.step(chirp(k * 0.004, 0.05));
    ASSERT_EQ(sim.surface(Surface::aileron).position, held);
    ASSERT_EQ(sim.surface(Surface::aileron).rate, 0.0);
  }
  sim.freeze_surface(Surface::rudder, 0.05);
  sim.step(chirp(2.0, 0.05));
  EXPECT_EQ(sim.surface(Surface::rudder).position, 0.05);
  sim.release_surface(Surface::aileron);
  for (int k = 0; k < 50; ++k)
    sim.step(chirp(1.0 + k * 0.004, 0.05));
  EXPECT_NE(sim.surface(Surface::aileron).position, held);
}

TEST(PlantSimulator, FloatingSurfaceIgnoresItsCommand) {
  Simulator sim = make_sim();
  sim.float_surface(Surface::rudder);
  Commands c;
  c.surface[2] = 0.2;  // the servo would go to 0.2 rad in ~0.1 s
  for (int k = 0; k < 250; ++k)
    sim.step(c);
  EXPECT_TRUE(sim.surface(Surface::rudder).floating);
  EXPECT_LT(std::abs(sim.surface(Surface::rudder).position), 0.01);
  // It still moves with the loads: a floating stabilator weathervanes with alpha.
  Simulator sim2 = make_sim();
  sim2.float_surface(Surface::stabilator);
  Commands pitch;
  pitch.surface[1] = 0.0;
  Eigen::VectorXd x = sim2.state();
  x(StateLayout::w) = 5.0;  // a vertical gust-like disturbance
  sim2.set_state(x);
  for (int k = 0; k < 100; ++k)
    sim2.step(pitch);
  EXPECT_LT(sim2.surface(Surface::stabilator).position, -1e-3);
}

TEST(PlantSimulator, SensorFaults) {
  Simulator sim = make_sim();
  const int q = reference_aircraft().output_index("cg_q");
  const int az = reference_aircraft().output_index("wingtip_l_az");
  const int p = reference_aircraft().output_index("nose_p");
  for (int k = 0; k < 50; ++k)
    sim.step(chirp(k * 0.004, 0.02));
  const double q_before = sim.frame().values(q);
  sim.set_sensor_fault(q, SensorFault::dropout);
  sim.set_sensor_fault(az, SensorFault::stuck);
  const double az_stuck = sim.frame().values(az);
  sim.set_sensor_fault(p, SensorFault::nan);
  Simulator healthy = sim;  // the same flight without the bias
  const int r = reference_aircraft().output_index("cg_r");
  sim.set_sensor_fault(r, SensorFault::bias, 0.25);
  for (int k = 50; k < 100; ++k) {
    const SensorFrame& f = sim.step(chirp(k * 0.004, 0.02));
    EXPECT_DOUBLE_EQ(f.values(r), healthy.step(chirp(k * 0.004, 0.02)).values(r) + 0.25);
    EXPECT_EQ(f.valid[static_cast<std::size_t>(q)], 0);
    EXPECT_EQ(f.values(q), q_before);
    EXPECT_EQ(f.values(az), az_stuck);
    EXPECT_TRUE(std::isnan(f.values(p)));
    EXPECT_EQ(f.valid[static_cast<std::size_t>(az)], 1);
  }
  sim.set_sensor_fault(q, SensorFault::none);
  const SensorFrame& f = sim.step(chirp(0.5, 0.02));
  EXPECT_EQ(f.valid[static_cast<std::size_t>(q)], 1);
  EXPECT_NE(f.values(q), q_before);
}

TEST(PlantSimulator, ConfigurationChangeMidRunContinuesFromTheSameState) {
  auto clean = reference_aircraft("clean", "ref");
  ASSERT_TRUE(clean.ok());
  Simulator a = make_sim();
  auto idx = a.add_model(*clean);
  ASSERT_TRUE(idx.ok());
  for (int k = 0; k < 100; ++k)
    a.step(chirp(k * 0.004, 0.02));
  const Eigen::VectorXd x_switch = a.state();
  ASSERT_TRUE(a.switch_model(*idx).ok());
  EXPECT_EQ(a.model().configuration, "clean");
  auto b_sim = Simulator::create(*clean, {});
  ASSERT_TRUE(b_sim.ok());
  Simulator& b = *b_sim;
  b.set_state(x_switch);
  for (int k = 100; k < 200; ++k) {
    const Commands c = chirp(k * 0.004, 0.02);
    a.step(c);
    b.step(c);
  }
  EXPECT_EQ((a.state() - b.state()).norm(), 0.0);
}

TEST(PlantSimulator, StepAllocatesNothing) {
  Simulator sim = make_sim();
  ASSERT_TRUE(sim.set_excitation({0.002, 20.0, {true, true, true}}).ok());
  ASSERT_TRUE(sim.set_turbulence({1.0, 533.4}).ok());
  sim.set_sensor_noise(Eigen::VectorXd::Constant(81, 0.01), Eigen::VectorXd::Zero(81));
  sim.step({});
  platform::ScopedAllocationCheck check;
  for (int k = 0; k < 500; ++k)
    sim.step(chirp(k * 0.004, 0.01));
  sim.freeze_surface(Surface::aileron);
  sim.set_sensor_fault(3, SensorFault::stuck);
  for (int k = 0; k < 10; ++k)
    sim.step({});
  EXPECT_EQ(check.allocations(), 0u);
}

TEST(PlantSimulator, ExcitationHasTheRequestedRms) {
  Simulator sim = make_sim();
  ASSERT_TRUE(sim.set_excitation({0.003, 20.0, {true, false, false}}).ok());
  double sum = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    sim.step({});
    sum += sim.applied_input()(0) * sim.applied_input()(0);
  }
  EXPECT_NEAR(std::sqrt(sum / n), 0.003, 0.0003);
  EXPECT_EQ(sim.applied_input()(1), 0.0);
}

}  // namespace
}  // namespace midaas::plant
