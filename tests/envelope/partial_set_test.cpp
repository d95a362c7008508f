// The search for the best damping inside the envelope (synthesize with a judge): a target whose
// goal design the judge refuses gets less gain, one that cannot gain damping safely is left out
// while the others are still designed, and the real envelope's judge on a model declaring its
// actuators keeps the set's activity within the bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <numbers>

#include "adapt/envelope/candidate_envelope.hpp"
#include "adapt/envelope/safe_design.hpp"
#include "adapt/envelope/validation.hpp"
#include "adapt/lti/model_file.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "tests/support/reordered_inputs.hpp"
#include "tests/synthesis/synthetic_models.hpp"

namespace midaas::envelope {
namespace {

using synthesis::CandidateJudgement;
using synthesis::GoalStatus;
using synthesis::TrackedMode;

SynthesisOptions four_targets() {
  SynthesisOptions o;
  o.targets.band_max_hz = 20.0;
  o.targets.damping_threshold = 0.05;
  return o;
}

double hz(std::complex<double> p) {
  return std::abs(p) / (2.0 * std::numbers::pi);
}

TEST(PartialSet, AGainBoundTheJudgeSetsGivesTheBestDampingBelowIt) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  auto unbounded = synthesis::synthesize(sys, four_targets());
  ASSERT_TRUE(unbounded.ok()) << unbounded.error().message;
  const double bound = 0.5 * unbounded->G.norm();
  auto judge = [&](const Eigen::MatrixXd& G, const std::vector<TrackedMode>&) {
    return G.norm() <= bound ? CandidateJudgement{true, ""}
                             : CandidateJudgement{false, "||G|| above the test's bound"};
  };
  auto g = synthesis::synthesize(sys, four_targets(), {}, {}, judge);
  ASSERT_TRUE(g.ok()) << g.error().message;
  EXPECT_LE(g->G.norm(), bound);
  int best_safe = 0;
  for (const auto& m : g->modes) {
    if (m.status == GoalStatus::best_safe) {
      ++best_safe;
      EXPECT_EQ(m.binding, "||G|| above the test's bound");
      EXPECT_GT(synthesis::damping_of(m.design.pole_closed), m.target.damping);
    }
  }
  EXPECT_GE(best_safe, 1);
}

TEST(PartialSet, AModeThatCannotGainDampingSafelyIsLeftOutAndTheOthersAreDesigned) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  // Refuses any candidate that moves the 9.8 Hz mode at all.
  auto judge = [](const Eigen::MatrixXd&, const std::vector<TrackedMode>& modes) {
    for (const TrackedMode& t : modes) {
      if (std::abs(hz(t.open) - 9.8) < 0.2 && std::abs(t.closed - t.open) > 1e-9)
        return CandidateJudgement{false, "the 9.8 Hz mode may not move"};
    }
    return CandidateJudgement{true, ""};
  };
  SynthesisOptions o = four_targets();
  o.targets.frequencies_hz = {5.6, 9.8};
  auto g = synthesis::synthesize(sys, o, {}, {}, judge);
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_EQ(g->left_out.size(), 1u);
  EXPECT_NEAR(g->left_out[0].target.frequency_hz, 9.8, 0.2);
  EXPECT_NE(g->left_out[0].reason.find("the 9.8 Hz mode may not move"), std::string::npos)
      << g->left_out[0].reason;
  ASSERT_EQ(g->modes.size(), 1u);
  EXPECT_NEAR(g->modes[0].target.frequency_hz, 5.6, 0.2);
  EXPECT_GT(g->G.norm(), 0.0);
}

