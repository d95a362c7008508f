// The K <-> L iteration's three speed rules (mode_design.cpp): the early stop when the observed
// contraction cannot reach kl_tolerance within kl_max_iterations, the jump to the extrapolated
// limit on steady linear convergence, and the inexact LQR passes. Synthetic 16-sensor models
// (synthetic_models.hpp) whose 5.6 Hz fit design contracts slowly, steadily, or not at all.
#include <gtest/gtest.h>

#include <complex>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "adapt/synthesis/blend/output_blend.hpp"
#include "adapt/synthesis/design/mode_design.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "adapt/synthesis/lqr/output_feedback_lqr.hpp"
#include "adapt/synthesis/model/canonical_basis.hpp"
#include "adapt/synthesis/model/closed_loop.hpp"
#include "adapt/synthesis/model/eigenbasis.hpp"
#include "synthetic_models.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;

// The 5.6 Hz mode of the 16-sensor synthetic model `seed` at a fixed rho, with the fit blend,
// on the canonical model (modal_inputs) exactly as synthesize designs its first mode.
struct Case {
  lti::StateSpace sys;
  CanonicalModel canonical;
  std::vector<Eigen::Index> inputs;
  cd target;
  SynthesisOptions options;
};

Case five_point_six_hz(unsigned seed, double rho) {
  test::SyntheticSpec spec;
  spec.seed = seed;
  spec.sensors = 16;
  Case c;
  c.sys = test::make_aeroelastic_model(spec);
  c.options.rho = rho;
  c.options.blend_rule = BlendRule::fit;
  c.options.state_basis = StateBasis::modal_inputs;  // the basis these figures were measured in
  c.options.targets.frequencies_hz = {5.6};
  c.options.targets.damping_threshold = 0.05;
  c.inputs = synthesis_inputs(c.sys, c.options).value();
  c.target = select_targets(c.sys, c.options).value().at(0).pole;
  c.canonical = canonical_basis(c.sys, c.inputs, c.options.rigid_max_rad_s,
                                c.options.rank_tolerance, c.options.state_basis)
                    .value();
  return c;
}

Result<ModeDesign> design(const Case& c, const SynthesisOptions& o) {
  return design_mode(c.canonical.sys, c.inputs, c.canonical.split, c.target, {}, o);
}

// The pass count in "... after N passes, ..." (-1 when the message has none).
int passes_in(const std::string& message) {
  const size_t at = message.find(" after ");
  return at == std::string::npos ? -1 : std::stoi(message.substr(at + 7));
}

// The reduced plant's LQR and the fitted blend of the target: the public pieces the iteration is
// made of (ALGORITHM.md sections 2-5).
struct Pieces {
  OutputFeedbackLqr lqr;
  Eigen::Index k = 0;
  Eigen::RowVectorXd Lr, Li;  // fits of Re y, Im y
  Eigen::MatrixXd C, W;
};

Pieces pieces_of(const Case& c) {
  const lti::StateSpace& sys = c.canonical.sys;
  const RigidBodySplit& split = c.canonical.split;
  Eigen::MatrixXd Bs(sys.B.rows(), static_cast<Eigen::Index>(c.inputs.size()));
  for (size_t j = 0; j < c.inputs.size(); ++j)
    Bs.col(static_cast<Eigen::Index>(j)) = sys.B.col(c.inputs[j]);
  // value() throws (a test failure) on an error.
  OutputFeedbackLqr lqr = OutputFeedbackLqr::create(split.W.transpose() * sys.A * split.W,
                                                    split.W.transpose() * Bs, c.options.lqr)
                              .value();
  Eigen::Index k = 0;
  (lqr.basis().lambda.array() - c.target).abs().minCoeff(&k);
  const auto blend = OutputBlend::create(sys.C, sys.D, split.V, c.options.rank_tolerance).value();
  const Eigen::RowVectorXcd y = lqr.basis().Y.row(k) * split.W.transpose().cast<cd>();
  return {std::move(lqr), k, blend.fit(y.real()), blend.fit(y.imag()), sys.C, split.W};
}

// The normalised blend for K (zero-at-origin alpha) and its output row c = L C W.
std::pair<Eigen::RowVectorXd, Eigen::RowVectorXd> blend_for(const Pieces& p,
                                                            const Eigen::VectorXd& K) {
  const cd yb = (p.lqr.modal_B().row(p.k) * K.cast<cd>()).value();
  const cd alpha = alpha_zero_at_origin(p.lqr.basis().lambda(p.k), yb);
  const Eigen::RowVectorXd L = alpha.real() * p.Lr - alpha.imag() * p.Li;
  const double nrm = (L * p.C).norm();
  return {L / nrm, (L * p.C / nrm) * p.W};
}

double relative(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / b.norm();
}

