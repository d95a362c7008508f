// What every blend keeps out besides D.
// - Disturbance inputs (gusts, lti::Disturbances): declared, they are kept out of every blend
//   (G Dw = 0) while the targets are still damped and the rigid body kept; G stays over the
//   commanded inputs. Undeclared, the same blends pass the feed-through. (The envelope judges
//   what that does to the surfaces in turbulence: tests/envelope, "surface activity".)
// - Rigid-body output directions R (lti::validate_rigid_outputs): on a model whose rigid-body
//   modes read wrongly at the sensors (as a short record identifies them), the blends keep the
//   model's own rigid directions out but pass the real ones, and the real rigid body moves. Given
//   R (which the sensor positions determine), every blend keeps it out (G R = 0): the real rigid
//   poles then stay where they were, and the validation's "rigid-body outputs" check says so.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <random>

#include "adapt/envelope/validation.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "adapt/synthesis/model/rigid_body.hpp"
#include "synthetic_models.hpp"

namespace midaas::synthesis {
namespace {

using envelope::validate;

// More sensors than synthesis_test.cpp's model: each disturbance takes a blend direction.
test::SyntheticSpec spec() {
  test::SyntheticSpec s;
  s.sensors = 32;
  return s;
}

SynthesisOptions four_targets() {
  SynthesisOptions o;  // as in synthesis_test.cpp: this model's modes are spread wider
  o.targets.band_max_hz = 20.0;
  o.targets.damping_threshold = 0.05;
  return o;
}

// Gust-like: the disturbances force the states and reach the sensors that feel the inputs
// directly (the accelerometers), as aerodynamic loads do.
lti::Disturbances gusts(const lti::StateSpace& sys) {
  std::mt19937 rng(11);
  std::normal_distribution<double> N(0.0, 1.0);
  lti::Disturbances w;
  w.Bw = Eigen::MatrixXd::NullaryExpr(sys.states(), 2, [&] { return N(rng); });
  w.Dw = Eigen::MatrixXd::Zero(sys.outputs(), 2);
  for (Eigen::Index i = 0; i < sys.outputs(); ++i) {
    if (sys.D.row(i).norm() > 0.0)
      w.Dw.row(i) << N(rng), N(rng);
  }
  w.names = {"gust_v", "gust_w"};
  return w;
}

// What G passes of the columns of M, relative to ||G|| ||M||.
double relative(const Eigen::MatrixXd& G, const Eigen::MatrixXd& M) {
  return (G * M).norm() / (G.norm() * M.norm());
}

const Check* find_check(const Verdict& v, const std::string& name) {
  for (const Check& c : v.checks) {
    if (c.name == name)
      return &c;
  }
  return nullptr;
}

TEST(SynthesisDisturbances, FeedThroughIsKeptOutOfEveryBlend) {
  const lti::StateSpace sys = test::make_aeroelastic_model(spec());
  const lti::Disturbances w = gusts(sys);
  ASSERT_GT(w.Dw.norm(), 0.0);
  const SynthesisOptions o = four_targets();

  auto plain = synthesize(sys, o);
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  EXPECT_GT(relative(plain->G, w.Dw), 1e-3) << "undeclared, the blends pass the gusts";

  auto kept_out = synthesize(sys, o, w);
  ASSERT_TRUE(kept_out.ok()) << kept_out.error().message;
  EXPECT_EQ(kept_out->G.rows(), sys.inputs());
  for (const ModeGain& m : kept_out->modes)
    EXPECT_EQ(m.K.size(), sys.inputs());
  EXPECT_LT(relative(kept_out->G, w.Dw), 1e-9);
  const Verdict v = validate(sys, *kept_out, o, w);
  EXPECT_TRUE(v.valid) << v.failures();
  EXPECT_LT(v.rigid_max_relative_change, 1e-9);
  ASSERT_EQ(kept_out->modes.size(), 4u);
  for (const TrackedMode& t : v.structural) {
    if (t.target) {
      EXPECT_GE(damping_of(t.closed), o.target_damping);
    }
  }
}

// The columns are never driven, so their units must not matter: gusts in ft/s, or scaled by 1e3
// or 1e8, give the same G to roundoff through the iterative design (measured <= 1.2e-9). Before
// the columns were normalised, the blend's row scaling and rank tolerance saw them: x100 moved G
// by 4.8 % and x1e8 lost L D = 0 for the commanded inputs.
TEST(SynthesisDisturbances, GainDoesNotDependOnTheDisturbancesUnits) {
  const lti::StateSpace sys = test::make_aeroelastic_model(spec());
  const lti::Disturbances w = gusts(sys);
  auto base = synthesize(sys, four_targets(), w);
  ASSERT_TRUE(base.ok()) << base.error().message;
  for (const double scale : {0.3048, 1e3, 1e8}) {
    lti::Disturbances scaled = w;
    scaled.Bw *= scale;
    scaled.Dw *= scale;
    auto g = synthesize(sys, four_targets(), scaled);
    ASSERT_TRUE(g.ok()) << g.error().message;
    EXPECT_LT((g->G - base->G).norm(), 1e-8 * base->G.norm()) << "scale " << scale;
  }
}

TEST(SynthesisDisturbances, MisshapenDisturbancesAreAnError) {
  const lti::StateSpace sys = test::make_aeroelastic_model(spec());
  lti::Disturbances w = gusts(sys);
  auto good = synthesize(sys, four_targets(), w);
  ASSERT_TRUE(good.ok()) << good.error().message;
  w.Dw = w.Dw.topRows(sys.outputs() - 1).eval();
  auto g = synthesize(sys, four_targets(), w);
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().message.find("Dw p x q"), std::string::npos) << g.error().message;
  // Validation names the problem instead of judging a gain set against the wrong sensors.
  const Verdict v = validate(sys, *good, four_targets(), w);
  EXPECT_FALSE(v.valid);
  const Check* c = find_check(v, "disturbances");
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->passed);
  EXPECT_NE(c->detail.find("Dw p x q"), std::string::npos) << c->detail;
}