// Spill-over spares a target still to come: its own design will add damping. When it is then
// left out, the designs before it must not have taken its damping below the rule. A random model
// of the foreign-model trial (12 states, 2 inputs, 8 outputs): the 9.39 Hz design took 10.03 Hz
// from zeta 0.0201 to 0.0069 while it was spared, 10.03 Hz was then left out, and no safe set was
// written. Now the pass runs again with 10.03 Hz judged from the first design on.
TEST(PartialSet, ATargetLeftOutLaterKeepsTheDampingTheDesignsBeforeItWouldTake) {
  auto sys = lti::read_model(MIDAAS_SOURCE_DIR "/tests/envelope/data/spared_target_left_out.mat");
  ASSERT_TRUE(sys.ok()) << sys.error().message;
  auto d = design_inside_envelope(*sys, {}, {}, {}, {}, SynthesisOptions{});
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_TRUE(d->verdict.valid) << d->verdict.failures();
  const bool repeated =
      std::any_of(d->gains.times.begin(), d->gains.times.end(),
                  [](const auto& t) { return t.stage.find("(guarded 1)") != std::string::npos; });
  EXPECT_TRUE(repeated) << "the first pass did not leave 10.03 Hz out below the rule";
  EXPECT_FALSE(d->gains.modes.empty());
}

// A target designed to its goal and then taken below it by the later targets' closures has not
// met its goal: its status says so, as the verdict does (the console and the gain file's JSON
// said "goal met" beside a closed-loop zeta of 0.0954; found by the foreign-model trial). With 20
// sensors, no nesting margin and no re-sweep, the later closures pull 8 and 9.8 Hz below.
TEST(PartialSet, AGoalPulledBelowByLaterClosuresIsNotReportedMet) {
  test::SyntheticSpec spec;
  spec.sensors = 20;
  spec.seed = 1;
  const lti::StateSpace sys = test::make_aeroelastic_model(spec);
  SynthesisOptions o = four_targets();
  o.damping_margin = 0.0;
  o.max_nesting_sweeps = 1;
  auto d = design_inside_envelope(sys, {}, {}, {}, {}, o);
  ASSERT_TRUE(d.ok()) << d.error().message;
  int pulled = 0;
  for (const auto& m : d->gains.modes) {
    const double zeta = d->verdict.closed_damping(m.target.pole);
    EXPECT_EQ(m.status == GoalStatus::met, zeta >= o.target_damping)
        << m.target.frequency_hz << " Hz: " << synthesis::goal_status_name(m.status) << ", zeta "
        << zeta;
    pulled += m.binding.find("later targets' closures") != std::string::npos;
  }
  EXPECT_GE(pulled, 1) << "no target was pulled below its goal here";
}

// The search judges the verdict's bound on ||G||_2 too. With the inputs in units 1e4 times
// smaller the same design needs gains 1e4 times larger: the search handed the verdict sets it
// then refused for the gain norm, and no set was written (the foreign-model trial, B x 1e-4).
TEST(PartialSet, TheSearchStaysWithinTheGainNormBound) {
  lti::StateSpace sys = test::make_aeroelastic_model({});
  sys.B *= 1e-4;
  auto d = design_inside_envelope(sys, {}, {}, {}, {}, four_targets());
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_TRUE(d->verdict.valid) << d->verdict.failures();
  EXPECT_LE(d->verdict.gain_norm, four_targets().validation.max_gain_norm);
  const bool bound = std::any_of(d->gains.modes.begin(), d->gains.modes.end(), [](const auto& m) {
    return m.binding.find("gain norm") != std::string::npos;
  });
  EXPECT_TRUE(bound) << "the gain norm bound did not bind here";
}

double abs_cos(const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b) {
  return std::abs(a.dot(b)) / (a.norm() * b.norm());
}

