// Whole synthesis on synthetic aeroelastic models: targets damped, rigid poles preserved,
// validation verdict, G C invariance to sensor units, flutter, sign cycles, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "adapt/envelope/validation.hpp"
#include "adapt/synthesis/design/crossing_search.hpp"
#include "adapt/synthesis/design/mode_design.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "adapt/synthesis/model/canonical_basis.hpp"
#include "adapt/synthesis/model/closed_loop.hpp"
#include "adapt/synthesis/model/eigenbasis.hpp"
#include "adapt/synthesis/verdict/gain_set_file.hpp"
#include "synthetic_models.hpp"

namespace midaas::synthesis {
namespace {

using envelope::validate;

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

// A re-sweep held back by the gain bound gives the target the most damping within the bound and
// says so. 21 sensors, seed 5: the 8 and 9.8 Hz closures pull 5.6 Hz to zeta 0.090, so sweep 2
// redesigns it for 0.116, which needs ||K|| = 10.8 (sweep 1: 8.14, 6.72, 6.99); a gain bound of
// 9.5 lets sweep 1 through and holds sweep 2's 5.6 Hz design below it.
TEST(Synthesis, AResweepHeldByTheGainBoundGivesTheBestWithinIt) {
  test::SyntheticSpec spec;
  spec.sensors = 21;
  spec.seed = 5;
  const lti::StateSpace sys = test::make_aeroelastic_model(spec);
  SynthesisOptions o;
  o.state_basis = StateBasis::modal_inputs;  // the basis these figures were measured in
  o.targets.band_max_hz = 12.0;
  o.targets.damping_threshold = 0.05;
  o.max_mode_gain = 9.5;
  SynthesisOptions one = o;
  one.max_nesting_sweeps = 1;
  auto first = synthesize(sys, one);
  ASSERT_TRUE(first.ok()) << first.error().message;
  auto gains = synthesize(sys, o);
  ASSERT_TRUE(gains.ok()) << gains.error().message;
  EXPECT_TRUE(gains->notes.empty());
  ASSERT_EQ(gains->modes.size(), 3u);
  const ModeGain& held = gains->modes[0];
  EXPECT_NEAR(held.target.frequency_hz, 5.6, 0.2);
  EXPECT_EQ(held.status, GoalStatus::best_safe);
  EXPECT_NE(held.binding.find("max_mode_gain 9.5"), std::string::npos) << held.binding;
  EXPECT_LE(held.design.K.norm(), o.max_mode_gain);
  EXPECT_GT(held.design.K.norm(), first->modes[0].design.K.norm());
  // A goal missed, not a safety check failed: the verdict's goals name the target left short and
  // by how much.
  const Verdict v = validate(sys, gains.value(), o);
  EXPECT_FALSE(v.goals_met());
  const nlohmann::json j = gain_set_to_json(gains.value(), v);
  EXPECT_FALSE(j.at("goals_met").get<bool>());
  EXPECT_EQ(j.at("modes")[0].at("status"), "best safe");
  int short_targets = 0;
  for (const Check& c : v.goals) {
    if (!c.passed) {
      ++short_targets;
      EXPECT_NE(c.name.find("5.6 Hz"), std::string::npos) << c.name;
      EXPECT_LT(c.value, o.target_damping);
      EXPECT_GT(c.value, 0.08);
      EXPECT_EQ(c.limit, o.target_damping);
    }
  }
  EXPECT_EQ(short_targets, 1);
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
  const Verdict v = validate(sys, dc.value(), o);
  EXPECT_TRUE(v.valid) << v.failures();
}

// exact_dc zeroes the DC gain of the designed mode's blended response L C (sI - A)^-1 B K. The
// blend carries no rigid-body output (L C V = 0), so that is its non-rigid part's DC gain; it is
// taken relative to ||L C|| ||A^-1 B K||. On 20 sensors the blend cannot isolate the mode, so
// the default rule leaves a DC gain (2e-4 relative) for exact_dc to remove; on the 24 of the
// default model both rules give ~1e-16 and could not tell the option from its absence.
TEST(Synthesis, ExactDcZeroesTheBlendedDcGain) {
  test::SyntheticSpec spec;
  spec.sensors = 20;
  const lti::StateSpace sys = test::make_aeroelastic_model(spec);
  SynthesisOptions o;
  o.targets.frequencies_hz = {8.0};
  const auto relative_dc = [&](AlphaRule rule) {
    o.alpha_rule = rule;
    const auto gains = synthesize(sys, o);
    if (!gains.ok() || gains->modes.size() != 1) {
      ADD_FAILURE() << (gains.ok() ? "not one mode designed" : gains.error().message);
      return std::numeric_limits<double>::quiet_NaN();
    }
    const ModeGain& g = gains->modes[0];
    const Eigen::VectorXd x = sys.A.fullPivLu().solve(sys.B * g.K);
    return std::abs((g.L * sys.C * x).value()) / ((g.L * sys.C).norm() * x.norm());
  };
  EXPECT_LT(relative_dc(AlphaRule::exact_dc), 1e-12);
  EXPECT_GT(relative_dc(AlphaRule::zero_at_origin), 1e-5);
}

// Where the fit misses the goal the automatic rule designs both blend families; the one it does
// not choose, handed back for the search to try next, is bit for bit that family's own design,
// also from a fresh set-up (the modal filter's blends are built once per set-up and reused).
TEST(Synthesis, TheBlendFamilyNotChosenIsThatFamilysOwnDesign) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  SynthesisOptions o;
  o.targets.frequencies_hz = {5.6};
  o.max_mode_gain = 3.0;  // the goal out of reach of both families
  const std::vector<Eigen::Index> inputs = synthesis_inputs(sys, o).value();
  const CanonicalModel c =
      canonical_basis(sys, inputs, o.rigid_max_rad_s, o.rank_tolerance, o.state_basis).value();
  const cd target = select_targets(sys, o).value().at(0).pole;
  const PreparedMode prepared = PreparedMode::create(c.sys, inputs, c.split, target, o).value();
  std::optional<ModeDesign> other;
  auto chosen = design_mode(prepared, c.sys, c.split, {}, o, &other);
  ASSERT_TRUE(chosen.ok()) << chosen.error().message;
  ASSERT_TRUE(other.has_value());
  EXPECT_NE(other->blend, chosen->blend);
  // Each family's design, chosen or handed back, again on the prepared set-up and on a fresh one.
  for (const ModeDesign* d : {&chosen.value(), &other.value()}) {
    SynthesisOptions family = o;
    family.blend_rule = d->blend;
    for (auto own : {design_mode(prepared, c.sys, c.split, {}, family),
                     design_mode(c.sys, inputs, c.split, target, {}, family)}) {
      ASSERT_TRUE(own.ok()) << own.error().message;
      EXPECT_EQ(own->rho, d->rho);
      EXPECT_EQ((own->K - d->K).norm(), 0.0);
      EXPECT_EQ((own->L - d->L).norm(), 0.0);
      EXPECT_EQ(own->pole_closed, d->pole_closed);
    }
  }
  // A set-up whose modal blends were built for another blend_ridge designs as a fresh one.
  SynthesisOptions ridge = o;
  ridge.blend_rule = BlendRule::modal_filter;
  ridge.blend_ridge = 10.0 * o.blend_ridge;
  auto reused = design_mode(prepared, c.sys, c.split, {}, ridge);
  auto fresh = design_mode(c.sys, inputs, c.split, target, {}, ridge);
  ASSERT_TRUE(reused.ok() && fresh.ok());
  EXPECT_EQ((reused->K - fresh->K).norm(), 0.0);
  EXPECT_EQ((reused->L - fresh->L).norm(), 0.0);
  const ModeDesign& modal = chosen->blend == BlendRule::modal_filter ? *chosen : *other;
  EXPECT_NE((reused->L - modal.L).norm(), 0.0);  // the ridge did change the blend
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

TEST(Synthesis, ExplicitFrequenciesPickNearestStructuralMode) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  auto targets = select_targets(sys, [] {
    SynthesisOptions o;
    o.targets.frequencies_hz = {10.3, 5.3};
    return o;
  }());
  ASSERT_TRUE(targets.ok()) << targets.error().message;
  ASSERT_EQ(targets->size(), 2u);
  EXPECT_NEAR((*targets)[0].frequency_hz, 5.6, 0.3);  // sorted by frequency
  EXPECT_NEAR((*targets)[1].frequency_hz, 9.8, 0.3);
  EXPECT_DOUBLE_EQ((*targets)[1].requested_hz, 10.3);
}

// The synthesis ranks the modes by the couplings its canonical basis was built from; the targets
// are the ones select_targets finds from an eigenbasis of the model itself, in either rule.
TEST(Synthesis, TargetsFromTheCanonicalBasisAreThoseOfTheModel) {
  test::SyntheticSpec spec;
  spec.sensors = 16;
  const lti::StateSpace sys = test::make_aeroelastic_model(spec);
  for (StateBasis rule : {StateBasis::modal_inputs, StateBasis::modal_balanced}) {
    SynthesisOptions o;
    o.targets.band_max_hz = 20.0;
    o.targets.damping_threshold = 0.05;
    o.targets.min_relative_peak = 0.2;  // some modes are left below it: the ranking decides
    o.state_basis = rule;
    auto own = select_targets(sys, o);
    auto gains = synthesize(sys, o);
    ASSERT_TRUE(own.ok() && gains.ok());
    std::vector<TargetMode> used;
    for (const ModeGain& m : gains->modes)
      used.push_back(m.target);
    for (const LeftOutMode& m : gains->left_out)
      used.push_back(m.target);
    std::sort(used.begin(), used.end(), [](const TargetMode& a, const TargetMode& b) {
      return a.frequency_hz < b.frequency_hz;
    });
    ASSERT_EQ(used.size(), own->size());
    for (size_t k = 0; k < used.size(); ++k) {
      EXPECT_NEAR(std::abs(used[k].pole - (*own)[k].pole), 0.0, 1e-9 * std::abs((*own)[k].pole));
      EXPECT_NEAR(used[k].peak, (*own)[k].peak, 1e-9 * (*own)[k].peak);
    }
  }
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
  EXPECT_FALSE(v.goals_met());
  ASSERT_EQ(v.goals.size(), 1u);
  EXPECT_FALSE(v.goals[0].passed) << v.goals[0].detail;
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

// The same model in other state coordinates x = T z: (T^-1 A T, T^-1 B, C T, D).
lti::StateSpace in_coordinates(const lti::StateSpace& sys, const Eigen::MatrixXd& T) {
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(T);
  lti::StateSpace out = sys;
  out.A = lu.solve(sys.A * T);
  out.B = lu.solve(sys.B);
  out.C = sys.C * T;
  return out;
}

// Largest distance from a pole of a to the nearest pole of b, relative to |pole| (>= 1 rad/s),
// over the poles of a with |pole| in [from, to).
double pole_mismatch(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b, double from = 0.0,
                     double to = std::numeric_limits<double>::infinity()) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::abs(a(i)) < from || std::abs(a(i)) >= to)
      continue;
    double d = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < b.size(); ++j)
      d = std::min(d, std::abs(a(i) - b(j)));
    worst = std::max(worst, d / std::max(1.0, std::abs(a(i))));
  }
  return worst;
}

