// Whole synthesis on synthetic aeroelastic models: targets damped, rigid poles preserved,
// validation verdict, G C invariance to sensor units, flutter, sign cycles, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "adapt/synthesis/closed_loop.hpp"
#include "adapt/synthesis/crossing_search.hpp"
#include "adapt/synthesis/mode_design.hpp"
#include "adapt/synthesis/synthesize.hpp"
#include "adapt/synthesis/validation.hpp"
#include "synthetic_models.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;

TEST(Synthesis, AutomaticTargetsAreDampedAndRigidPolesPreserved) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  // The defaults (3-12 Hz, zeta < 0.025) fit the reference aircraft; this model's lightly damped
  // modes are spread wider: band 3-20 Hz, zeta < 0.05 picks 5.6, 8.0, 9.8, 14 Hz (23 Hz is out).
  SynthesisOptions o;
  o.targets.band_max_hz = 20.0;
  o.targets.damping_threshold = 0.05;
  auto gains = synthesize(sys, o);
  ASSERT_TRUE(gains.ok()) << gains.error().message;
  ASSERT_EQ(gains->modes.size(), 4u);
  EXPECT_NEAR(gains->modes[0].target.frequency_hz, 5.6, 0.3);
  EXPECT_EQ(gains->G.rows(), 4);
  EXPECT_EQ(gains->G.cols(), sys.C.rows());
  EXPECT_EQ(gains->G.row(3).norm(), 0.0);  // throttle unused
  const Verdict v = validate(sys, gains.value(), o);
  EXPECT_TRUE(v.valid) << v.failures();
  EXPECT_LT(v.rigid_max_relative_change, 1e-9);
  for (const TrackedMode& t : v.structural) {
    if (t.target) {
      EXPECT_GE(damping_of(t.closed), 0.10);
    }
  }
}

TEST(Synthesis, AutomaticRhoIsTheLeastEffortReachingTheGoal) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  SynthesisOptions o;
  o.targets.frequencies_hz = {8.0};
  auto gains = synthesize(sys, o);
  ASSERT_TRUE(gains.ok()) << gains.error().message;
  const ModeDesign& d = gains->modes[0].design;
  EXPECT_TRUE(d.rho_automatic);
  const double goal = o.target_damping + o.damping_margin;
  EXPECT_GE(damping_of(d.pole_closed), goal);
  // A slightly larger rho (less effort) misses the goal.
  SynthesisOptions more = o;
  more.rho = d.rho * o.rho_ratio_tolerance * o.rho_ratio_tolerance;
  auto weaker = synthesize(sys, more);
  ASSERT_TRUE(weaker.ok()) << weaker.error().message;
  EXPECT_LT(damping_of(weaker->modes[0].design.pole_closed), goal);
  EXPECT_LT(weaker->modes[0].design.K.norm(), d.K.norm());
}

TEST(Synthesis, GainTimesCIsInvariantToSensorUnits) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  lti::StateSpace scaled = sys;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  Eigen::VectorXd s(sys.C.rows());
  for (Eigen::Index i = 0; i < s.size(); ++i)
    s(i) = std::pow(10.0, U(rng)) * (i % 3 ? 1 : -1);
  scaled.C = s.asDiagonal() * sys.C;
  scaled.D = s.asDiagonal() * sys.D;
  for (bool automatic : {false, true}) {
    SynthesisOptions o;
    if (!automatic)
      o.rho = 0.05;
    o.targets.frequencies_hz = {5.6, 9.8};
    auto a = synthesize(sys, o);
    auto b = synthesize(scaled, o);
    ASSERT_TRUE(a.ok() && b.ok());
    const Eigen::MatrixXd GCa = a->G * sys.C;
    const Eigen::MatrixXd GCb = b->G * scaled.C;
    EXPECT_LT((GCa - GCb).norm(), 1e-7 * GCa.norm()) << (automatic ? "auto rho" : "fixed rho");
    EXPECT_LT((a->G * sys.D - b->G * scaled.D).norm(), 1e-7 * GCa.norm());
  }
}

TEST(Synthesis, FlutterModeIsStabilisedAndDamped) {
  test::SyntheticSpec spec;
  spec.modes[1].zeta = -0.03;  // 8 Hz flutter
  const lti::StateSpace sys = test::make_aeroelastic_model(spec);
  ASSERT_GT(sys.A.eigenvalues().real().maxCoeff(), 0.0);
  const SynthesisOptions o;
  auto gains = synthesize(sys, o);
  ASSERT_TRUE(gains.ok()) << gains.error().message;
  EXPECT_NEAR(gains->modes[0].target.frequency_hz, 8.0, 0.3);  // unstable target first
  const Verdict v = validate(sys, gains.value(), o);
  EXPECT_TRUE(v.valid) << v.failures();
  EXPECT_LT(v.closed_loop_abscissa, 0.0);
}

TEST(Synthesis, DeterministicAndExactDcOption) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  SynthesisOptions o;
  o.targets.frequencies_hz = {9.8};
  auto a = synthesize(sys, o);
  auto b = synthesize(sys, o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ((a->G - b->G).norm(), 0.0);
  o.alpha_rule = AlphaRule::exact_dc;
  auto dc = synthesize(sys, o);
  ASSERT_TRUE(dc.ok()) << dc.error().message;
  // Exact DC: the blended loop of the designed mode has zero DC gain on the non-rigid part.
  const Verdict v = validate(sys, dc.value(), o);
  EXPECT_TRUE(v.valid) << v.failures();
}

