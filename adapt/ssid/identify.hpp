#pragma once
// Subspace identification of a discrete state-space model with initial-state estimation
// (ALGORITHM.md section 7): correlation of the block-Hankel data (streaming, BLAS-3), PO-MOESP
// projection and SVD -> order, A, C; real modal form; pole constraint; B, D, x0 by least
// squares on the output equation. See adapt/ssid/README.md for the promises and their tests.

#include <Eigen/Dense>
#include <vector>

#include "adapt/lti/state_space.hpp"
#include "adapt/ssid/identify_options.hpp"
#include "adapt/ssid/modal_form.hpp"
#include "adapt/ssid/signal_view.hpp"
#include "platform/core/result.hpp"

namespace midaas::ssid {

struct Identification {
  lti::StateSpace model;  // discrete (Ts), real modal form: A block diagonal by frequency
  Eigen::VectorXd x0;     // initial state of the estimation record, in the model's basis
  Eigen::VectorXd singular_values;
  Eigen::Index order = 0;      // states of `model` (after removed poles)
  Eigen::Index svd_order = 0;  // order of the subspace step (singular vectors used, >= order)
  Eigen::Index block_rows = 0;
  double reduction_band_hz = 0;  // modes up to this ranked first in the reduction
  std::vector<std::complex<double>> unconstrained_poles;  // eig(A) as identified
  std::vector<PoleIssue> pole_issues;  // unstable / non-physical poles and what was done
  double modal_condition = 1.0;
  double seconds_correlation = 0, seconds_subspace = 0, seconds_least_squares = 0;
};

// Identifies a model from `data` (the estimation record) sampled every Ts seconds.
Result<Identification> identify(const IoData& data, double Ts, const IdentifyOptions& options);

}  // namespace midaas::ssid