// A random well-conditioned T (Q1 diag(10^[-0.5, 0.5]) Q2, condition number <= 10) and a badly
// scaled diagonal one (1e-3 .. 1e3).
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> state_transformations(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto orthogonal = [&] {
    const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return N(rng); });
    return Eigen::MatrixXd(Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ());
  };
  Eigen::VectorXd spread(n), bad(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    spread(i) = std::pow(10.0, 0.5 * U(rng));
    bad(i) = std::pow(10.0, 3.0 * U(rng));
  }
  return {orthogonal() * spread.asDiagonal() * orthogonal(), Eigen::MatrixXd(bad.asDiagonal())};
}

// The design on sys and on sys in the coordinates of each T: same G (relative 1e-6) and same
// closed-loop poles (relative 1e-8; inside the rigid-body radius 1e-5, since a double pole at the
// origin moves by the square root of the roundoff).
void expect_same_design(const lti::StateSpace& sys, const SynthesisOptions& o,
                        const std::string& what, unsigned seed) {
  auto ref = synthesize(sys, o);
  ASSERT_TRUE(ref.ok()) << what << ": " << ref.error().message;
  auto ref_loop = close_loop(sys, ref->G);
  ASSERT_TRUE(ref_loop.ok()) << what << ": " << ref_loop.error().message;
  auto ref_poles = eigenvalues_of(ref_loop->A);
  ASSERT_TRUE(ref_poles.ok());
  const auto [full, diagonal] = state_transformations(sys.A.rows(), seed);
  for (const Eigen::MatrixXd* T : {&full, &diagonal}) {
    const std::string where = what + (T == &full ? ", full T" : ", diagonal T");
    const lti::StateSpace moved = in_coordinates(sys, *T);
    auto gains = synthesize(moved, o);
    ASSERT_TRUE(gains.ok()) << where << ": " << gains.error().message;
    EXPECT_LT((gains->G - ref->G).norm(), 1e-6 * ref->G.norm()) << where;
    auto loop = close_loop(moved, gains->G);
    ASSERT_TRUE(loop.ok()) << where << ": " << loop.error().message;
    auto poles = eigenvalues_of(loop->A);
    ASSERT_TRUE(poles.ok());
    const double rigid = o.rigid_max_rad_s;
    EXPECT_LT(pole_mismatch(ref_poles.value(), poles.value(), rigid), 1e-8) << where;
    EXPECT_LT(pole_mismatch(poles.value(), ref_poles.value(), rigid), 1e-8) << where;
    EXPECT_LT(pole_mismatch(ref_poles.value(), poles.value(), 0.0, rigid), 1e-5) << where;
    EXPECT_LT(pole_mismatch(poles.value(), ref_poles.value(), 0.0, rigid), 1e-5) << where;
  }
}

