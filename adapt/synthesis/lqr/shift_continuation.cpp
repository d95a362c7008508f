#include "adapt/synthesis/lqr/shift_continuation.hpp"

#include <cmath>
#include <sstream>

namespace midaas::synthesis {

Result<ShiftPath> continue_shift(const ShiftedSolve& solve, double open_loop_abscissa,
                                 const Eigen::MatrixXd& K_start, double shift_margin, int max_steps,
                                 int iterations_per_step) {
  ShiftPath path;
  path.K = K_start;
  double sigma = open_loop_abscissa + shift_margin * std::max(1.0, std::abs(open_loop_abscissa));
  for (path.steps = 0; path.steps < max_steps; ++path.steps) {
    auto r = solve(sigma, path.K, iterations_per_step);
    if (!r.ok()) {
      std::ostringstream msg;
      msg << "shift continuation failed at sigma = " << sigma << ": " << r.error().message;
      return make_error("flutter start", msg.str());
    }
    path.K = r->first;
    const double margin = r->second;  // abscissa of A - sigma I - B K C, < 0
    if (!(margin < 0.0))
      return make_error("flutter start", "shifted closed loop lost stability");
    // The unshifted loop has abscissa margin + sigma.
    if (margin + sigma < 0.0) {
      ++path.steps;
      return path;
    }
    const double next = sigma + 0.5 * margin;
    if (sigma - next < 1e-9 * std::max(1.0, std::abs(open_loop_abscissa))) {
      std::ostringstream msg;
      msg << "unstable mode cannot be stabilised by this loop (shift stalls at sigma = " << sigma
          << ")";
      return make_error("flutter start", msg.str());
    }
    sigma = std::max(0.0, next);
  }
  std::ostringstream msg;
  msg << "no stabilising gain after " << max_steps << " shift steps (sigma = " << sigma << ")";
  return make_error("flutter start", msg.str());
}

}  // namespace midaas::synthesis
