// The sensor consistency check: its basis from a model (fcs/app/sensor_consistency_setup.hpp,
// adapt/lti/low_band_span.hpp) and the monitor the loop runs (fcs/health).
#include <gtest/gtest.h>

#include <cmath>

#include "adapt/lti/low_band_span.hpp"
#include "fcs/app/sensor_consistency_setup.hpp"
#include "fcs/health/sensor_consistency_monitor.hpp"

namespace midaas::fcs {
namespace {

// One first-order state seen by three sensors: two read it the same way, the third twice
// over; one disturbance input reaches only the third sensor, directly.
lti::DisturbedModel three_sensors() {
  lti::DisturbedModel m;
  m.sys.A = Eigen::MatrixXd::Constant(1, 1, -2.0);
  m.sys.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.sys.C = Eigen::Vector3d(1.0, 1.0, 2.0);
  m.sys.D = Eigen::MatrixXd::Zero(3, 1);
  return m;
}

TEST(LowBandSpan, IsTheSpanOfTheResponseInScaledOutputs) {
  const Eigen::Vector3d noise(1.0, 1.0, 2.0);  // scaled, all three read (1, 1, 1) x state
  auto span = lti::low_band_span({three_sensors()}, noise);
  ASSERT_TRUE(span.ok()) << span.error().message;
  ASSERT_EQ(span->basis.cols(), 1);
  EXPECT_NEAR(std::fabs(span->basis.col(0).dot(Eigen::Vector3d::Ones().normalized())), 1.0, 1e-12);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(span->outside(i), 2.0 / 3.0, 1e-12);

  // A disturbance on the third sensor alone widens the span by that direction.
  lti::DisturbedModel gusty = three_sensors();
  gusty.disturbances.Bw = Eigen::MatrixXd::Zero(1, 1);
  gusty.disturbances.Dw = Eigen::Vector3d(0.0, 0.0, 1.0);
  span = lti::low_band_span({gusty}, noise);
  ASSERT_TRUE(span.ok());
  EXPECT_EQ(span->basis.cols(), 2);
  EXPECT_NEAR(span->outside(2), 0.0, 1e-12);  // the third sensor has no redundancy left
  EXPECT_NEAR(span->outside(0), 0.5, 1e-12);  // the first two still check each other

  // Two models: the span of both.
  span = lti::low_band_span({three_sensors(), gusty}, noise);
  ASSERT_TRUE(span.ok());
  EXPECT_EQ(span->basis.cols(), 2);
}

TEST(LowBandSpan, RefusesWhatItCannotUse) {
  EXPECT_FALSE(lti::low_band_span({}, Eigen::Vector3d::Ones()).ok());
  EXPECT_FALSE(lti::low_band_span({three_sensors()}, Eigen::Vector2d::Ones()).ok());
  EXPECT_FALSE(lti::low_band_span({three_sensors()}, Eigen::Vector3d(1.0, 0.0, 1.0)).ok());
  lti::DisturbedModel discrete = three_sensors();
  discrete.sys.A(0, 0) = 0.9;
  discrete.sys.Ts = 0.1;  // Nyquist 5 Hz
  lti::LowBandSpanOptions o;
  o.band_hz = 4.0;  // x 1.5 overlap: past Nyquist
  auto span = lti::low_band_span({discrete}, Eigen::Vector3d::Ones(), o);
  ASSERT_FALSE(span.ok());
  EXPECT_NE(span.error().message.find("Nyquist"), std::string::npos);
  lti::DisturbedModel two = three_sensors();
  two.sys.C = Eigen::Vector2d(1.0, 1.0);
  two.sys.D = Eigen::MatrixXd::Zero(2, 1);
  EXPECT_FALSE(lti::low_band_span({three_sensors(), two}, Eigen::Vector3d::Ones()).ok());
}

class ConsistencyRig {
 public:
  explicit ConsistencyRig(double limit_sigma = 30.0) {
    config_.sensor_consistency_hz = 2.0;
    config_.sensor_consistency_sigma = limit_sigma;
    config_.sensor_consistency_s = 0.02;
    auto b =
        sensor_consistency_basis({three_sensors()}, Eigen::Vector3d(0.01, 0.01, 0.02), config_);
    EXPECT_TRUE(b.ok());
    basis_ = b.value();
    monitor_.configure(config_, kPeriod);
    monitor_.use(basis_);
  }
  // One step of the aircraft's motion x(t) as the three sensors read it, plus `bias` on
  // channel `biased`; flags preset by the other checks.
  ValidatedSensors step(double t, std::size_t biased = 0, double bias = 0.0,
                        std::uint8_t preset_flag_on_1 = 0) {
    const double x = 0.3 * std::sin(2.0 * t) + 0.1 * std::sin(0.7 * t);
    ValidatedSensors out;
    out.y = {x, x, 2.0 * x};
    out.y[biased] += bias;
    out.flags[1] = preset_flag_on_1;
    monitor_.apply(out);
    return out;
  }