// The real model, and its rigid-body output directions C V.
struct Truth {
  lti::StateSpace sys;
  Eigen::MatrixXd R;
};

Truth truth() {
  Truth t{test::make_aeroelastic_model(spec()), {}};
  auto split = split_rigid_body(t.sys.A, four_targets().rigid_max_rad_s);
  EXPECT_TRUE(split.ok()) << split.error().message;
  if (split.ok())
    t.R = t.sys.C * split->V;
  return t;
}

// The same airframe with its rigid-body modes misread at the sensors: C is off by 20 % of its
// size, in the rigid-body states only (the structural modes, not orthogonal to them, read less
// than 0.1 % differently).
lti::StateSpace misread(const Truth& t) {
  auto split = split_rigid_body(t.sys.A, four_targets().rigid_max_rad_s);
  EXPECT_TRUE(split.ok());
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  const Eigen::MatrixXd e =
      Eigen::MatrixXd::NullaryExpr(t.sys.outputs(), split->V.cols(), [&] { return N(rng); });
  lti::StateSpace id = t.sys;
  id.C += 0.2 * t.R.norm() / e.norm() * e * split->V.transpose();
  return id;
}

TEST(SynthesisRigidOutputs, KeptOutTheRealRigidBodyStaysWhereItWas) {
  const Truth t = truth();
  const lti::StateSpace id = misread(t);
  const SynthesisOptions o = four_targets();

  auto plain = synthesize(id, o);
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  const Verdict plain_on_truth = validate(t.sys, *plain, o);
  EXPECT_GT(plain_on_truth.rigid_max_relative_change, 1e-3)
      << "the misread rigid directions leak into the blends";
  const Verdict unaware = validate(id, *plain, o, {}, t.R);
  const Check* c = find_check(unaware, "rigid-body outputs");
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->passed) << c->detail;
  EXPECT_FALSE(unaware.valid);
  // The check measures the directions, not R's columns: one column x 1e3 gives the same value.
  Eigen::MatrixXd rescaled = t.R;
  rescaled.col(0) *= 1e3;
  const Verdict rescaled_verdict = validate(id, *plain, o, {}, rescaled);
  const Check* same = find_check(rescaled_verdict, "rigid-body outputs");
  ASSERT_NE(same, nullptr);
  EXPECT_NEAR(same->value, c->value, 1e-12 * c->value);

  auto kept_out = synthesize(id, o, {}, t.R);
  ASSERT_TRUE(kept_out.ok()) << kept_out.error().message;
  EXPECT_EQ(kept_out->G.rows(), id.inputs());
  EXPECT_EQ(kept_out->modes.size(), plain->modes.size());
  EXPECT_LT(relative(kept_out->G, t.R), 1e-9);
  const Verdict v = validate(id, *kept_out, o, {}, t.R);
  EXPECT_TRUE(v.valid) << v.failures();
  c = find_check(v, "rigid-body outputs");
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->passed) << c->detail;
  // On the real airframe: G C V = 0 keeps the rigid invariant subspace invariant.
  const Verdict on_truth = validate(t.sys, *kept_out, o);
  std::printf("real rigid poles, largest relative move: %.3g without R, %.3g with it\n",
              plain_on_truth.rigid_max_relative_change, on_truth.rigid_max_relative_change);
  EXPECT_LT(on_truth.rigid_max_relative_change, 1e-8);
  std::size_t targets_seen = 0;
  for (const TrackedMode& m : on_truth.structural) {
    for (const ModeGain& g : kept_out->modes) {
      if (std::abs(m.open - g.target.pole) < 1e-6 * std::abs(m.open)) {
        ++targets_seen;
        EXPECT_GE(damping_of(m.closed), 0.9 * o.target_damping) << g.target.frequency_hz;
      }
    }
  }
  EXPECT_EQ(targets_seen, kept_out->modes.size());
}