SynthesisOptions three_targets(StateBasis basis) {
  SynthesisOptions o;
  o.state_basis = basis;
  o.targets.frequencies_hz = {5.6, 8.0, 9.8};
  o.targets.damping_threshold = 0.05;  // 9.8 Hz has zeta 0.025: not on the edge of the rule
  return o;
}

// G is m x p: a property of the input-output system. In a canonical basis the design finds the
// same G and the same closed loop whatever state coordinates the model comes in; in the model's
// own basis a badly scaled basis changes the design.
TEST(Synthesis, CanonicalBasisMakesGainIndependentOfStateCoordinates) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  SynthesisOptions fixed = three_targets(StateBasis::modal_inputs);
  fixed.rho = 0.05;
  expect_same_design(sys, three_targets(StateBasis::modal_inputs), "inputs, auto rho", 23);
  expect_same_design(sys, fixed, "inputs, fixed rho", 29);
  expect_same_design(sys, three_targets(StateBasis::modal_balanced), "balanced, auto rho", 31);

  SynthesisOptions o = three_targets(StateBasis::model);
  o.rho = 0.05;
  auto a = synthesize(sys, o);
  auto b = synthesize(in_coordinates(sys, state_transformations(sys.A.rows(), 23).second), o);
  ASSERT_TRUE(a.ok()) << a.error().message;
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_GT((b->G - a->G).norm(), 1e-3 * a->G.norm());
}

