// Surface activity from one Lyapunov solve (ALGORITHM.md section 10), against closed forms: white
// noise of intensity q through a second-order actuator w^2 / (s^2 + 2 z w s + w^2) gives a
// deflection variance q w / (4 z) and a rate variance q w^3 / (4 z).
#include <gtest/gtest.h>

#include <cmath>

#include "adapt/envelope/surface_activity.hpp"
#include "adapt/envelope/validation.hpp"
#include "adapt/synthesis/design/synthesize.hpp"

namespace midaas::envelope {
namespace {

constexpr double kW = 75.0, kZ = 0.7;

// A structural mode (8 Hz, zeta 0.02) driven by an actuator (deflection, rate), a gust input on
// the mode, one sensor reading the modal rate with white noise and the gust's feed-through.
struct Plant {
  lti::StateSpace sys;
  lti::Disturbances gust;
  lti::ActivityModel activity;
};

Plant plant(double gust_feedthrough) {
  const double w = 2.0 * M_PI * 8.0, z = 0.02;
  Plant p;
  p.sys.A = Eigen::MatrixXd::Zero(4, 4);
  p.sys.A.block<2, 2>(0, 0) << 0, 1, -w * w, -2 * z * w;
  p.sys.A(1, 2) = 50.0;  // the surface's deflection drives the mode
  p.sys.A.block<2, 2>(2, 2) << 0, 1, -kW * kW, -2 * kZ * kW;
  p.sys.B = Eigen::MatrixXd::Zero(4, 1);
  p.sys.B(3, 0) = kW * kW;
  p.sys.C = Eigen::RowVector4d(0, 1, 0, 0);
  p.sys.D = Eigen::MatrixXd::Zero(1, 1);
  p.sys.input_names = {"flap_cmd"};
  p.gust.Bw = Eigen::Vector4d(0, 1, 0, 0);
  p.gust.Dw = Eigen::MatrixXd::Constant(1, 1, gust_feedthrough);
  p.activity.actuator_states.resize(1, 2);
  p.activity.actuator_states << 2, 3;
  p.activity.actuator_limits.resize(1, 2);
  p.activity.actuator_limits << 0.2, 1.0;
  p.activity.sensor_noise = Eigen::VectorXd::Constant(1, 0.01);
  p.activity.sensor_noise_rate_hz = 250.0;
  return p;
}

TEST(SurfaceActivity, SensorNoiseThroughTheActuatorMatchesTheClosedForm) {
  Plant p = plant(0.0);
  p.sys.C.setZero();  // the sensor reads noise alone: u = -G n
  const double g = 3.0;
  auto a = SurfaceActivity::create(p.sys, {}, p.activity, 2.0 * M_PI);
  ASSERT_TRUE(a.ok()) << a.error().message;
  auto f = a->evaluate(Eigen::MatrixXd::Constant(1, 1, g));
  ASSERT_TRUE(f.ok()) << f.error().message;
  ASSERT_EQ(f->size(), 1u);
  const double q = g * g * 0.01 * 0.01 / 250.0;
  EXPECT_NEAR((*f)[0].position_rms, std::sqrt(q * kW / (4 * kZ)), 1e-9);
  EXPECT_NEAR((*f)[0].rate_rms, std::sqrt(q * kW * kW * kW / (4 * kZ)), 1e-7);
  EXPECT_EQ((*f)[0].surface, "flap_cmd");
  EXPECT_EQ((*f)[0].rate_authority, 1.0);
}

// The gust reaches the surfaces only through the sensor's feed-through here (no Bw, no noise):
// no activity without Dw or without gain, more with more gain.
TEST(SurfaceActivity, TurbulenceThroughAFeedThroughIsSeenAndNothingElseMoves) {
  auto rms_with = [](double feedthrough, double g) {
    Plant p = plant(feedthrough);
    p.gust.Bw.setZero();
    p.activity.sensor_noise.resize(0);
    p.activity.disturbance_filter = {
        Eigen::MatrixXd::Constant(1, 1, -2.0), Eigen::MatrixXd::Constant(1, 1, 2.0),
        Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Zero(1, 1)};
    auto a = SurfaceActivity::create(p.sys, p.gust, p.activity, 2.0 * M_PI);
    EXPECT_TRUE(a.ok()) << a.error().message;
    auto f = a->evaluate(Eigen::MatrixXd::Constant(1, 1, g));
    EXPECT_TRUE(f.ok()) << f.error().message;
    return std::pair{(*f)[0].position_rms, (*f)[0].rate_rms};
  };
  EXPECT_EQ(rms_with(0.0, 0.01).first, 0.0);
  EXPECT_EQ(rms_with(0.5, 0.0).first, 0.0);
  const auto some = rms_with(0.5, 0.01), more = rms_with(0.5, 0.02);
  EXPECT_GT(some.first, 0.0);
  EXPECT_GT(more.second, some.second);
}

// The check in the verdict: fails at a share the activity exceeds, passes at one it does not.
TEST(SurfaceActivity, TheVerdictsCheckCanFail) {
  const Plant p = plant(0.0);
  synthesis::GainSet gains;
  gains.G = Eigen::MatrixXd::Constant(1, 1, 0.02);
  gains.input_names = p.sys.input_names;
  gains.synthesis_inputs = {0};
  SynthesisOptions o;
  o.validation.gain_margin_db = 0.0;
  o.validation.phase_margin_deg = 0.0;
  const Verdict loose = validate(p.sys, gains, o, {}, {}, p.activity);
  const Check* c = nullptr;
  for (const Check& k : loose.checks)
    c = k.name == "surface activity" ? &k : c;
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->passed) << c->detail;
  ASSERT_EQ(loose.activity.size(), 1u);
  o.validation.activity_authority_share = 0.5 * c->value;
  const Verdict tight = validate(p.sys, gains, o, {}, {}, p.activity);
  EXPECT_FALSE(tight.valid);
  EXPECT_NE(tight.failures().find("surface activity"), std::string::npos) << tight.failures();
}

TEST(SurfaceActivity, AnUnstableLoopOrAMisshapenDeclarationIsAnError) {
  Plant p = plant(0.0);
  auto a = SurfaceActivity::create(p.sys, {}, p.activity, 2.0 * M_PI);
  ASSERT_TRUE(a.ok());
  auto unstable = a->evaluate(Eigen::MatrixXd::Constant(1, 1, -1e3));
  ASSERT_FALSE(unstable.ok());
  EXPECT_NE(unstable.error().message.find("not stable"), std::string::npos);
  p.activity.actuator_states(0, 1) = 9;
  auto bad = SurfaceActivity::create(p.sys, {}, p.activity, 2.0 * M_PI);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("actuator_states row 1"), std::string::npos)
      << bad.error().message;
}

}  // namespace
}  // namespace midaas::envelope
