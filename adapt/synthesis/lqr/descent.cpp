#include "adapt/synthesis/lqr/descent.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace midaas::synthesis {
namespace {

// Relative change of J below which the cost evaluation cannot tell a decrease from roundoff.
constexpr double kCostResolution = 1e-13;

}  // namespace

Result<DescentResult> moerder_calise_descent(const CostFunction& cost, const Eigen::MatrixXd& K0,
                                             const DescentOptions& options,
                                             const CostEvaluation* at_K0) {
  DescentResult out;
  out.K = K0;
  CostEvaluation current = at_K0 ? *at_K0 : cost(K0);
  ++out.evaluations;
  if (!current.stable || !std::isfinite(current.cost)) {
    return make_error("output-feedback LQR", "starting gain does not stabilise the closed loop");
  }
  int small_decreases = 0;
  double last_resolution_step = std::numeric_limits<double>::infinity();
  const Eigen::Index N = K0.size();
  Eigen::MatrixXd H;  // BFGS inverse-Hessian approximation (empty until the first update)
  for (out.iterations = 0; out.iterations < options.max_iterations; ++out.iterations) {
    if (!current.direction.allFinite() || !current.gradient.allFinite()) {
      return make_error("output-feedback LQR", "non-finite update direction");
    }
    // Converged when the Moerder-Calise step K_upd - K (zero exactly at the necessary
    // conditions) is negligible.
    if (current.direction.norm() <= options.step_tolerance * (1.0 + out.K.norm())) {
      out.converged = true;
      out.message = "converged (step below tolerance)";
      break;
    }
    const Eigen::Map<const Eigen::VectorXd> g(current.gradient.data(), N);
    Eigen::MatrixXd d = current.direction;
    double slope = (current.gradient.array() * d.array()).sum();  // dJ/dt at t = 0
    if (H.size()) {
      // Quasi-Newton acceleration of the Moerder-Calise direction; fall back when it does not
      // descend.
      Eigen::MatrixXd dq(d.rows(), d.cols());
      Eigen::Map<Eigen::VectorXd>(dq.data(), N) = -H * g;
      const double slope_q = (current.gradient.array() * dq.array()).sum();
      if (slope_q < 0.0 && dq.allFinite()) {
        d = dq;
        slope = slope_q;
      } else {
        H.resize(0, 0);
      }
    }
    if (!(slope < 0.0)) {
      out.converged = true;
      out.message = "converged (no descent left along the update)";
      break;
    }
    double t = 1.0;
    CostEvaluation trial;
    bool accepted = false;
    // Below the cost resolution J cannot rank the steps: the full step is taken on stability (and
    // no increase beyond roundoff) while the Moerder-Calise step keeps shrinking, so K still
    // converges to step_tolerance instead of stopping wherever roundoff first hides the decrease.
    const double resolution = kCostResolution * std::abs(current.cost);
    const bool at_resolution = -slope < resolution;
    if (at_resolution && !(current.direction.norm() < last_resolution_step)) {
      out.converged = true;
      out.message = "converged (step no longer shrinking at the cost resolution)";
      break;
    }
    for (int h = 0; h <= options.max_halvings; ++h, t *= 0.5) {
      // Once the full step fails, a predicted decrease below what J resolves is not worth an
      // evaluation: further halvings would only accept roundoff (the floor below ends the descent).
      if (h > 0 && -slope * t < resolution)
        break;
      trial = cost(out.K + t * d);
      ++out.evaluations;
      if (trial.stable && std::isfinite(trial.cost) &&
          (trial.cost <= current.cost + options.armijo * t * slope ||
           (at_resolution && trial.cost <= current.cost + resolution))) {
        accepted = true;
        break;
      }
    }
    // Only consecutive resolution-regime steps are compared: after a resolved step the next one
    // at the resolution must shrink relative to its own predecessor, not to an older step.
    last_resolution_step =
        at_resolution ? current.direction.norm() : std::numeric_limits<double>::infinity();
    if (!accepted) {
      // Roundoff floor: the predicted decrease is below what J can resolve.
      if (-slope * t < kCostResolution * std::abs(current.cost)) {
        out.converged = true;
        out.message = "converged (decrease below cost resolution)";
        break;
      }
      std::ostringstream msg;
      msg << "line search failed after " << options.max_halvings
          << " halvings (J = " << current.cost << ", slope " << slope << ")";
      return make_error("output-feedback LQR", msg.str());
    }
    if (options.quadratic_refinement && !at_resolution) {
      // Quadratic through J(0), J'(0) and J(t): minimiser t* = -J'(0) t^2 / (2 (J(t) - J(0) - J'(0)
      // t)).
      const double curvature = trial.cost - current.cost - slope * t;
      if (curvature > 0.0) {
        const double tq = -slope * t * t / (2.0 * curvature);
        if (tq > 0.0 && std::abs(tq - t) > 1e-3 * t && tq < 8.0 * t) {
          CostEvaluation refined = cost(out.K + tq * d);
          ++out.evaluations;
          if (refined.stable && std::isfinite(refined.cost) && refined.cost < trial.cost) {
            trial = std::move(refined);
            t = tq;
          }
        }
      }
    }
    const double decrease = current.cost - trial.cost;
    out.K += t * d;
    if (options.quasi_newton) {
      const Eigen::VectorXd s = t * Eigen::Map<const Eigen::VectorXd>(d.data(), N);
      const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(trial.gradient.data(), N) - g;
      const double sy = s.dot(y);
      if (sy > 1e-300) {
        if (!H.size())
          H = (sy / y.squaredNorm()) * Eigen::MatrixXd::Identity(N, N);
        const double r = 1.0 / sy;
        const Eigen::MatrixXd V = Eigen::MatrixXd::Identity(N, N) - r * s * y.transpose();
        H = V * H * V.transpose() + r * s * s.transpose();
      }
    }
    current = std::move(trial);
    if (at_resolution) {
      small_decreases = 0;  // ended by the step rules above, not by the (unresolved) cost
    } else if (decrease <= options.cost_tolerance * std::abs(current.cost)) {
      if (++small_decreases >= 2) {
        out.converged = true;
        out.message = "converged (cost stationary)";
        ++out.iterations;
        break;
      }
    } else {
      small_decreases = 0;
    }
  }
  if (!out.converged) {
    std::ostringstream msg;
    msg << "no convergence in " << options.max_iterations << " iterations (step norm "
        << current.direction.norm() << ")";
    out.message = msg.str();
  }
  out.cost = current.cost;
  return out;
}

}  // namespace midaas::synthesis