  static constexpr double kPeriod = 0.004;
  HealthConfig config_;
  SensorConsistencyBasis basis_;
  SensorConsistencyMonitor monitor_;
};

TEST(SensorConsistencyMonitor, FlagsABiasedChannelAndOnlyIt) {
  ConsistencyRig rig;
  EXPECT_EQ(rig.basis_.rank, 1u);
  // Smallest bias flagged on channel 0: 30 noise RMS (0.01) over sqrt(2/3).
  EXPECT_NEAR(smallest_flagged_bias(rig.basis_, rig.config_, 0), 0.3 / std::sqrt(2.0 / 3.0), 1e-9);
  double t = 0.0;
  for (int k = 0; k < 1000; ++k, t += ConsistencyRig::kPeriod)
    ASSERT_EQ(rig.step(t).flagged, 0) << "healthy, step " << k;
  // A bias of twice the smallest flagged on channel 0: flagged within 0.25 s, the others not.
  const double bias = 2.0 * smallest_flagged_bias(rig.basis_, rig.config_, 0);
  int first = -1;
  for (int k = 0; k < 250; ++k, t += ConsistencyRig::kPeriod) {
    const ValidatedSensors out = rig.step(t, 0, bias);
    EXPECT_EQ(out.flags[1] | out.flags[2], 0) << "step " << k;
    if (first < 0 && out.flags[0] == sensor_flag::kInconsistent)
      first = k;
    if (first >= 0) {
      EXPECT_EQ(out.flags[0], sensor_flag::kInconsistent) << "step " << k;
      EXPECT_TRUE(std::isfinite(out.y[0]));  // reported only: still in the control laws
      EXPECT_EQ(out.flagged, 1);
    }
  }
  ASSERT_GE(first, 0);
  EXPECT_LE(first * ConsistencyRig::kPeriod, 0.25);
  // Gone: the flag clears once the low-pass forgets it.
  for (int k = 0; k < 250; ++k, t += ConsistencyRig::kPeriod)
    rig.step(t);
  EXPECT_EQ(rig.step(t).flagged, 0);
}

TEST(SensorConsistencyMonitor, ABiasUnderTheLimitIsNotFlagged) {
  ConsistencyRig rig;
  const double bias = 0.8 * smallest_flagged_bias(rig.basis_, rig.config_, 2);
  double t = 0.0;
  for (int k = 0; k < 2000; ++k, t += ConsistencyRig::kPeriod)
    ASSERT_EQ(rig.step(t, 2, k > 500 ? bias : 0.0).flagged, 0) << "step " << k;
}

// A channel another check flagged (here: its value is garbage, as a NaN would be once zeroed)
// is not judged, and its dropout and return do not make the others look biased.
TEST(SensorConsistencyMonitor, AChannelFlaggedElsewhereIsNotJudgedNorBlamedOnOthers) {
  ConsistencyRig rig;
  double t = 0.0;
  for (int k = 0; k < 500; ++k, t += ConsistencyRig::kPeriod)
    rig.step(t);
  for (int k = 0; k < 300; ++k, t += ConsistencyRig::kPeriod) {
    const ValidatedSensors out = rig.step(t, 1, 5.0, sensor_flag::kNotFinite);
    ASSERT_EQ(out.flags[0] | out.flags[2], 0) << "step " << k;
    ASSERT_EQ(out.flags[1], sensor_flag::kNotFinite) << "step " << k;
  }
  for (int k = 0; k < 1000; ++k, t += ConsistencyRig::kPeriod)
    ASSERT_EQ(rig.step(t).flagged, 0) << "back, step " << k;
}

TEST(SensorConsistencyMonitor, WithoutABasisItDoesNothing) {
  HealthConfig hc;
  SensorConsistencyMonitor m;
  m.configure(hc, 0.004);
  ValidatedSensors out;
  out.y[0] = 1e6;
  m.apply(out);
  EXPECT_EQ(out.flags[0], 0);
  EXPECT_EQ(out.flagged, 0);
}

}  // namespace
}  // namespace midaas::fcs
