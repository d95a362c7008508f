#include "adapt/synthesis/design/mode_design.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>

#include "adapt/synthesis/blend/output_blend.hpp"
#include "adapt/synthesis/design/crossing_search.hpp"
#include "adapt/synthesis/model/pole_tracking.hpp"
#include "adapt/synthesis/verdict/report_text.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;

// Passes over which the K/L contraction rate is measured (max change per window).
constexpr int kContractionWindow = 5;
// K/L extrapolation: only for steps this aligned (cosine) shrinking at a steady rate in this range
// (faster converges anyway; slower is too uncertain to extrapolate).
constexpr double kAlignedSteps = 0.99;
constexpr double kMinExtrapolatedRate = 0.1;
constexpr double kMaxExtrapolatedRate = 0.9;
// LQR step tolerance of a K/L pass relative to the previous pass's change of K.
constexpr double kInexactFraction = 1e-4;
// Blend phases tried (over a half turn) where the K/L iteration cannot converge.
constexpr int kPhaseScanPoints = 16;

// Passes still needed to bring the latest pass-to-pass change below tol at the rate of the last
// window (largest change in it against the window before): infinite when it does not contract, 0
// before two windows are complete. Counted from the latest change, not from the window's largest
// (up to w - 1 passes older), which would stop a contraction that makes the limit.
double passes_to_tolerance(const std::vector<double>& change, double tol) {
  const size_t w = kContractionWindow, n = change.size();
  if (n < 2 * w)
    return 0.0;
  const double before = *std::max_element(change.end() - 2 * w, change.end() - w);
  const double last = *std::max_element(change.end() - w, change.end());
  if (change.back() <= tol)
    return 0.0;
  if (!(last < before))
    return std::numeric_limits<double>::infinity();
  return std::log(tol / change.back()) / (std::log(last / before) / static_cast<double>(w));
}

struct Blend {
  Eigen::RowVectorXd L;  // normalised, 1 x p
  Eigen::RowVectorXd c;  // L C W, 1 x n_r
};

struct Iterate {
  Eigen::VectorXd K;
  Blend blend;
  double damping = 0.0;
  cd pole;
  int kl_iterations = 0;
  int kl_extrapolations = 0;
  bool sign_cycle = false;
  bool kl_converged = true;  // false: a stalled iteration's design (best_stalled_design)
};

// Everything of one mode that does not change with K or rho.
class ModeProblem {
 public:
  // isolated: the modal-filter blends (BlendRule::modal_filter); unset: the least-squares fit.
  ModeProblem(const lti::StateSpace& sys, const RigidBodySplit& split, const OutputFeedbackLqr& lqr,
              Eigen::Index k, const OutputBlend& blend, const std::optional<BlendPair>& isolated,
              const SynthesisOptions& options)
      : sys_(sys), split_(split), lqr_(lqr), k_(k), options_(options) {
    const Eigenbasis& eb = lqr_.basis();
    yB_ = lqr_.modal_B().row(k_);
    const Eigen::RowVectorXcd y_full = eb.Y.row(k_) * split.W.transpose().cast<cd>();
    Lr_ = blend.fit(y_full.real());
    Li_ = blend.fit(y_full.imag());
    y_norm_ = y_full.norm();
    observability_ = std::max((Lr_ * sys.C).norm(), (Li_ * sys.C).norm()) / y_norm_;
    if (isolated) {
      // Re(alpha y) = Re(alpha) Re(y) - Im(alpha) Im(y): the same combination as the fit.
      Lr_ = isolated->for_one;
      Li_ = -isolated->for_j;
    }
    LCr_ = Lr_ * sys.C;
    LCi_ = Li_ * sys.C;
  }

  const OutputFeedbackLqr& lqr() const { return lqr_; }
  Eigen::Index index() const { return k_; }
  cd pole() const { return lqr_.basis().lambda(k_); }
  const Eigen::RowVectorXcd& yB() const { return yB_; }
  // Of the least-squares fit (either rule): the target's visibility in the admissible blends.
  double observability() const { return observability_; }