// What a modal form alone does not fix: a defective double integrator at the origin (rigid
// block), two identical actuator-like pairs (a repeated pole: any basis of its eigenspace is an
// eigenbasis) and a mode the surfaces cannot reach. (Not covered: a sensor that sees only
// rigid-body states; its scale stays basis-dependent, README "State basis".)
TEST(Synthesis, CanonicalBasisHandlesIntegratorsRepeatedPolesAndUnreachableModes) {
  const lti::StateSpace base = test::make_aeroelastic_model({});
  const Eigen::Index n0 = base.A.rows(), n = n0 + 8, p = base.C.rows() + 3;
  lti::StateSpace sys = base;
  sys.A = Eigen::MatrixXd::Zero(n, n);
  sys.A.topLeftCorner(n0, n0) = base.A;
  sys.A(n0, n0 + 1) = 1.0;  // h' = v, v' = 0.3 q (q: short-period rate state)
  sys.A(n0 + 1, 1) = 0.3;
  const double wa = 2 * std::numbers::pi * 12.0, wu = 2 * std::numbers::pi * 30.0;
  for (Eigen::Index k = 0; k < 2; ++k)  // identical actuators driven by stabilator, aileron
    sys.A.block(n0 + 2 + 2 * k, n0 + 2 + 2 * k, 2, 2) << 0, 1, -wa * wa, -2 * 0.7 * wa;
  sys.A.block(n0 + 6, n0 + 6, 2, 2) << 0, 1, -wu * wu, -2 * 0.03 * wu;  // not driven
  sys.B = Eigen::MatrixXd::Zero(n, 4);
  sys.B.topRows(n0) = base.B;
  sys.B(n0 + 3, 0) = wa * wa;
  sys.B(n0 + 5, 1) = wa * wa;
  sys.C = Eigen::MatrixXd::Zero(p, n);
  sys.C.topLeftCorner(base.C.rows(), n0) = base.C;
  sys.C(p - 3, n0) = 1.0;  // altitude, mounted where it also feels the structure
  sys.C.row(p - 3).head(n0) = 0.1 * base.C.row(1);
  sys.C.block(p - 2, n0 + 2, 1, 4) << 1, 0, 1, 0;  // sum of the actuator positions
  sys.C(p - 1, n0 + 7) = 1.0;                      // the unreachable mode's rate
  sys.C.row(p - 1).head(n0) = 0.1 * base.C.row(0);
  sys.D = Eigen::MatrixXd::Zero(p, 4);
  sys.D.topRows(base.C.rows()) = base.D;
  for (const char* name : {"altitude", "actuators", "unreachable_rate"})
    sys.output_names.push_back(name);
  expect_same_design(sys, three_targets(StateBasis::modal_inputs), "augmented, inputs", 37);
}