// The judge refuses every candidate whose blend is nearer the goal design's family than the other
// family's: the target, once left out, is now designed on the other family. With 16 sensors the
// fit and the modal filter of the 5.6 Hz mode differ by 8 degrees (with 24 they coincide).
TEST(PartialSet, ATargetRefusedOnOneBlendFamilyIsSearchedOnTheOther) {
  test::SyntheticSpec spec;
  spec.sensors = 16;
  const lti::StateSpace sys = test::make_aeroelastic_model(spec);
  SynthesisOptions o = four_targets();
  o.targets.frequencies_hz = {5.6};
  auto plain = synthesis::synthesize(sys, o);
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  ASSERT_EQ(plain->modes.size(), 1u);
  const synthesis::BlendRule refused = plain->modes[0].design.blend;
  const synthesis::BlendRule other = refused == synthesis::BlendRule::fit
                                         ? synthesis::BlendRule::modal_filter
                                         : synthesis::BlendRule::fit;
  SynthesisOptions on_other = o;
  on_other.blend_rule = other;
  auto alternative = synthesis::synthesize(sys, on_other);
  ASSERT_TRUE(alternative.ok()) << alternative.error().message;
  const Eigen::RowVectorXd L_refused = plain->modes[0].L;
  const Eigen::RowVectorXd L_other = alternative->modes[0].L;
  ASSERT_LT(abs_cos(L_refused, L_other), 0.995) << "the two families blend alike here";
  const synthesis::CandidateJudge judge(
      [&](const synthesis::PartialSet& set, const std::vector<TrackedMode>&) {
        return abs_cos(set.L, L_refused) > abs_cos(set.L, L_other)
                   ? CandidateJudgement{false, "the goal family's blend"}
                   : CandidateJudgement{true, ""};
      });
  auto g = synthesis::synthesize(sys, o, {}, {}, judge);
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_EQ(g->modes.size(), 1u) << (g->left_out.empty() ? "" : g->left_out[0].reason);
  EXPECT_EQ(g->modes[0].design.blend, other);
  EXPECT_GT(synthesis::damping_of(g->modes[0].design.pole_closed),
            g->modes[0].target.damping + o.min_damping_gain);
}

// A design the judge calls safe that gains less than min_damping_gain is no design, even when it
// is the goal's own (a stalled K/L iteration can hand one back that gains nothing).
TEST(PartialSet, ASafeDesignGainingTooLittleIsLeftOut) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  SynthesisOptions o = four_targets();
  o.targets.frequencies_hz = {5.6};
  o.min_damping_gain = 0.5;  // more than any design here gains
  auto g = synthesis::synthesize(
      sys, o, {}, {},
      [](const Eigen::MatrixXd&, const std::vector<TrackedMode>&) { return CandidateJudgement{}; });
  ASSERT_TRUE(g.ok()) << g.error().message;
  EXPECT_TRUE(g->modes.empty());
  ASSERT_EQ(g->left_out.size(), 1u);
  EXPECT_NE(g->left_out[0].reason.find("less than 0.5"), std::string::npos)
      << g->left_out[0].reason;
}

// Damping falls as rho rises along a family, so a refused design that already gains too little
// ends the search: every safe one would gain less still.
TEST(PartialSet, ARefusedDesignGainingTooLittleEndsTheSearch) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  SynthesisOptions o = four_targets();
  o.targets.frequencies_hz = {5.6};
  o.min_damping_gain = 0.5;  // more than any design here gains
  int calls = 0;
  auto g = synthesis::synthesize(sys, o, {}, {},
                                 [&](const Eigen::MatrixXd&, const std::vector<TrackedMode>&) {
                                   ++calls;
                                   return CandidateJudgement{false, "refused by the test"};
                                 });
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_EQ(g->left_out.size(), 1u);
  EXPECT_NE(g->left_out[0].reason.find("not yet safe gains only"), std::string::npos)
      << g->left_out[0].reason;
  EXPECT_EQ(calls, 2) << "the goal design of each blend family, nothing more";
}