  Result<Blend> blend_for(const Eigen::VectorXd& K) const {
    const cd yb = (yB_ * K.cast<cd>()).value();
    if (!(std::abs(yb) > 0.0)) {
      return make_error("mode " + hz_of(pole()),
                        "input blend K does not excite the mode (y B K = 0)");
    }
    return blend_of(yb, K);
  }

  // The blend for the modal input y B K = yb (K only for alpha_rule exact_dc).
  Result<Blend> blend_of(cd yb, const Eigen::VectorXd& K) const {
    cd alpha = alpha_zero_at_origin(pole(), yb);
    const Eigen::MatrixXd& W = split_.W;
    if (options_.alpha_rule == AlphaRule::exact_dc) {
      // DC gain of a blend with row r: -(r W) A_r^-1 (W' B K) through the eigenbasis.
      const Eigenbasis& eb = lqr_.basis();
      const Eigen::VectorXcd f = lqr_.modal_B() * K.cast<cd>();
      auto dc = [&](const Eigen::RowVectorXd& LC) {
        const Eigen::RowVectorXcd gx = (LC * W).cast<cd>() * eb.X;
        cd s = 0.0;
        for (Eigen::Index i = 0; i < f.size(); ++i)
          s -= gx(i) * f(i) / eb.lambda(i);
        return s.real();
      };
      alpha = alpha_exact_dc(dc(LCr_), dc(LCi_), alpha);
    }
    const Eigen::RowVectorXd LC = alpha.real() * LCr_ - alpha.imag() * LCi_;
    const double nrm = LC.norm();
    if (!(nrm > 0.0))
      return make_error("mode " + hz_of(pole()), "blended output is zero");
    Blend b;
    b.L = (alpha.real() * Lr_ - alpha.imag() * Li_) / nrm;
    b.c = (LC / nrm) * W;
    return b;
  }

  Result<cd> closed_pole(const Eigen::VectorXd& K, const Blend& b) const {
    const Eigenbasis& eb = lqr_.basis();
    const Eigen::VectorXcd f = lqr_.modal_B() * K.cast<cd>();
    const Eigen::VectorXcd g = (b.c.cast<cd>() * eb.X).transpose();
    return track_rank_one_pole(eb.lambda, f.cwiseProduct(g), k_, options_.pole_tracking_steps);
  }

  // Where the K/L iteration cannot converge, the least-gain design reaching `goal` (else the most
  // damping one) within max_mode_gain of the blend family it moves in: each pass's LQR K with the
  // blend it was solved for, and (alpha zero_at_origin: the blend depends on K through the phase
  // of y B K only) the LQR K of the blend of each of kPhaseScanPoints phases over a half turn from
  // the last K's (each scan point warm-started from the one before). Every candidate is an LQR
  // optimum of its own blend, so its reduced closed loop is stable. Unset when none is within the
  // bound.
  std::optional<Iterate> best_stalled_design(
      double rho, double goal, const Eigen::VectorXd& K_last,
      const std::vector<std::pair<Eigen::VectorXd, Blend>>& passes, int& lqr_iterations,
      int& lqr_solves) const {
    std::optional<Iterate> best;
    auto consider = [&](const Eigen::VectorXd& K, const Blend& b) {
      if (!(K.norm() <= options_.max_mode_gain))
        return;
      auto p = closed_pole(K, b);
      if (!p.ok())
        return;
      const double zeta = damping_of(p.value());
      if (best && (best->damping >= goal ? !(zeta >= goal && K.norm() < best->K.norm())
                                         : !(zeta > best->damping)))
        return;
      best.emplace();
      best->K = K;
      best->blend = b;
      best->pole = p.value();
      best->damping = damping_of(best->pole);
      best->kl_converged = false;
    };
    for (const auto& [K, b] : passes)
      consider(K, b);
    if (options_.alpha_rule != AlphaRule::zero_at_origin)
      return best;
    const double phi0 = std::arg((yB_ * K_last.cast<cd>()).value());
    Eigen::VectorXd warm = K_last;
    for (int i = 1; i < kPhaseScanPoints; ++i) {
      auto b = blend_of(std::polar(1.0, phi0 + i * std::numbers::pi / kPhaseScanPoints), warm);
      if (!b.ok())
        continue;
      auto sol = lqr_.solve(b->c, rho, warm);
      if (!sol.ok())
        continue;
      lqr_iterations += sol->iterations;
      ++lqr_solves;
      if (!sol->converged)
        continue;
      warm = sol->K;
      consider(sol->K, b.value());
    }
    return best;
  }