// The canonical model is the same system: T_inv T = I, (T_inv A T, T_inv B, C T), the rigid and
// non-rigid blocks decoupled, and the non-rigid block a real modal form (2x2 blocks).
TEST(Synthesis, CanonicalModelIsASimilarityTransformInModalForm) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  const SynthesisOptions o;
  auto used = synthesis_inputs(sys, o);
  ASSERT_TRUE(used.ok());
  auto c = canonical_basis(sys, used.value(), o.rigid_max_rad_s, o.rank_tolerance,
                           StateBasis::modal_inputs);
  ASSERT_TRUE(c.ok()) << c.error().message;
  const Eigen::Index n = sys.A.rows(), r = c->split.V.cols();
  EXPECT_EQ(r, 8);  // short period, Dutch roll, phugoid pairs, roll and spiral
  EXPECT_LT((c->T_inv * c->T - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-10);
  EXPECT_LT((c->T_inv * sys.A * c->T - c->sys.A).norm(), 1e-10 * sys.A.norm());
  EXPECT_LT((c->T_inv * sys.B - c->sys.B).norm(), 1e-10 * sys.B.norm());
  EXPECT_LT((sys.C * c->T - c->sys.C).norm(), 1e-10 * c->sys.C.norm());
  // Beyond the first off-diagonals (the 2x2 blocks of the pairs) the non-rigid block is zero.
  const Eigen::MatrixXd An = c->sys.A.bottomRightCorner(n - r, n - r);
  double outside = 0.0;
  for (Eigen::Index i = 0; i < An.rows(); ++i) {
    for (Eigen::Index j = 0; j < An.cols(); ++j) {
      if (std::abs(i - j) > 1)
        outside = std::max(outside, std::abs(An(i, j)));
    }
  }
  EXPECT_LT(outside, 1e-9 * An.norm());
  EXPECT_EQ(c->sys.A.topRightCorner(r, n - r).norm(), 0.0);
  EXPECT_EQ(c->sys.A.bottomLeftCorner(n - r, r).norm(), 0.0);
}

