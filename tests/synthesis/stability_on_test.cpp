// The stability check on another model (stability_on, `midaas synth --check-on`): the gain set's
// closed loop on a second model of the aircraft, its rows matched to that model's inputs by name.
#include <gtest/gtest.h>

#include "adapt/synthesis/synthesize.hpp"
#include "adapt/synthesis/validation.hpp"
#include "synthetic_models.hpp"

namespace midaas::synthesis {
namespace {

SynthesisOptions four_targets() {
  SynthesisOptions o;  // as in synthesis_test.cpp: this model's modes are spread wider
  o.targets.band_max_hz = 20.0;
  o.targets.damping_threshold = 0.05;
  return o;
}

struct Designed {
  lti::StateSpace sys;
  GainSet gains;
  Verdict verdict;
};

Designed designed() {
  Designed d{test::make_aeroelastic_model({}), {}, {}};
  auto g = synthesize(d.sys, four_targets());
  EXPECT_TRUE(g.ok()) << g.error().message;
  if (g.ok())
    d.gains = std::move(g).value();
  d.verdict = validate(d.sys, d.gains, four_targets());
  return d;
}

TEST(StabilityOn, TheDesignModelItselfGivesTheVerdictsStability) {
  const Designed d = designed();
  ASSERT_TRUE(d.verdict.valid) << d.verdict.failures();
  const Check c = stability_on(d.sys, d.gains, four_targets(), "same.mat");
  EXPECT_EQ(c.name, "closed-loop stability on same.mat");
  EXPECT_TRUE(c.passed) << c.detail;
  EXPECT_EQ(c.value, d.verdict.closed_loop_abscissa);
  EXPECT_EQ(c.limit, -four_targets().validation.stability_margin);
}

TEST(StabilityOn, AModelWhoseActuatorsActTheOtherWayIsUnstableAndTheVerdictSaysSo) {
  Designed d = designed();
  lti::StateSpace reversed = d.sys;
  reversed.B = -reversed.B;  // negative feedback through G is positive feedback there
  reversed.D = -reversed.D;
  const Check c = stability_on(reversed, d.gains, four_targets(), "reversed.mat");
  EXPECT_FALSE(c.passed) << c.detail;
  EXPECT_GT(c.value, c.limit);
  add_check(d.verdict, c);
  EXPECT_FALSE(d.verdict.valid);
  EXPECT_NE(d.verdict.failures().find("closed-loop stability on reversed.mat"), std::string::npos);
}

TEST(StabilityOn, RowsGoToTheInputsOfTheSameNameAndAMissingOneIsNamed) {
  const Designed d = designed();
  // The same airframe with its inputs in another order and one more the gains do not use.
  const std::vector<Eigen::Index> order{2, 0, 3, 1};
  lti::StateSpace other = d.sys;
  other.B.resize(d.sys.states(), 5);
  other.D.resize(d.sys.outputs(), 5);
  other.input_names.clear();
  for (std::size_t k = 0; k < order.size(); ++k) {
    other.B.col(static_cast<Eigen::Index>(k)) = d.sys.B.col(order[k]);
    other.D.col(static_cast<Eigen::Index>(k)) = d.sys.D.col(order[k]);
    other.input_names.push_back(d.sys.input_names[static_cast<std::size_t>(order[k])]);
  }
  other.B.col(4).setConstant(0.3);
  other.D.col(4).setZero();
  other.input_names.push_back("speed_brake_cmd");
  const Check c = stability_on(other, d.gains, four_targets(), "other.mat");
  EXPECT_TRUE(c.passed) << c.detail;
  EXPECT_NEAR(c.value, d.verdict.closed_loop_abscissa, 1e-9);

  other.input_names[1] = "canard_cmd";  // stabilator_cmd is gone
  const Check missing = stability_on(other, d.gains, four_targets(), "other.mat");
  EXPECT_FALSE(missing.passed);
  EXPECT_NE(missing.detail.find("the gain input 'stabilator_cmd' is not an input of the model"),
            std::string::npos)
      << missing.detail;
  other.input_names[1] = "stabilator_cmd";
  other.input_names[4] = "aileron_cmd";  // now named twice there
  const Check twice = stability_on(other, d.gains, four_targets(), "other.mat");
  EXPECT_FALSE(twice.passed);
  EXPECT_NE(twice.detail.find("the model names two inputs 'aileron_cmd'"), std::string::npos)
      << twice.detail;
  other.input_names.clear();  // named on one side only: no matching by position
  const Check unnamed = stability_on(other, d.gains, four_targets(), "other.mat");
  EXPECT_FALSE(unnamed.passed);
  EXPECT_NE(unnamed.detail.find("cannot be matched by name"), std::string::npos) << unnamed.detail;
}

TEST(StabilityOn, ADiscreteModelOrOneWithoutNonRigidPolesIsNoPass) {
  const Designed d = designed();
  lti::StateSpace discrete = d.sys;
  discrete.Ts = 0.004;  // its poles all lie inside the rigid-body radius: nothing would be judged
  const Check c = stability_on(discrete, d.gains, four_targets(), "id.mat");
  EXPECT_FALSE(c.passed);
  EXPECT_NE(c.detail.find("id.mat is discrete"), std::string::npos) << c.detail;
  lti::StateSpace slow = d.sys;
  slow.A *= 1e-3;
  const Check none = stability_on(slow, d.gains, four_targets(), "slow.mat");
  EXPECT_FALSE(none.passed);
  EXPECT_NE(none.detail.find("no pole outside the rigid-body radius"), std::string::npos)
      << none.detail;
}

TEST(StabilityOn, APassingCheckDoesNotMakeAnInvalidVerdictValid) {
  Designed d = designed();
  Verdict v = d.verdict;
  v.checks.push_back({"something else", false, 0, 0, "failed"});
  v.valid = false;
  add_check(v, stability_on(d.sys, d.gains, four_targets(), "same.mat"));
  EXPECT_TRUE(v.checks.back().passed);
  EXPECT_FALSE(v.valid);
}

}  // namespace
}  // namespace midaas::synthesis