  // K <-> L to convergence (up to sign) at a fixed rho, from K_start. When it cannot converge,
  // `stalled` (if given) receives best_stalled_design for the goal target_damping + margin.
  Result<Iterate> iterate(double rho, const Eigen::VectorXd& K_start, bool K_start_is_lqr,
                          int& lqr_iterations, int& lqr_solves,
                          std::optional<Iterate>* stalled = nullptr) const {
    Iterate it;
    it.K = K_start;
    auto blend = blend_for(it.K);
    if (!blend.ok())
      return blend.error();
    it.blend = blend.value();
    bool have_lqr = K_start_is_lqr;
    const double tol = options_.kl_tolerance;
    std::vector<double> change;   // relative change of K per pass (up to sign)
    Eigen::VectorXd step_before;  // the previous pass's K step (empty: none to extrapolate with)
    std::vector<std::pair<Eigen::VectorXd, Blend>> passes;  // each LQR K, the blend it solved
    auto give_up = [&](const std::string& why) -> Result<Iterate> {
      if (stalled) {
        *stalled = best_stalled_design(rho, options_.target_damping + options_.damping_margin, it.K,
                                       passes, lqr_iterations, lqr_solves);
        if (*stalled)
          (*stalled)->kl_iterations = it.kl_iterations;
      }
      return make_error("mode " + hz_of(pole()), why);
    };
    for (it.kl_iterations = 1; it.kl_iterations <= options_.kl_max_iterations; ++it.kl_iterations) {
      // Inexact passes: each LQR only as accurate as a fraction of the last K/L change (never
      // looser than needed to resolve kl_tolerance, never tighter than the LQR option). The
      // first pass's change is the move to this rho, not a K/L step: the second pass stays exact,
      // so a sign cycle (the second K the exact negative of the first) shows at once.
      DescentOptions descent = options_.lqr.descent;
      if (change.size() >= 2) {
        descent.step_tolerance =
            std::max(descent.step_tolerance, kInexactFraction * std::max(change.back(), tol));
      }
      auto sol = lqr_.solve(
          it.blend.c, rho, have_lqr ? std::optional<Eigen::VectorXd>(it.K) : std::nullopt, descent);
      if (!sol.ok()) {
        return make_error("mode " + hz_of(pole()), sol.error().message);
      }
      lqr_iterations += sol->iterations;
      ++lqr_solves;
      if (!sol->converged) {
        return make_error("mode " + hz_of(pole()),
                          "output-feedback LQR did not converge: " + sol->message);
      }
      auto next = blend_for(sol->K);
      if (!next.ok())
        return next.error();
      const Eigen::VectorXd& Kn = sol->K;
      if (stalled)
        passes.emplace_back(Kn, it.blend);
      const double scale = std::max(Kn.norm(), std::numeric_limits<double>::min());
      const bool same = (Kn - it.K).norm() <= tol * scale &&
                        (next->L - it.blend.L).norm() <= tol * it.blend.L.norm();
      const bool flipped = (Kn + it.K).norm() <= tol * scale &&
                           (next->L + it.blend.L).norm() <= tol * it.blend.L.norm();
      const bool was_lqr = have_lqr;
      change.push_back(std::min((Kn - it.K).norm(), (Kn + it.K).norm()) / scale);
      const Eigen::VectorXd step = Kn - it.K;
      it.K = Kn;
      it.blend = next.value();
      have_lqr = true;
      if (was_lqr && (same || flipped)) {
        it.sign_cycle = flipped && !same;
        auto p = closed_pole(it.K, it.blend);
        if (!p.ok())
          return p.error();
        it.pole = p.value();
        it.damping = damping_of(it.pole);
        return it;
      }
      // Stop as soon as the observed rate cannot converge within kl_max_iterations (a limit
      // cycle, or a contraction too slow), instead of running the remaining passes.
      if (const double to_go = passes_to_tolerance(change, tol);
          it.kl_iterations + to_go > options_.kl_max_iterations) {
        std::ostringstream msg;
        msg.precision(3);
        msg << "K/L iteration would not converge in " << options_.kl_max_iterations
            << " passes (change " << change.back() << " after " << it.kl_iterations << " passes, "
            << (std::isinf(to_go) ? "not contracting" : "contracting too slowly")
            << " over the last " << kContractionWindow << ")";
        return give_up(msg.str());
      }
      // Steady linear convergence (two aligned K/L steps, the second r times the first): jump to
      // the limit K + r / (1 - r) step. The next pass tests the jump like any K, so the answer is
      // still a K/L fixed point to kl_tolerance; limit cycles and sign flips are not aligned.
      if (step_before.size()) {
        const double r = step.norm() / step_before.norm();
        const double aligned = step.dot(step_before) / (step.norm() * step_before.norm());
        if (aligned > kAlignedSteps && r >= kMinExtrapolatedRate && r <= kMaxExtrapolatedRate) {
          const Eigen::VectorXd K_jump = it.K + (r / (1.0 - r)) * step;
          auto jumped = blend_for(K_jump);
          if (jumped.ok()) {
            it.K = K_jump;
            it.blend = jumped.value();
            step_before.resize(0);
            ++it.kl_extrapolations;
            continue;
          }
        }
      }
      // The first pass's step is the move to this rho, not one of the K/L map.
      if (it.kl_iterations >= 2 && was_lqr)
        step_before = step;
    }
    std::ostringstream msg;
    msg << "K/L iteration did not converge in " << options_.kl_max_iterations << " passes";
    return give_up(msg.str());
  }