// With the activity figure beside the verdict, the search interpolates where the bound is met
// instead of bisecting: fewer candidates, the same best damping to within safe_rho_ratio.
TEST(PartialSet, TheSafeBoundaryIsInterpolatedOnTheBindingFigure) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  SynthesisOptions o = four_targets();
  o.targets.frequencies_hz = {5.6};
  auto unbounded = synthesis::synthesize(sys, o);
  ASSERT_TRUE(unbounded.ok()) << unbounded.error().message;
  const double bound = 0.3 * unbounded->G.norm();
  const auto run = [&](bool with_figure, int& calls) {
    return synthesis::synthesize(
        sys, o, {}, {}, [&](const Eigen::MatrixXd& G, const std::vector<TrackedMode>&) {
          ++calls;
          CandidateJudgement j{G.norm() <= bound, G.norm() <= bound ? "" : "activity"};
          if (with_figure) {  // an activity share proportional to the gain, bounded at 0.25
            j.activity_share = 0.25 * G.norm() / bound;
            j.activity_bound = 0.25;
          }
          return j;
        });
  };
  int bisected = 0, interpolated = 0;
  auto b = run(false, bisected);
  auto i = run(true, interpolated);
  ASSERT_TRUE(b.ok() && i.ok());
  ASSERT_EQ(b->modes.size(), 1u);
  ASSERT_EQ(i->modes.size(), 1u);
  EXPECT_LE(i->G.norm(), bound);
  std::cout << "candidates judged: " << bisected << " bisecting, " << interpolated
            << " interpolating\n";
  EXPECT_LT(interpolated, bisected);
  EXPECT_LE(i->modes[0].design.rho / b->modes[0].design.rho, o.safe_rho_ratio);
  EXPECT_GE(i->modes[0].design.rho / b->modes[0].design.rho, 1.0 / o.safe_rho_ratio);
}

TEST(PartialSet, WithoutAJudgeTheGoalAloneIsDesigned) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  auto plain = synthesis::synthesize(sys, four_targets());
  auto passing = synthesis::synthesize(
      sys, four_targets(), {}, {},
      [](const Eigen::MatrixXd&, const std::vector<TrackedMode>&) { return CandidateJudgement{}; });
  ASSERT_TRUE(plain.ok() && passing.ok());
  EXPECT_EQ(plain->G, passing->G) << "a judge that passes everything changes nothing";
  for (const auto& m : plain->modes)
    EXPECT_EQ(m.status, GoalStatus::met);
}

// An unstable (flutter) mode is designed first and stabilised inside the envelope: the default
// synthesis with the envelope's judge gives a safe set whose closed loop is stable.
TEST(PartialSet, AFlutterModeIsStabilisedInsideTheEnvelope) {
  test::SyntheticSpec spec;
  spec.modes[1].zeta = -0.03;  // 8 Hz flutter
  const lti::StateSpace sys = test::make_aeroelastic_model(spec);
  ASSERT_GT(sys.A.eigenvalues().real().maxCoeff(), 0.0);
  const SynthesisOptions o;
  auto judge = CandidateEnvelope::create(sys, {}, {}, {}, o);
  ASSERT_TRUE(judge.ok()) << judge.error().message;
  auto g = synthesis::synthesize(sys, o, {}, {}, judge->judge());
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_FALSE(g->modes.empty());
  EXPECT_NEAR(g->modes[0].target.frequency_hz, 8.0, 0.3);
  EXPECT_GT(g->modes[0].target.pole.real(), 0.0);
  const Verdict v = validate(sys, *g, o);
  EXPECT_TRUE(v.valid) << v.failures();
  EXPECT_LT(v.closed_loop_abscissa, 0.0);
}