// A repeated pole (members equal within the grouping tolerance, 1e-8 relative; here 2e-10, as
// roundoff leaves them) with another pole of the same modulus sorted between its members in the
// |lambda| order: a pair (other damping) or a real pole. The members still form one eigenspace,
// whose canonical basis makes their input couplings y B orthonormal (one at a time they would
// only be unit rows, 0.71 apart).
TEST(Synthesis, CanonicalBasisGroupsARepeatedPoleAcrossAnEqualModulusPole) {
  const double w = 5.0, sigma = -0.5, omega = std::sqrt(w * w - sigma * sigma);
  for (const bool between_is_real : {false, true}) {
    // Rigid pole -0.1, the repeated pair at |lambda| = 5 and 5 (1 + 2e-10), between them
    // |lambda| = 5 (1 + 1e-10).
    const Eigen::Index n = between_is_real ? 6 : 7;
    lti::StateSpace sys;
    sys.A = Eigen::MatrixXd::Zero(n, n);
    sys.A(0, 0) = -0.1;
    for (Eigen::Index k = 0; k < 2; ++k) {
      const double f = k == 0 ? 1.0 : 1.0 + 2e-10;
      sys.A.block(1 + 2 * k, 1 + 2 * k, 2, 2) << f * sigma, f * omega, -f * omega, f * sigma;
    }
    const double wq = w * (1.0 + 1e-10);
    if (between_is_real) {
      sys.A(5, 5) = -wq;
    } else {
      const double sq = -2.0;
      sys.A.block(5, 5, 2, 2) << sq, std::sqrt(wq * wq - sq * sq), -std::sqrt(wq * wq - sq * sq),
          sq;
    }
    sys.B = Eigen::MatrixXd::Zero(n, 2);
    sys.B.row(0) << 0.3, 0.2;
    sys.B.row(1) << 1.0, 0.0;  // couplings of the repeated pair's members: [1, 0], [1, 1] / sqrt 2
    sys.B.row(3) << 1.0, 1.0;
    sys.B.row(5) << 0.4, 0.7;
    sys.C = Eigen::MatrixXd::Zero(3, n);
    for (Eigen::Index i = 0; i < 3; ++i) {
      for (Eigen::Index j = 0; j < n; ++j)
        sys.C(i, j) = std::cos(1.0 + 3.0 * static_cast<double>(i) + static_cast<double>(j));
    }
    sys.D = Eigen::MatrixXd::Zero(3, 2);
    // The premise: in the |lambda| order the middle of the three poles at 5 is the other one.
    const Eigen::VectorXcd poles = sys.A.eigenvalues();
    std::vector<cd> at_five;
    for (const cd& p : poles) {
      if (std::abs(p) > 1.0 && p.imag() >= 0.0)
        at_five.push_back(p);
    }
    std::sort(at_five.begin(), at_five.end(), [](cd a, cd b) { return std::abs(a) < std::abs(b); });
    ASSERT_EQ(at_five.size(), 3u);
    EXPECT_NEAR(at_five[0].real(), sigma, 1e-9);
    EXPECT_GT(std::abs(at_five[1].real() - sigma), 1.0);
    EXPECT_NEAR(at_five[2].real(), sigma, 1e-9);
    auto c = canonical_basis(sys, {0, 1}, 1.0, 1e-10, StateBasis::modal_inputs);
    ASSERT_TRUE(c.ok()) << c.error().message;
    ASSERT_EQ(c->split.V.cols(), 1);
    // The repeated pair's coordinates: the 2x2 diagonal blocks with real part sigma.
    std::vector<Eigen::RowVectorXcd> couplings;
    for (Eigen::Index i = 1; i + 1 < n; ++i) {
      const double re = 0.5 * (c->sys.A(i, i) + c->sys.A(i + 1, i + 1));
      if (std::abs(c->sys.A(i + 1, i)) > 1.0 && std::abs(re - sigma) < 1e-6) {
        // Real form rows sqrt2 Re(y B), -sqrt2 Im(y B).
        couplings.push_back((c->sys.B.row(i).cast<cd>() - cd(0.0, 1.0) * c->sys.B.row(i + 1)) /
                            std::numbers::sqrt2);
        ++i;
      }
    }
    ASSERT_EQ(couplings.size(), 2u) << "real between: " << between_is_real;
    EXPECT_NEAR(couplings[0].norm(), 1.0, 1e-9);
    EXPECT_NEAR(couplings[1].norm(), 1.0, 1e-9);
    EXPECT_LT(std::abs(couplings[0].dot(couplings[1])), 1e-9)
        << "real between: " << between_is_real << ", inner product "
        << std::abs(couplings[0].dot(couplings[1]));
  }
}