 private:
  const lti::StateSpace& sys_;
  const RigidBodySplit& split_;
  const OutputFeedbackLqr& lqr_;
  Eigen::Index k_;
  const SynthesisOptions& options_;
  Eigen::RowVectorXcd yB_;
  Eigen::RowVectorXd Lr_, Li_, LCr_, LCi_;
  double y_norm_ = 1.0;
  double observability_ = 0.0;
};

}  // namespace

namespace {

// Index of the eigenvalue nearest to p in p's half plane, and its distance.
std::pair<Eigen::Index, double> nearest_pole(const Eigenbasis& eb, cd p) {
  Eigen::Index best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < eb.lambda.size(); ++i) {
    if ((eb.lambda(i).imag() >= 0.0) != (p.imag() >= 0.0))
      continue;
    const double d = std::abs(eb.lambda(i) - p);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return {best, best_d};
}

}  // namespace

// The modal filter's blends of one set-up, built by the first design that uses them (a fit that
// meets the goal never does) and shared by every rho after it.
struct IsolatedBlends {
  std::once_flag built;
  std::optional<Result<BlendPair>> pair;
  double ridge = 0.0;  // the blend_ridge they were built with
};

// What both blend rules design on: the reduced plant's solver, the target's index, the blend
// constraints (so blend_rule auto builds them once for the fit and the modal filter).
struct ModeSetup {
  Eigen::MatrixXd Br;  // W' B over the synthesis inputs
  OutputFeedbackLqr lqr;
  Eigen::Index k = 0;
  OutputBlend blend;
  std::string where;  // "mode <target> Hz"
  std::unique_ptr<IsolatedBlends> isolated = std::make_unique<IsolatedBlends>();
};

