#pragma once
// Stabilising start for an unstable open loop (flutter) by shift continuation (ALGORITHM.md
// section 4): solve the problem for A - sigma I, where K = 0 is stabilising, then lower sigma to
// 0, each time by half the closed loop's current stability margin so the previous gain stays
// stabilising.

#include <Eigen/Dense>
#include <functional>
#include <utility>

#include "platform/core/result.hpp"

namespace midaas::synthesis {

// solve(sigma, K_start, max_iterations) -> (K, spectral abscissa of the shifted closed loop).
using ShiftedSolve = std::function<Result<std::pair<Eigen::MatrixXd, double>>(
    double sigma, const Eigen::MatrixXd& K_start, int max_iterations)>;

struct ShiftPath {
  Eigen::MatrixXd K;  // stabilising for sigma = 0
  int steps = 0;
};

Result<ShiftPath> continue_shift(const ShiftedSolve& solve, double open_loop_abscissa,
                                 const Eigen::MatrixXd& K_start, double shift_margin, int max_steps,
                                 int iterations_per_step);

}  // namespace midaas::synthesis
