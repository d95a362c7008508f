// The envelope on another model (envelope_on, `midaas synth --check-on`): the gain set's closed
// loop on a second model of the aircraft, its rows matched to that model's inputs by name, judged
// by every check of the envelope there.
#include <gtest/gtest.h>

#include "adapt/envelope/validation.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "tests/synthesis/synthetic_models.hpp"

namespace midaas::envelope {
namespace {

using synthesis::GainSet;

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
  auto g = synthesis::synthesize(d.sys, four_targets());
  EXPECT_TRUE(g.ok()) << g.error().message;
  if (g.ok())
    d.gains = std::move(g).value();
  d.verdict = validate(d.sys, d.gains, four_targets());
  return d;
}

Verdict judged_on(const Designed& d, const lti::StateSpace& other, const std::string& label) {
  Verdict v = d.verdict;
  envelope_on(v, {other, {}, {}, label}, d.gains, four_targets());
  return v;
}

const Check* find(const Verdict& v, const std::string& name) {
  for (const Check& c : v.checks) {
    if (c.name == name)
      return &c;
  }
  return nullptr;
}

TEST(EnvelopeOn, TheDesignModelItselfPassesWithTheVerdictsFigures) {
  const Designed d = designed();
  ASSERT_TRUE(d.verdict.valid) << d.verdict.failures();
  const Verdict v = judged_on(d, d.sys, "same.mat");
  EXPECT_TRUE(v.valid) << v.failures();
  const Check* c = find(v, "closed-loop stability on same.mat");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->value, d.verdict.closed_loop_abscissa);
  EXPECT_EQ(c->limit, -four_targets().validation.stability_margin);
  for (const char* name : {"spill-over on same.mat", "rigid-body poles on same.mat",
                           "gain margin aileron_cmd on same.mat"}) {
    ASSERT_NE(find(v, name), nullptr) << name;
    EXPECT_TRUE(find(v, name)->passed) << find(v, name)->detail;
  }
}

TEST(EnvelopeOn, AModelWhoseActuatorsActTheOtherWayIsUnstableAndTheVerdictSaysSo) {
  const Designed d = designed();
  lti::StateSpace reversed = d.sys;
  reversed.B = -reversed.B;  // negative feedback through G is positive feedback there
  reversed.D = -reversed.D;
  const Verdict v = judged_on(d, reversed, "reversed.mat");
  EXPECT_FALSE(v.valid);
  const Check* c = find(v, "closed-loop stability on reversed.mat");
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->passed) << c->detail;
  EXPECT_GT(c->value, c->limit);
}

// A nominal model whose mode the set drains: the spill-over rule there, for every structural
// mode (the nominal model's modes are not the design's targets).
TEST(EnvelopeOn, SpillOverOnTheNominalModelFailsWhereTheSetDrainsAMode) {
  const Designed d = designed();
  lti::StateSpace drained = d.sys;
  drained.B = -drained.B;
  drained.D = -drained.D;
  SynthesisOptions lenient = four_targets();
  lenient.validation.stability_margin = -1e3;  // only the spill-over rule can fail
  Verdict v = d.verdict;
  envelope_on(v, {drained, {}, {}, "drained.mat"}, d.gains, lenient);
  const Check* c = find(v, "spill-over on drained.mat");
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->passed) << c->detail;
  EXPECT_LT(c->value, 0.0);
}

TEST(EnvelopeOn, RowsGoToTheInputsOfTheSameNameAndAMissingOneIsNamed) {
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
  const Verdict same = judged_on(d, other, "other.mat");
  EXPECT_TRUE(same.valid) << same.failures();
  EXPECT_NEAR(find(same, "closed-loop stability on other.mat")->value,
              d.verdict.closed_loop_abscissa, 1e-9);

  auto failure = [&](const lti::StateSpace& m) {
    const Verdict v = judged_on(d, m, "other.mat");
    EXPECT_FALSE(v.valid);
    const Check* c = find(v, "envelope on other.mat");
    return c ? c->detail : std::string("no check 'envelope on other.mat'");
  };
  other.input_names[1] = "canard_cmd";  // stabilator_cmd is gone
  EXPECT_NE(failure(other).find("the gain input 'stabilator_cmd' is not an input of the model"),
            std::string::npos)
      << failure(other);
  other.input_names[1] = "stabilator_cmd";
  other.input_names[4] = "aileron_cmd";  // now named twice there
  EXPECT_NE(failure(other).find("the model names two inputs 'aileron_cmd'"), std::string::npos)
      << failure(other);
  other.input_names.clear();  // named on one side only: no matching by position
  EXPECT_NE(failure(other).find("cannot be matched by name"), std::string::npos) << failure(other);
}

TEST(EnvelopeOn, ADiscreteModelOrOneWithoutNonRigidPolesIsNoPass) {
  const Designed d = designed();
  lti::StateSpace discrete = d.sys;
  discrete.Ts = 0.004;  // its poles all lie inside the rigid-body radius: nothing would be judged
  const Verdict v = judged_on(d, discrete, "id.mat");
  EXPECT_FALSE(v.valid);
  ASSERT_NE(find(v, "envelope on id.mat"), nullptr);
  EXPECT_NE(find(v, "envelope on id.mat")->detail.find("id.mat is discrete"), std::string::npos);
  lti::StateSpace slow = d.sys;
  slow.A *= 1e-3;
  const Verdict none = judged_on(d, slow, "slow.mat");
  EXPECT_FALSE(none.valid);
  const Check* c = find(none, "closed-loop stability on slow.mat");
  ASSERT_NE(c, nullptr);
  EXPECT_NE(c->detail.find("no pole outside the rigid-body radius"), std::string::npos)
      << c->detail;
}

TEST(EnvelopeOn, APassingJudgementDoesNotMakeAnInvalidVerdictValid) {
  const Designed d = designed();
  Verdict v = d.verdict;
  v.checks.push_back({"something else", false, 0, 0, "failed"});
  v.valid = false;
  envelope_on(v, {d.sys, {}, {}, "same.mat"}, d.gains, four_targets());
  EXPECT_TRUE(find(v, "closed-loop stability on same.mat")->passed);
  EXPECT_FALSE(v.valid);
}

}  // namespace
}  // namespace midaas::envelope