namespace {

Result<ModeSetup> set_up_mode(const lti::StateSpace& sys, const std::vector<Eigen::Index>& inputs,
                              const RigidBodySplit& split, cd target,
                              const SynthesisOptions& options, const std::string& where) {
  const Eigen::MatrixXd Ar = split.W.transpose() * sys.A * split.W;
  if (inputs.empty())
    return make_error(where, "no synthesis input");
  Eigen::MatrixXd Bs(sys.B.rows(), static_cast<Eigen::Index>(inputs.size()));
  for (size_t j = 0; j < inputs.size(); ++j) {
    if (inputs[j] < 0 || inputs[j] >= sys.B.cols())
      return make_error(where, "synthesis input index out of range");
    Bs.col(static_cast<Eigen::Index>(j)) = sys.B.col(inputs[j]);
  }
  Eigen::MatrixXd Br = split.W.transpose() * Bs;
  auto lqr = OutputFeedbackLqr::create(Ar, Br, options.lqr);
  if (!lqr.ok())
    return make_error(where, lqr.error().message);
  const auto [k, dist] = nearest_pole(lqr->basis(), target);
  if (dist > 1e-3 * std::max(1.0, std::abs(target))) {
    return make_error(where, "target pole not found among the non-rigid poles");
  }
  // L D = 0 over ALL inputs (also those not used for synthesis, e.g. throttle): no input's
  // feed-through may reach the blended signal.
  auto blend = OutputBlend::create(sys.C, sys.D, split.V, options.rank_tolerance,
                                   options.blend_noise_rms, options.blend_fit_tolerance);
  if (!blend.ok())
    return make_error(where, blend.error().message);
  return ModeSetup{std::move(Br), std::move(lqr.value()), k, std::move(blend.value()), where};
}

Result<ModeDesign> finish_design(ModeDesign out, const Iterate& best, const ModeProblem& mode,
                                 const std::vector<std::complex<double>>& track,
                                 const SynthesisOptions& options, int lqr_iterations,
                                 int lqr_solves, const std::string& where);

// One blend rule (fit or modal_filter) on a set-up mode.
Result<ModeDesign> design_with(const ModeSetup& setup, BlendRule rule, const lti::StateSpace& sys,
                               const RigidBodySplit& split,
                               const std::vector<std::complex<double>>& track,
                               const SynthesisOptions& options, const std::string& where) {
  const OutputFeedbackLqr& lqr = setup.lqr;
  const Eigen::Index k = setup.k;
  const Eigen::MatrixXd& Br = setup.Br;
  std::optional<BlendPair> isolated;
  if (rule == BlendRule::modal_filter) {
    // Leakage weight of each other mode: its modal controllability |y_j B| (scale-free with x_j).
    auto isolate = [&] {
      const Eigenbasis& b = lqr.basis();
      const Eigen::VectorXd weight = lqr.modal_B().rowwise().norm();
      return setup.blend.isolate(split.W.cast<cd>() * b.X, k, b.partner[size_t(k)], weight,
                                 options.blend_ridge);
    };
    IsolatedBlends& built = *setup.isolated;
    std::call_once(built.built, [&] {
      built.pair = isolate();
      built.ridge = options.blend_ridge;
    });
    const Result<BlendPair> pair = built.ridge == options.blend_ridge ? *built.pair : isolate();
    if (!pair.ok())
      return make_error(where, pair.error().message);
    isolated = pair.value();
  }
  ModeProblem mode(sys, split, lqr, k, setup.blend, isolated, options);
  const Eigenbasis& eb = lqr.basis();
  const Eigen::RowVectorXcd& yB = mode.yB();
  const double reach = yB.norm() / (eb.Y.row(k).norm() * Br.norm());
  if (!(reach > options.reachability_tolerance)) {
    std::ostringstream msg;
    msg << "mode is unreachable: zero modal controllability (|y B| / (|y| |B|) = " << reach << ")";
    return make_error(where, msg.str());
  }
  if (!(mode.observability() > options.reachability_tolerance)) {
    return make_error(where, "mode is unobservable in the sensor blend (after L D = 0, L C V = 0)");
  }
  // K0: the input direction that best excites the mode.
  Eigen::MatrixXd Y2(2, yB.size());
  Y2.row(0) = yB.real();
  Y2.row(1) = yB.imag();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Y2, Eigen::ComputeFullV);
  const Eigen::VectorXd K0 = svd.matrixV().col(0);

