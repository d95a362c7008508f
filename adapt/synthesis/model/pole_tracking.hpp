#pragma once
// Following poles through a gain homotopy instead of matching nearest poles, which swaps closely
// spaced modes (ALGORITHM.md section 6).

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "adapt/lti/state_space.hpp"
#include "platform/core/result.hpp"

namespace midaas::synthesis {

// Eigenvalue of diag(lambda) - kappa f g' that starts at lambda(t) for kappa = 0, followed to
// kappa = 1 by Newton continuation on the secular equation
//   (s - l_t) (1 + kappa sum_{i != t} q_i / (s - l_i)) + kappa q_t = 0,   q = f .* g.
Result<std::complex<double>> track_rank_one_pole(const Eigen::VectorXcd& lambda,
                                                 const Eigen::VectorXcd& q, Eigen::Index t,
                                                 int steps);

// Poles of the closed loop of u = -kappa G y + v for kappa = 0 .. 1 in `steps` steps (dense
// eigenvalues), each start pole followed to kappa = 1 by continuity (greedy unique matching).
Result<std::vector<std::complex<double>>> track_poles_dense(
    const lti::StateSpace& sys, const Eigen::MatrixXd& G,
    const std::vector<std::complex<double>>& start, int steps);

}  // namespace midaas::synthesis