TEST(KLIteration, NonContractingIterationStopsEarlyWithTheReason) {
  // seed 6, rho 0.01: the pass-to-pass change of K wanders between 0.03 and 0.5 without
  // contracting (run to the limit, it fails after all 200 passes). At pass 11 its last window
  // fell a little (a rate too slow for 60 or 200 passes, not for 1000); at pass 13 it rose.
  const Case c = five_point_six_hz(6, 0.01);
  for (const auto& [limit, reason] : {std::pair<int, std::string>{60, "contracting too slowly"},
                                      {200, "contracting too slowly"},
                                      {1000, "not contracting"}}) {
    SynthesisOptions o = c.options;
    o.kl_max_iterations = limit;
    auto d = design(c, o);
    ASSERT_FALSE(d.ok()) << "limit " << limit;
    const std::string& msg = d.error().message;
    EXPECT_NE(msg.find("mode 5.6"), std::string::npos) << msg;
    EXPECT_NE(msg.find("K/L iteration would not converge in " + std::to_string(limit) + " passes"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find(" passes, " + reason + " over the last 5)"), std::string::npos) << msg;
    // Two contraction windows are needed before any verdict, and far fewer than the limit.
    const int passes = passes_in(msg);
    EXPECT_GE(passes, 10) << msg;
    EXPECT_LT(passes, 20) << msg;
  }
}

TEST(KLIteration, SlowContractionStopsEarlyOnlyWhenItCannotMakeTheLimit) {
  // seed 1, rho 0.01: steady contraction at about 0.7 per pass with unaligned steps (no
  // extrapolation), 34 passes to kl_tolerance.
  const Case c = five_point_six_hz(1, 0.01);
  auto slow = design(c, c.options);
  ASSERT_TRUE(slow.ok()) << slow.error().message;
  EXPECT_GT(slow->kl_iterations, 20);
  EXPECT_EQ(slow->kl_extrapolations, 0);
  // A limit it can make: not stopped, same answer. The stop predicts from the measured rate,
  // one pass of room for that estimate (at pass 13 it predicts 34.4 passes).
  SynthesisOptions room = c.options;
  room.kl_max_iterations = slow->kl_iterations + 1;
  auto in_time = design(c, room);
  ASSERT_TRUE(in_time.ok()) << in_time.error().message;
  EXPECT_EQ(in_time->kl_iterations, slow->kl_iterations);
  EXPECT_EQ(in_time->K, slow->K);
  // A limit it cannot make: stopped as soon as two windows show the rate, well before the limit.
  SynthesisOptions tight = c.options;
  tight.kl_max_iterations = 20;
  auto late = design(c, tight);
  ASSERT_FALSE(late.ok());
  const std::string& msg = late.error().message;
  EXPECT_NE(msg.find("mode 5.6"), std::string::npos) << msg;
  EXPECT_NE(msg.find("would not converge in 20 passes"), std::string::npos) << msg;
  EXPECT_NE(msg.find(" passes, contracting too slowly over the last 5)"), std::string::npos) << msg;
  EXPECT_LT(passes_in(msg), 20) << msg;
  EXPECT_GE(passes_in(msg), 10) << msg;
}

TEST(KLIteration, ExtrapolatedDesignIsThePlainIterationsFixedPoint) {
  // seed 1, rho 0.001: steady aligned steps, so the design jumps to the extrapolated limit.
  const Case c = five_point_six_hz(1, 0.001);
  auto d = design(c, c.options);
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_GT(d->kl_extrapolations, 0);
  // The plain iteration from the same start (K0: the input direction exciting the mode most),
  // every LQR exact, until K stops moving (the last changes are ~2e-7; below that the LQR
  // cannot resolve the cost decrease and returns its warm start).
  const Pieces p = pieces_of(c);
  const Eigen::RowVectorXcd yB = p.lqr.modal_B().row(p.k);
  Eigen::MatrixXd Y2(2, yB.size());
  Y2 << yB.real(), yB.imag();
  Eigen::VectorXd K = Eigen::JacobiSVD<Eigen::MatrixXd>(Y2, Eigen::ComputeFullV).matrixV().col(0);
  bool warm = false;
  double change = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 200 && change > 1e-9; ++pass) {
    auto sol = p.lqr.solve(blend_for(p, K).second, *c.options.rho,
                           warm ? std::optional<Eigen::VectorXd>(K) : std::nullopt);
    ASSERT_TRUE(sol.ok() && sol->converged);
    change = relative(sol->K, K);
    K = sol->K;
    warm = true;
  }
  EXPECT_LT(change, 1e-6);
  // Same fixed point to kl_tolerance (1e-6 relative) in K and in L.
  EXPECT_LT(relative(d->K, K), c.options.kl_tolerance) << relative(d->K, K);
  EXPECT_LT((d->L - blend_for(p, K).first).norm(), c.options.kl_tolerance);
}

