#pragma once
// Frequency responses and classical single-loop margins (for the actuator-input loop margins of
// ALGORITHM.md section 8 and the rigid-body loops of the baseline comparison).

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "adapt/lti/state_space.hpp"
#include "platform/core/result.hpp"

namespace midaas::synthesis {

// H(jw) = C (jw I - A)^-1 B(:, input) + D(:, input), one column per frequency (p x nw).
class FrequencyResponse {
 public:
  static Result<FrequencyResponse> create(const lti::StateSpace& sys);
  // Response from `input` to every output at w (rad/s).
  Eigen::VectorXcd column(Eigen::Index input, double w) const;
  std::complex<double> entry(Eigen::Index output, Eigen::Index input, double w) const;
  // r H(jw)(:, input) at each w: O(n) per frequency in the modal form.
  std::vector<std::complex<double>> row_response(const Eigen::RowVectorXd& r, Eigen::Index input,
                                                 const std::vector<double>& w) const;

 private:
  lti::StateSpace sys_;
  bool modal_ = false;
  Eigen::VectorXcd lambda_;
  Eigen::MatrixXcd CX_, YB_;
};

std::vector<double> log_grid(double w_min, double w_max, int points);

struct LoopMargins {
  double gain_margin_db = 0.0;          // +inf when the phase never crosses -180 deg
  double gain_crossover_phase_w = 0.0;  // frequency of the phase crossover setting the GM
  double phase_margin_deg = 0.0;        // +inf when |L| never crosses 1
  double phase_margin_w = 0.0;
  double peak_gain = 0.0;  // max |L(jw)| on the grid
};

// Margins of a SISO loop L(jw) sampled on an increasing grid (negative feedback, 1 + L).
LoopMargins loop_margins(const std::vector<double>& w, const std::vector<std::complex<double>>& L);

// Loop broken at input k with every other loop of u = -G y closed: L_k = G(k,:) P_k(s).
Result<LoopMargins> input_loop_margins(const lti::StateSpace& sys, const Eigen::MatrixXd& G,
                                       Eigen::Index k, const std::vector<double>& w,
                                       std::vector<std::complex<double>>* response = nullptr);

}  // namespace midaas::synthesis
