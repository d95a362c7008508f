#pragma once
// Moerder & Calise descent for static output feedback (ALGORITHM.md section 4): from a
// stabilising K, step K <- K + t (K_upd - K); t starts at 1 and is halved until the closed loop
// is Hurwitz and the cost decreases enough (Armijo), then one quadratic refinement of t.

#include <Eigen/Dense>
#include <functional>
#include <string>

#include "platform/core/result.hpp"

namespace midaas::synthesis {

struct CostEvaluation {
  bool stable = false;        // closed loop Hurwitz (else the other fields are meaningless)
  double cost = 0.0;          // J = trace(P X0)
  Eigen::MatrixXd gradient;   // dJ/dK
  Eigen::MatrixXd direction;  // Moerder-Calise step K_upd - K (a descent direction)
};

using CostFunction = std::function<CostEvaluation(const Eigen::MatrixXd& K)>;

struct DescentOptions {
  int max_iterations = 400;
  int max_halvings = 40;
  double armijo = 1e-4;           // sufficient decrease fraction of the predicted decrease
  double step_tolerance = 1e-10;  // ||K_upd - K|| <= tol (1 + ||K||)
  double cost_tolerance = 1e-14;  // relative decrease below this (twice) ends the descent
  // One-shot minimiser of the quadratic through J(0), J'(0), J(t).
  bool quadratic_refinement = true;
  // BFGS acceleration of the Moerder-Calise direction (back to plain MC when it does not descend).
  bool quasi_newton = true;
};

struct DescentResult {
  Eigen::MatrixXd K;
  double cost = 0.0;
  int iterations = 0;
  int evaluations = 0;
  bool converged = false;
  std::string message;  // why it stopped
};

// Fails (with the reason) when K0 is not stabilising or a cost evaluation breaks down. A run that
// exhausts max_iterations returns converged = false with the message. at_K0: cost(K0) when the
// caller already has it (saves that evaluation).
Result<DescentResult> moerder_calise_descent(const CostFunction& cost, const Eigen::MatrixXd& K0,
                                             const DescentOptions& options,
                                             const CostEvaluation* at_K0 = nullptr);

}  // namespace midaas::synthesis