TEST(SynthesisRigidOutputs, GainDoesNotDependOnTheirScaleOrBasis) {
  const Truth t = truth();
  const lti::StateSpace id = misread(t);
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0.0, 1.0);
  const Eigen::MatrixXd mix =
      Eigen::MatrixXd::NullaryExpr(t.R.cols(), t.R.cols(), [&] { return N(rng); });
  auto a = synthesize(id, four_targets(), {}, t.R);
  auto b = synthesize(id, four_targets(), {}, 1e4 * t.R * mix);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT((a->G - b->G).norm(), 1e-6 * a->G.norm());
}

TEST(SynthesisRigidOutputs, MisshapenOrNonFiniteAreAnError) {
  const Truth t = truth();
  auto rows = synthesize(t.sys, four_targets(), {}, t.R.topRows(t.R.rows() - 1));
  ASSERT_FALSE(rows.ok());
  EXPECT_NE(rows.error().message.find("rigid_outputs is"), std::string::npos)
      << rows.error().message;
  Eigen::MatrixXd nan = t.R;
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  auto bad = synthesize(t.sys, four_targets(), {}, nan);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("rigid_outputs(1,1) is nan"), std::string::npos)
      << bad.error().message;
  auto zero = synthesize(t.sys, four_targets(), {}, Eigen::MatrixXd::Zero(t.R.rows(), 3));
  ASSERT_FALSE(zero.ok()) << "directions that keep nothing out must not pass as kept out";
  EXPECT_NE(zero.error().message.find("rigid_outputs has no non-zero direction"), std::string::npos)
      << zero.error().message;
}

// Both kinds together (the extra input columns of both, with their names): each is kept out.
TEST(SynthesisRigidOutputs, KeptOutBesideTheDisturbances) {
  const Truth t = truth();
  const lti::StateSpace id = misread(t);
  const lti::Disturbances w = gusts(id);
  const SynthesisOptions o = four_targets();
  auto g = synthesize(id, o, w, t.R);
  ASSERT_TRUE(g.ok()) << g.error().message;
  EXPECT_EQ(g->G.rows(), id.inputs());
  EXPECT_LT(relative(g->G, w.Dw), 1e-9);
  EXPECT_LT(relative(g->G, t.R), 1e-9);
  const Verdict v = validate(id, *g, o, w, t.R);
  EXPECT_TRUE(v.valid) << v.failures();
  const Check* c = find_check(v, "rigid-body outputs");
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->passed) << c->detail;
}

}  // namespace
}  // namespace midaas::synthesis