  ModeDesign out;
  out.blend = rule;
  out.pole_open = mode.pole();
  out.lyapunov_path = mode.lqr().path();
  out.eigenvector_condition = eb.condition;
  int lqr_iterations = 0, lqr_solves = 0;
  Iterate best;
  auto finish = [&](const Iterate& chosen) {
    return finish_design(out, chosen, mode, track, options, lqr_iterations, lqr_solves, where);
  };
  if (options.rho) {
    auto it = mode.iterate(*options.rho, K0, false, lqr_iterations, lqr_solves);
    if (!it.ok())
      return it.error();
    best = it.value();
    out.rho = *options.rho;
    out.goal_met = best.damping >= options.target_damping;
    if (!out.goal_met) {
      std::ostringstream msg;
      msg.precision(4);
      msg << "zeta " << best.damping << " at the fixed rho " << *options.rho;
      out.shortfall = msg.str();
    }
  } else {
    // Largest rho (least effort) whose damping reaches the goal: bracket by decades, then
    // narrow the crossing on log rho (crossing_search.hpp). Each K/L iteration starts from the
    // previous answer.
    out.rho_automatic = true;
    const double goal = options.target_damping + options.damping_margin;
    Eigen::VectorXd K_warm = K0;
    bool warm_is_lqr = false;
    std::vector<CrossingSample> samples;  // every rho tried, in order
    // The most damping any converged design within the gain bound gave: what the mode gets when
    // the goal is out of reach (a goal, not a requirement; ALGORITHM.md section 8).
    std::optional<Iterate> reachable;
    double reachable_rho = 0.0;
    // A stalled K/L iteration's design that reaches the goal: the least-gain one over the rho
    // tried, the goal's design when no fixed point reaches it.
    std::optional<Iterate> stalled_at_goal;
    double stalled_at_goal_rho = 0.0;
    auto run = [&](double rho) -> Result<Iterate> {
      std::optional<Iterate> stalled;
      auto it = mode.iterate(rho, K_warm, warm_is_lqr, lqr_iterations, lqr_solves, &stalled);
      // A stalled K/L iteration's best design (within the gain bound) still competes for the
      // best reachable damping; it is no bracket sample (not a fixed point of the family).
      if (!it.ok() && stalled && stalled->damping >= goal) {
        if (!stalled_at_goal || stalled->K.norm() < stalled_at_goal->K.norm()) {
          stalled_at_goal = std::move(stalled);
          stalled_at_goal_rho = rho;
        }
      } else if (!it.ok() && stalled && (!reachable || stalled->damping > reachable->damping)) {
        reachable = std::move(stalled);
        reachable_rho = rho;
      }
      if (it.ok()) {
        K_warm = it->K;
        warm_is_lqr = true;
        samples.push_back({rho, it->damping - goal});
        if (it->K.norm() <= options.max_mode_gain &&
            (!reachable || it->damping > reachable->damping)) {
          reachable = it.value();
          reachable_rho = rho;
        }
      }
      return it;
    };
    // The goal is out of reach: the best reachable design, and why the goal is not met. When the
    // gain bound stops the search at beyond_rho, the most damping within it lies where ||K|| meets
    // the bound: narrowed on log rho (||K|| falls as rho rises along the family).
    auto short_of_goal = [&](const std::string& why,
                             double beyond_rho = 0.0) -> Result<ModeDesign> {
      for (double within = reachable_rho, beyond = beyond_rho;
           reachable && beyond > 0.0 && within / beyond > options.rho_ratio_tolerance;) {
        const double mid = std::sqrt(within * beyond);
        auto at = run(mid);
        (at.ok() && at->K.norm() <= options.max_mode_gain ? within : beyond) = mid;
      }
      if (stalled_at_goal) {
        out.rho = stalled_at_goal_rho;
        return finish(*stalled_at_goal);
      }
      if (!reachable || !(reachable->damping > damping_of(mode.pole())))
        return make_error(where, why);
      out.goal_met = false;
      out.shortfall = why;
      if (!reachable->kl_converged) {
        std::ostringstream msg;
        msg.precision(4);
        msg << "; the design (zeta " << reachable->damping << ") is the best LQR design of the "
            << "blend family at rho " << reachable_rho << ", where the K/L iteration stalled";
        out.shortfall += msg.str();
      }
      out.rho = reachable_rho;
      return finish(*reachable);
    };
    double rho = std::clamp(options.rho_initial, options.rho_min, options.rho_max);
    auto first = run(rho);
    if (!first.ok()) {
      // A stall at the first rho still leaves its family's LQR designs to choose from.
      return stalled_at_goal || reachable ? short_of_goal(first.error().message) : first.error();
    }
    double lo = 0.0, hi = 0.0;  // damping(lo) >= goal > damping(hi)
    Iterate at_lo;
    if (first->damping >= goal) {
      lo = rho;
      at_lo = first.value();
      hi = rho;
      while (true) {
        if (hi >= options.rho_max) {
          hi = 0.0;
          break;
        }
        hi = std::min(hi * 10.0, options.rho_max);
        auto it = run(hi);
        if (!it.ok())
          return it.error();
        if (it->damping < goal)
          break;
        lo = hi;
        at_lo = it.value();
      }
    } else {
      hi = rho;
      lo = rho;
      double best_damping = first->damping;
      while (true) {
        if (lo <= options.rho_min) {
          std::ostringstream msg;
          msg.precision(4);
          msg << "target damping " << goal << " unreachable: best " << best_damping
              << " at rho = " << options.rho_min;
          return short_of_goal(msg.str());
        }
        lo = std::max(lo / 10.0, options.rho_min);
        auto it = run(lo);
        if (!it.ok())
          return short_of_goal(it.error().message);
        best_damping = std::max(best_damping, it->damping);
        if (it->damping >= goal) {
          at_lo = it.value();
          break;
        }
        if (it->K.norm() > options.max_mode_gain) {
          std::ostringstream msg;
          msg.precision(4);
          msg << "target damping " << goal << " unreachable within the gain bound: zeta "
              << it->damping << " at ||K|| = " << it->K.norm() << " > max_mode_gain "
              << options.max_mode_gain;
          return short_of_goal(msg.str(), lo);
        }
        hi = lo;
      }
    }
    if (hi > 0.0) {
      // The bracket ends are the last two samples; the one before them (if any) is outside.
      const size_t n = samples.size();
      const CrossingSample& a = samples[n - 1];
      const CrossingSample& b = samples[n - 2];
      CrossingBracket bracket{a.value >= 0.0 ? a : b, a.value >= 0.0 ? b : a};
      std::optional<CrossingSample> prior;
      if (n >= 3)
        prior = samples[n - 3];
      auto narrowed = narrow_crossing(bracket, prior, options.rho_ratio_tolerance,
                                      [&](double r) -> Result<double> {
                                        auto it = run(r);
                                        if (!it.ok())
                                          return it.error();
                                        if (it->damping >= goal)
                                          at_lo = it.value();
                                        return it->damping - goal;
                                      });
      if (!narrowed.ok())
        return narrowed.error();
      lo = narrowed->lo.rho;
    }
    best = at_lo;
    out.rho = lo;
    if (best.K.norm() > options.max_mode_gain) {
      std::ostringstream msg;
      msg << "target damping needs ||K|| = " << best.K.norm() << " > max_mode_gain "
          << options.max_mode_gain;
      return short_of_goal(msg.str(), lo);
    }
  }
  return finish(best);
}

