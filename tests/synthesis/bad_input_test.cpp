// Every failure kind gives a clear message and no valid gain set.
#include <gtest/gtest.h>

#include <filesystem>

#include "adapt/envelope/validation.hpp"
#include "adapt/synthesis/design/synthesis_options.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "adapt/synthesis/verdict/gain_set_file.hpp"
#include "synthetic_models.hpp"

#include <nlohmann/json.hpp>

namespace midaas::synthesis {
namespace {

using envelope::validate;

void expect_error(const Result<GainSet>& r, const std::string& fragment) {
  ASSERT_FALSE(r.ok()) << "expected failure containing '" << fragment << "'";
  EXPECT_NE(r.error().message.find(fragment), std::string::npos) << r.error().message;
}

TEST(BadInput, WrongShapes) {
  lti::StateSpace sys = test::make_aeroelastic_model({});
  sys.D = Eigen::MatrixXd::Zero(3, 4);
  expect_error(synthesize(sys, {}), "D must be 24x4, got 3x4");
  sys = test::make_aeroelastic_model({});
  sys.C = Eigen::MatrixXd::Zero(24, 5);
  expect_error(synthesize(sys, {}), "C must be px");
  sys = test::make_aeroelastic_model({});
  sys.A(0, 0) = std::nan("");
  expect_error(synthesize(sys, {}), "non-finite");
  sys = test::make_aeroelastic_model({});
  sys.Ts = 0.004;
  expect_error(synthesize(sys, {}), "discrete");
}

TEST(BadInput, NoLightlyDampedModeInBand) {
  test::SyntheticSpec spec;
  for (auto& m : spec.modes)
    m.zeta = 0.2;
  expect_error(synthesize(test::make_aeroelastic_model(spec), {}),
               "no lightly damped structural mode");
  SynthesisOptions o;
  o.targets.band_min_hz = 30.0;
  o.targets.band_max_hz = 40.0;
  expect_error(synthesize(test::make_aeroelastic_model({}), o), "in the band 30-40 Hz");
}

TEST(BadInput, UnreachableMode) {
  test::SyntheticSpec spec;
  spec.modes[1].controllability = 0.0;
  spec.coupling = 0.0;  // nothing else drives the 8 Hz mode either
  SynthesisOptions o;
  o.targets.frequencies_hz = {8.0};
  expect_error(synthesize(test::make_aeroelastic_model(spec), o), "zero modal controllability");
}

TEST(BadInput, LqrThatDoesNotConverge) {
  SynthesisOptions o;
  o.targets.frequencies_hz = {8.0};
  o.lqr.descent.max_iterations = 1;
  expect_error(synthesize(test::make_aeroelastic_model({}), o), "LQR did not converge");
}

// A goal out of reach is a goal missed, not an error: the mode gets the most damping within the
// gain bound, and says what stopped it.
TEST(BadInput, UnreachableDampingGoal) {
  SynthesisOptions o;
  o.targets.frequencies_hz = {8.0};
  o.target_damping = 0.6;
  o.max_mode_gain = 0.5;
  auto r = synthesize(test::make_aeroelastic_model({}), o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->modes.size(), 1u);
  const ModeGain& m = r->modes[0];
  EXPECT_EQ(m.status, GoalStatus::best_safe);
  EXPECT_FALSE(m.design.goal_met);
  EXPECT_NE(m.binding.find("max_mode_gain"), std::string::npos) << m.binding;
  EXPECT_LE(m.design.K.norm(), o.max_mode_gain);
  EXPECT_GT(damping_of(m.design.pole_closed), m.target.damping);
  EXPECT_LT(damping_of(m.design.pole_closed), o.target_damping);
}

// No converged design at all (the LQR stopped after one step at every rho): an error that names
// the mode once, then each blend rule's reason.
TEST(BadInput, NoDesignNamesBothBlendRules) {
  SynthesisOptions o;
  o.targets.frequencies_hz = {8.0};
  o.lqr.descent.max_iterations = 1;
  auto r = synthesize(test::make_aeroelastic_model({}), o);
  ASSERT_FALSE(r.ok());
  const std::string& msg = r.error().message;
  EXPECT_NE(msg.find("; with the modal filter: "), std::string::npos) << msg;
  EXPECT_EQ(msg.find("Hz: mode "), std::string::npos) << msg;
}

TEST(BadInput, InvalidSetIsNeverWritten) {
  const lti::StateSpace sys = test::make_aeroelastic_model({});
  SynthesisOptions o;
  o.targets.frequencies_hz = {8.0};
  auto gains = synthesize(sys, o);
  ASSERT_TRUE(gains.ok()) << gains.error().message;
  SynthesisOptions strict = o;
  strict.validation.max_gain_norm = 1e-9;  // impossible bound
  const Verdict v = validate(sys, gains.value(), strict);
  ASSERT_FALSE(v.valid);
  EXPECT_NE(v.failures().find("gain norm"), std::string::npos) << v.failures();
  const auto file = std::filesystem::temp_directory_path() / "midaas_invalid_gain.mat";
  std::filesystem::remove(file);
  const Status s = write_gain_set(file, gains.value(), v);
  EXPECT_FALSE(s.ok());
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_FALSE(gain_set_to_json(gains.value(), v).at("valid").get<bool>());
}

TEST(BadInput, ConfigErrorsNameTheField) {
  auto r = options_from_json(nlohmann::json{{"target_dampng", 0.1}}, "cfg.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("unknown field 'target_dampng'"), std::string::npos);
  r = options_from_json(nlohmann::json{{"lqr", {{"max_iterations", "many"}}}}, "cfg.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("max_iterations"), std::string::npos) << r.error().message;
  r = options_from_json(nlohmann::json{{"alpha_rule", "printed"}}, "cfg.json");
  ASSERT_FALSE(r.ok());
  r = options_from_json(nlohmann::json{{"blend_rule", "isolate"}}, "cfg.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("blend_rule"), std::string::npos) << r.error().message;
  r = options_from_json(nlohmann::json{{"blend_ridge", 0.0}}, "cfg.json");
  ASSERT_FALSE(r.ok());
  r = options_from_json(nlohmann::json{{"state_basis", "modal"}}, "cfg.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("state_basis"), std::string::npos) << r.error().message;
  for (int sweeps : {0, -1}) {
    r = options_from_json(nlohmann::json{{"max_nesting_sweeps", sweeps}}, "cfg.json");
    ASSERT_FALSE(r.ok()) << sweeps;
    EXPECT_NE(r.error().message.find("max_nesting_sweeps"), std::string::npos) << r.error().message;
  }
  for (double ratio : {1.0, 0.5}) {
    r = options_from_json(nlohmann::json{{"rho_ratio_tolerance", ratio}}, "cfg.json");
    ASSERT_FALSE(r.ok()) << ratio;
    EXPECT_NE(r.error().message.find("rho_ratio_tolerance"), std::string::npos)
        << r.error().message;
  }
  // Below the LQR's resolution of K (README "K/L iteration") the K/L stop would claim too much.
  for (double tol : {9.9e-7, 1e-7, 1e-12, 0.0, -1e-6}) {
    r = options_from_json(nlohmann::json{{"kl_tolerance", tol}}, "cfg.json");
    ASSERT_FALSE(r.ok()) << tol;
    EXPECT_NE(r.error().message.find("kl_tolerance must be >= 1e-6"), std::string::npos)
        << r.error().message;
  }
  for (double tol : {1e-6, 1e-4}) {
    r = options_from_json(nlohmann::json{{"kl_tolerance", tol}}, "cfg.json");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->kl_tolerance, tol);
  }
  auto ok = options_from_json(nlohmann::json{{"rho", 0.5}, {"targets", {{"band_max_hz", 25.0}}}},
                              "cfg.json");
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  EXPECT_DOUBLE_EQ(*ok->rho, 0.5);
  EXPECT_DOUBLE_EQ(ok->targets.band_max_hz, 25.0);
  // Round trip, with non-default values so that a field written or read wrongly shows.
  SynthesisOptions changed;
  changed.state_basis = StateBasis::modal_inputs;
  changed.max_nesting_sweeps = 5;
  changed.validation.spillover_retained = 0.5;
  auto round = options_from_json(options_to_json(changed), "changed");
  ASSERT_TRUE(round.ok()) << round.error().message;
  EXPECT_EQ(round->state_basis, StateBasis::modal_inputs);
  EXPECT_EQ(round->max_nesting_sweeps, 5);
  EXPECT_EQ(round->validation.spillover_retained, 0.5);
  EXPECT_EQ(options_to_json(round.value()), options_to_json(changed));
}

}  // namespace
}  // namespace midaas::synthesis