// The D != 0 model whose 8 Hz K/L iteration stalls (tests/synthesis/kl_iteration_test.cpp) with
// 5.6 Hz beside it, designed as `midaas synth` does: a valid set is written. Measured: 5.6 Hz best
// safe at zeta 0.066 (aileron gain margin binds), 8 Hz left out: its stalled design (zeta 0.092)
// and the converged ones above it leave the aileron loop below 6 dB (5.2 dB at the last probe),
// as before the stalled-design fallback (0.0535 modal filter, -0.27 dB).
TEST(PartialSet, AModeWhoseKLIterationStallsLeavesAValidSet) {
  test::SyntheticSpec spec;
  spec.sensors = 16;
  spec.modes[1].zeta = 0.032;
  const lti::StateSpace sys = test::make_aeroelastic_model(spec);
  SynthesisOptions o;
  o.targets.frequencies_hz = {5.6, 8.0};
  auto d = design_inside_envelope(sys, {}, {}, {}, {}, o);
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_TRUE(d->verdict.valid) << d->verdict.failures();
  const synthesis::GainSet& g = d->gains;
  ASSERT_EQ(g.modes.size(), 1u);
  ASSERT_EQ(g.left_out.size(), 1u);
  EXPECT_NEAR(g.modes[0].target.frequency_hz, 5.6, 0.2);
  EXPECT_GT(synthesis::damping_of(g.modes[0].design.pole_closed),
            g.modes[0].target.damping + o.min_damping_gain);
  for (const auto& l : g.left_out) {
    EXPECT_NEAR(l.target.frequency_hz, 8.0, 0.3);
    EXPECT_NE(l.reason.find("no damping gain inside the envelope"), std::string::npos) << l.reason;
  }
}

// The judge with a nominal model: a model whose actuators act the other way refuses a candidate
// the design model accepts; the same airframe with its inputs in another order judges alike
// (rows go by name).
TEST(PartialSet, TheJudgeAlsoJudgesEachNominalModelByInputName) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  auto g = synthesis::synthesize(sys, four_targets());
  ASSERT_TRUE(g.ok()) << g.error().message;
  const SynthesisOptions o = four_targets();
  auto verdict_of = [&](const lti::StateSpace& nominal) {
    auto judge = CandidateEnvelope::create(sys, {}, {}, {{nominal, {}, {}, "nominal"}}, o);
    EXPECT_TRUE(judge.ok()) << judge.error().message;
    return (*judge)(g->G, {});
  };
  lti::StateSpace reversed = sys;
  reversed.B = -reversed.B;
  reversed.D = -reversed.D;
  const CandidateJudgement refused = verdict_of(reversed);
  EXPECT_FALSE(refused.safe);
  EXPECT_NE(refused.binding.find("on nominal"), std::string::npos) << refused.binding;
  const lti::StateSpace permuted = test::with_inputs_reordered(sys, {2, 0, 3, 1});
  const CandidateJudgement same = verdict_of(permuted);
  const CandidateJudgement alone = verdict_of(sys);
  EXPECT_EQ(same.safe, alone.safe) << same.binding;
  EXPECT_NEAR(same.spill_margin, alone.spill_margin, 1e-9);
}

// Explicit frequencies pick the nearest structural mode whatever its damping, and only within the
// match tolerance.
TEST(PartialSet, AnExplicitFrequencyPicksTheNearestModeHoweverDamped) {
  test::SyntheticSpec spec;
  spec.modes[1].zeta = 0.032;  // above the automatic threshold
  const lti::StateSpace sys = test::make_aeroelastic_model(spec);
  SynthesisOptions o = four_targets();
  o.targets.damping_threshold = 0.025;
  o.targets.frequencies_hz = {5.6, 8.0, 9.8};
  auto targets = synthesis::select_targets(sys, o);
  ASSERT_TRUE(targets.ok()) << targets.error().message;
  ASSERT_EQ(targets->size(), 3u);
  EXPECT_NEAR((*targets)[1].frequency_hz, 8.0, 0.3);
  EXPECT_NEAR((*targets)[1].damping, 0.032, 0.005);
  o.targets.frequencies_hz = {7.0};  // 12 % from 8.0, 25 % from 5.6
  auto far = synthesis::select_targets(sys, o);
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.error().message.find("no structural mode within 10 % of 7 Hz"), std::string::npos)
      << far.error().message;
}

}  // namespace
}  // namespace midaas::envelope