TEST(KLIteration, InexactPassesReturnTheExactLqrOfTheReturnedBlend) {
  // Both designs end on inexact LQR passes (step tolerance 1e-4 x the previous change); the
  // exact LQR (the option's 1e-10) for the returned blend, from the returned K, stays within
  // kl_tolerance of it (rho 0.01: 6.9e-7, about the K/L residual r x kl_tolerance; rho 0.001:
  // the exact descent cannot resolve a decrease from K), and the returned L is the blend of K.
  for (double rho : {0.01, 0.001}) {
    const Case c = five_point_six_hz(1, rho);
    auto d = design(c, c.options);
    ASSERT_TRUE(d.ok()) << d.error().message;
    const Pieces p = pieces_of(c);
    const auto [L, row] = blend_for(p, d->K);
    EXPECT_LT((L - d->L).norm(), 1e-12) << "rho " << rho;
    auto exact = p.lqr.solve(row, rho, d->K);
    ASSERT_TRUE(exact.ok() && exact->converged);
    EXPECT_LT(relative(exact->K, d->K), c.options.kl_tolerance)
        << "rho " << rho << ": " << relative(exact->K, d->K);
  }
}

// Accelerometers with feed-through (D != 0: the rows of A and B, so they feel the surface
// commands at once), 16 sensors, the 8 Hz mode at zeta 0.032: the fit's K/L iteration at rho 1e-5
// overshoots (a limit cycle, no fixed point within reach) and the automatic search used to stop
// there with the converged rho 1e-4 design (zeta 0.0509; the modal filter 0.0535). Seed 18's
// modal filter reaches the goal only through a stalled iteration.
TEST(KLIteration, AStalledIterationStillGivesTheBestDesignOfItsBlendFamily) {
  test::SyntheticSpec spec;
  spec.sensors = 16;
  spec.modes[1].zeta = 0.032;
  const lti::StateSpace sys = test::make_aeroelastic_model(spec);
  ASSERT_GT(sys.D.norm(), 0.0);
  SynthesisOptions o;
  o.targets.frequencies_hz = {8.0};
  o.blend_rule = BlendRule::fit;
  SynthesisOptions fixed = o;
  fixed.rho = 1e-5;
  auto stalled = synthesize(sys, fixed);
  ASSERT_FALSE(stalled.ok());
  EXPECT_NE(stalled.error().message.find("K/L iteration would not converge in 60 passes"),
            std::string::npos)
      << stalled.error().message;
  for (BlendRule rule : {BlendRule::fit, BlendRule::automatic}) {
    o.blend_rule = rule;
    auto g = synthesize(sys, o);
    ASSERT_TRUE(g.ok()) << g.error().message;
    ASSERT_EQ(g->modes.size(), 1u);
    const ModeDesign& d = g->modes[0].design;
    EXPECT_FALSE(d.kl_converged);
    EXPECT_FALSE(d.goal_met);
    EXPECT_NE(d.shortfall.find("where the K/L iteration stalled"), std::string::npos)
        << d.shortfall;
    EXPECT_LE(d.K.norm(), o.max_mode_gain);
    const double zeta = damping_of(d.pole_closed);
    EXPECT_GT(zeta, 0.09) << d.shortfall;
    // The design is what the loop does: the closed loop of G is stable and its pole nearest the
    // design's has that damping.
    auto closed = close_loop(sys, g->G);
    ASSERT_TRUE(closed.ok()) << closed.error().message;
    const Eigen::VectorXcd poles = eigenvalues_of(closed->A).value();
    EXPECT_LT(poles.real().maxCoeff(), 0.0);
    Eigen::Index k = 0;
    (poles.array() - d.pole_closed).abs().minCoeff(&k);
    EXPECT_NEAR(damping_of(poles(k)), zeta, 1e-6);
  }
  // The search starting where the iteration stalls (its first rho) still gets that design.
  o.blend_rule = BlendRule::fit;
  o.rho_initial = 1e-5;
  auto from_stall = synthesize(sys, o);
  ASSERT_TRUE(from_stall.ok()) << from_stall.error().message;
  EXPECT_FALSE(from_stall->modes.at(0).design.kl_converged);
  EXPECT_GT(damping_of(from_stall->modes.at(0).design.pole_closed), 0.09);
  o.rho_initial = SynthesisOptions{}.rho_initial;
  // Seed 18: the modal filter stalls below rho 1e-5 and converged designs stop at zeta 0.0514;
  // a stalled design reaches the goal, and the least-gain one that does is the goal's design.
  spec.seed = 18;
  o.blend_rule = BlendRule::automatic;
  auto reached = synthesize(test::make_aeroelastic_model(spec), o);
  ASSERT_TRUE(reached.ok()) << reached.error().message;
  const ModeDesign& d = reached->modes.at(0).design;
  EXPECT_TRUE(d.goal_met) << d.shortfall;
  EXPECT_FALSE(d.kl_converged);
  EXPECT_GE(damping_of(d.pole_closed), o.target_damping);  // measured 0.2155 at rho 1e-6
  EXPECT_LE(d.K.norm(), o.max_mode_gain);
}

}  // namespace
}  // namespace midaas::synthesis