// The design's record from its chosen iterate, with every tracked pole through its closure.
Result<ModeDesign> finish_design(ModeDesign out, const Iterate& best, const ModeProblem& mode,
                                 const std::vector<std::complex<double>>& track,
                                 const SynthesisOptions& options, int lqr_iterations,
                                 int lqr_solves, const std::string& where) {
  const Eigenbasis& eb = mode.lqr().basis();
  out.K = best.K;
  out.L = best.blend.L;
  out.pole_closed = best.pole;
  out.kl_iterations = best.kl_iterations;
  out.kl_extrapolations = best.kl_extrapolations;
  out.sign_cycle = best.sign_cycle;
  out.kl_converged = best.kl_converged;
  out.lqr_iterations = lqr_iterations;
  out.lqr_solves = lqr_solves;
  // Follow the other poles through this closure (rank one in the eigenbasis).
  const Eigen::VectorXcd f = mode.lqr().modal_B() * out.K.cast<cd>();
  const Eigen::VectorXcd g = (best.blend.c.cast<cd>() * eb.X).transpose();
  const Eigen::VectorXcd q = f.cwiseProduct(g);
  for (cd p : track) {
    const auto [i, d] = nearest_pole(eb, p);
    if (d > 1e-3 * std::max(1.0, std::abs(p))) {
      return make_error(where, "tracked pole " + hz_of(p) + " not found among the non-rigid poles");
    }
    auto moved = track_rank_one_pole(eb.lambda, q, i, options.pole_tracking_steps);
    if (!moved.ok())
      return make_error(where, moved.error().message);
    out.tracked_closed.push_back(moved.value());
  }
  return out;
}

}  // namespace