TEST(Synthesis, ModalFilterBlendIsValid) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  SynthesisOptions o;
  o.targets.frequencies_hz = {5.6, 8.0, 9.8};
  o.blend_rule = BlendRule::modal_filter;
  auto gains = synthesize(sys, o);
  ASSERT_TRUE(gains.ok()) << gains.error().message;
  const Verdict v = validate(sys, gains.value(), o);
  EXPECT_TRUE(v.valid) << v.failures();
  EXPECT_LT(v.rigid_max_relative_change, 1e-9);
  int targets = 0;
  for (const TrackedMode& t : v.structural) {
    if (t.target) {
      ++targets;
      EXPECT_GE(damping_of(t.closed), 0.10);
    }
  }
  EXPECT_EQ(targets, 3);
  // auto keeps the least-squares fit wherever the fit reaches the goal (here: every mode).
  o.blend_rule = BlendRule::automatic;
  auto automatic = synthesize(sys, o);
  o.blend_rule = BlendRule::fit;
  auto fitted = synthesize(sys, o);
  ASSERT_TRUE(automatic.ok() && fitted.ok());
  EXPECT_EQ((automatic->G - fitted->G).norm(), 0.0);
  for (const ModeGain& m : automatic->modes)
    EXPECT_EQ(m.design.blend, BlendRule::fit);
}

TEST(Synthesis, ExplicitFrequenciesPickNearestLightlyDampedMode) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  auto targets = select_targets(sys, [] {
    SynthesisOptions o;
    o.targets.frequencies_hz = {10.3, 5.0};
    return o;
  }());
  ASSERT_TRUE(targets.ok()) << targets.error().message;
  ASSERT_EQ(targets->size(), 2u);
  EXPECT_NEAR((*targets)[0].frequency_hz, 5.6, 0.3);  // sorted by frequency
  EXPECT_NEAR((*targets)[1].frequency_hz, 9.8, 0.3);
  EXPECT_DOUBLE_EQ((*targets)[1].requested_hz, 10.3);
}

TEST(Synthesis, SignCycleIsDetectedAndConverges) {
  // Poorly isolated target: one sensor sees the 6.5 Hz mode 20 times more than the 6 Hz target,
  // and the input pushes the two modes in opposite senses. The LQR damps the dominant mode, so
  // each pass flips K, alpha and L while K L stays fixed (ALGORITHM.md section 5).
  const double w1 = 2 * std::numbers::pi * 6.0, w2 = 2 * std::numbers::pi * 6.5;
  lti::StateSpace sys;
  sys.A = Eigen::MatrixXd::Zero(4, 4);
  sys.A.block(0, 0, 2, 2) << 0, 1, -w1 * w1, -2 * 0.02 * w1;
  sys.A.block(2, 2, 2, 2) << 0, 1, -w2 * w2, -2 * 0.02 * w2;
  sys.B = Eigen::Vector4d(0, -0.05 * w1, 0, w2);
  sys.C = Eigen::RowVector4d(0, 0.05, 0, 1);
  sys.D = Eigen::MatrixXd::Zero(1, 1);
  SynthesisOptions o;
  o.rho = 1.0;
  o.targets.frequencies_hz = {6.0};
  auto gains = synthesize(sys, o);
  ASSERT_TRUE(gains.ok()) << gains.error().message;
  const ModeDesign& d = gains->modes[0].design;
  EXPECT_TRUE(d.sign_cycle);
  EXPECT_LE(d.kl_iterations, 3);
  // Handled: the reported pair is the fixed point of the product, and the validation tells the
  // truth about the (unreached) damping goal instead of claiming success.
  const Verdict v = validate(sys, gains.value(), o);
  EXPECT_FALSE(v.valid);
  EXPECT_NE(v.failures().find("target damping"), std::string::npos) << v.failures();
  // A well isolated mode of the same model (own sensor) does not cycle.
  lti::StateSpace good = sys;
  good.C = Eigen::MatrixXd::Zero(2, 4);
  good.C(0, 1) = 1.0;
  good.C(1, 3) = 1.0;
  good.D = Eigen::MatrixXd::Zero(2, 1);
  auto fine = synthesize(good, o);
  ASSERT_TRUE(fine.ok()) << fine.error().message;
  EXPECT_FALSE(fine->modes[0].design.sign_cycle);
}

// The rho search's narrowing keeps the bracket property, reaches the ratio tolerance, needs fewer
// evaluations than bisection (7 from a decade to 1.02) on a smooth crossing, and passes errors on.
TEST(CrossingSearch, NarrowsADecadeToTheRatioInFewerProbesThanBisection) {
  // Damping-like: decreasing in rho, curved in log rho; crossing at rho = 2.79.
  auto f = [](double rho) { return 0.3 / (1.0 + std::sqrt(rho)) - 0.3 / (1.0 + std::sqrt(2.79)); };
  int evaluations = 0;
  auto value = [&](double rho) -> Result<double> {
    ++evaluations;
    return f(rho);
  };
  const CrossingBracket start{{1.0, f(1.0)}, {10.0, f(10.0)}};
  auto b = narrow_crossing(start, std::nullopt, 1.02, value);
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_GE(b->lo.value, 0.0);
  EXPECT_LT(b->hi.value, 0.0);
  EXPECT_LE(b->hi.rho / b->lo.rho, 1.02);
  EXPECT_GT(b->hi.rho, b->lo.rho);
  EXPECT_LE(b->lo.rho, 2.79);
  EXPECT_GT(b->hi.rho, 2.79);
  EXPECT_LT(evaluations, 7);
  EXPECT_EQ(b->lo.value, f(b->lo.rho));

  auto failing = narrow_crossing(start, std::nullopt, 1.02,
                                 [](double) -> Result<double> { return make_error("probe", "x"); });
  EXPECT_FALSE(failing.ok());
}

}  // namespace
}  // namespace midaas::synthesis