// A rigid and a non-rigid pole within roundoff of each other on either side of the rigid-body
// radius: LAPACK dtrsyl reports info 1 (it solved a perturbed equation; the decoupling would be
// X ~ 1 / 1.1e-16), which is an error, not a basis; apart, the same coupling decouples.
TEST(Synthesis, CanonicalBasisRejectsRigidAndNonRigidPolesAtTheSameValue) {
  lti::StateSpace sys;
  sys.A.resize(2, 2);
  const double rigid = -std::nextafter(1.0, 0.0);  // |lambda| < 1 (the radius): rigid
  sys.A << rigid, 1.0, 0.0, -1.0;
  sys.B = Eigen::MatrixXd::Ones(2, 1);
  sys.C = Eigen::MatrixXd::Ones(1, 2);
  sys.D = Eigen::MatrixXd::Zero(1, 1);
  auto c = canonical_basis(sys, {0}, 1.0, 1e-10, StateBasis::modal_inputs);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("share (near) eigenvalues (LAPACK dtrsyl info 1)"),
            std::string::npos)
      << c.error().message;
  SynthesisOptions o;
  o.rigid_max_rad_s = 1.0;
  auto gains = synthesize(sys, o);
  ASSERT_FALSE(gains.ok());
  EXPECT_NE(gains.error().message.find("dtrsyl info 1"), std::string::npos)
      << gains.error().message;
  sys.A(1, 1) = -1.5;
  auto apart = canonical_basis(sys, {0}, 1.0, 1e-10, StateBasis::modal_inputs);
  ASSERT_TRUE(apart.ok()) << apart.error().message;
  EXPECT_EQ(apart->split.V.cols(), 1);
}

// The sensor scales see only the synthesis inputs: feed-through from an input that is not one
// (throttle) leaves the canonical basis unchanged.
TEST(Synthesis, CanonicalBasisIgnoresFeedThroughOfOtherInputs) {
  lti::StateSpace sys = test::make_aeroelastic_model({});
  const SynthesisOptions o;
  auto used = synthesis_inputs(sys, o);
  ASSERT_TRUE(used.ok());
  const Eigen::Index throttle = sys.B.cols() - 1;
  ASSERT_EQ(std::count(used->begin(), used->end(), throttle), 0);
  for (StateBasis rule : {StateBasis::modal_inputs, StateBasis::modal_balanced}) {
    auto a = canonical_basis(sys, used.value(), o.rigid_max_rad_s, o.rank_tolerance, rule);
    lti::StateSpace fed = sys;
    fed.D.col(throttle).setConstant(10.0);
    auto b = canonical_basis(fed, used.value(), o.rigid_max_rad_s, o.rank_tolerance, rule);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ((a->T - b->T).norm(), 0.0) << static_cast<int>(rule);
  }
}

// The rho search's narrowing keeps the bracket property, reaches the ratio tolerance, needs fewer
// evaluations than bisection (7 from a decade to 1.02) on a smooth crossing, passes errors on, and
// rejects a ratio tolerance the bracket can never reach (<= 1) without probing.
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

  evaluations = 0;
  auto unreachable = narrow_crossing(start, std::nullopt, 1.0, value);
  ASSERT_FALSE(unreachable.ok());
  EXPECT_NE(unreachable.error().message.find("ratio"), std::string::npos)
      << unreachable.error().message;
  EXPECT_EQ(evaluations, 0);
}

// The probe cap: a step-like crossing (values 1e-12 below it, -1 above) sends every
// interpolation next to the low end, so each halving of the bracket takes three probes; to a
// ratio of 1 + 1e-9 from a decade that is 85 probes (bisection alone: 32), so the search stops at
// 64 with the reason instead of probing on. To 1.02 the same function closes in 16.
TEST(CrossingSearch, StopsAndReportsAfter64Probes) {
  auto f = [](double rho) { return rho < 2.79 ? 1e-12 : -1.0; };
  int evaluations = 0;
  auto value = [&](double rho) -> Result<double> {
    ++evaluations;
    return f(rho);
  };
  const CrossingBracket start{{1.0, f(1.0)}, {10.0, f(10.0)}};
  auto capped = narrow_crossing(start, std::nullopt, 1.0 + 1e-9, value);
  ASSERT_FALSE(capped.ok());
  EXPECT_EQ(evaluations, 64);
  EXPECT_NE(capped.error().message.find("not narrowed to"), std::string::npos)
      << capped.error().message;
  EXPECT_NE(capped.error().message.find("in 64 probes"), std::string::npos)
      << capped.error().message;
  evaluations = 0;
  auto coarse = narrow_crossing(start, std::nullopt, 1.02, value);
  ASSERT_TRUE(coarse.ok()) << coarse.error().message;
  EXPECT_EQ(evaluations, 16);
  EXPECT_LE(coarse->lo.rho, 2.79);
  EXPECT_GT(coarse->hi.rho, 2.79);
}

}  // namespace
}  // namespace midaas::synthesis