Result<PreparedMode> PreparedMode::create(const lti::StateSpace& sys,
                                          const std::vector<Eigen::Index>& inputs,
                                          const RigidBodySplit& split, std::complex<double> target,
                                          const SynthesisOptions& options) {
  auto setup = set_up_mode(sys, inputs, split, target, options, "mode " + hz_of(target));
  if (!setup.ok())
    return setup.error();
  PreparedMode out;
  out.setup_ = std::make_shared<const ModeSetup>(std::move(setup.value()));
  return out;
}

Result<ModeDesign> design_mode(const lti::StateSpace& sys, const std::vector<Eigen::Index>& inputs,
                               const RigidBodySplit& split, std::complex<double> target,
                               const std::vector<std::complex<double>>& track,
                               const SynthesisOptions& options) {
  auto prepared = PreparedMode::create(sys, inputs, split, target, options);
  if (!prepared.ok())
    return prepared.error();
  return design_mode(prepared.value(), sys, split, track, options);
}

Result<ModeDesign> design_mode(const PreparedMode& prepared, const lti::StateSpace& sys,
                               const RigidBodySplit& split,
                               const std::vector<std::complex<double>>& track,
                               const SynthesisOptions& options,
                               std::optional<ModeDesign>* other_family) {
  const ModeSetup* setup = prepared.setup_.get();
  const std::string& where = setup->where;
  if (options.blend_rule != BlendRule::automatic)
    return design_with(*setup, options.blend_rule, sys, split, track, options, where);
  auto fitted = design_with(*setup, BlendRule::fit, sys, split, track, options, where);
  // At a fixed rho the fit is the design whenever it converges (the rule picks a family, the
  // caller the effort); with rho automatic, the modal filter also where the fit misses the goal.
  if (fitted.ok() && (fitted->goal_met || options.rho))
    return fitted;
  auto filtered = design_with(*setup, BlendRule::modal_filter, sys, split, track, options, where);
  // Short of the goal with both: the one that damps more.
  if (filtered.ok() && (!fitted.ok() || filtered->goal_met ||
                        damping_of(filtered->pole_closed) > damping_of(fitted->pole_closed))) {
    if (other_family && fitted.ok())
      *other_family = std::move(fitted.value());
    return filtered;
  }
  if (fitted.ok()) {
    if (other_family && filtered.ok())
      *other_family = std::move(filtered.value());
    return fitted;
  }
  // Both messages already start with the mode ("mode 9.802 Hz: ..."): name it once.
  std::string second = filtered.error().message;
  if (const std::string prefix = where + ": "; second.rfind(prefix, 0) == 0)
    second.erase(0, prefix.size());
  return Error{fitted.error().message + "; with the modal filter: " + second};
}

}  // namespace midaas::synthesis
