#pragma once
// The subspace step: from the block-Hankel correlation matrix to the singular values, the order
// and (A, C) (ALGORITHM.md section 7; Verhaegen's PO-MOESP, the MOESP branch of SLICOT
// IB01AD/IB01BD). The rows [U_f; instruments] are factored by a rank-revealing (pivoted)
// Cholesky of their correlation (the row-pivoted LQ factor of the data, never an N x N
// projector), so band-limited inputs whose Hankel matrix is numerically singular are projected
// out along the directions they do carry; the SVD of the future outputs' part along the
// instruments after U_f is removed gives the extended observability matrix Gamma; C = its
// first p rows, A from shift invariance by least squares.

#include <Eigen/Dense>

#include "adapt/ssid/hankel_correlation.hpp"
#include "adapt/ssid/identify_options.hpp"
#include "platform/core/result.hpp"

namespace midaas::ssid {

struct SubspaceEstimate {
  Eigen::VectorXd singular_values;  // p s values, descending (SLICOT IB01AD's SV for MOESP)
  Eigen::Index order = 0;           // chosen model order n (given or from the gap)
  Eigen::Index states = 0;          // of the subspace step (>= n): identification order
  Eigen::Index block_rows = 0;      // s
  Eigen::Index input_rank = 0;      // numerical rank of the input block-Hankel rows
  Eigen::MatrixXd A;                // states x states (discrete)
  Eigen::MatrixXd C;                // p x states, original output units
  Eigen::VectorXd input_scale;      // per input: factor applied before the SVD (1 if off)
  Eigen::VectorXd output_scale;     // per output
};

// `correlation` holds the estimation record; `input_band_hz` (input_band.hpp) is quoted when
// the inputs do not excite the order. Errors: too few samples for the block rows, an
// identically zero channel, inputs of numerical rank below the order, an order the data or s
// do not support.
Result<SubspaceEstimate> estimate_subspace(const HankelCorrelation& correlation,
                                           const IdentifyOptions& options, double input_band_hz);

// The order with the largest gap log(sigma_k / sigma_{k+1}), k = 1 .. max_order, among values
// above tolerance * sigma_1.
Eigen::Index order_from_gap(const Eigen::VectorXd& singular_values, Eigen::Index max_order,
                            double tolerance);

// s when options.block_rows == 0 (documented in the README and IdentifyOptions::block_rows):
// for `inputs` model inputs (of `channels` input channels in all), `outputs`, `samples` and the
// input band in cycles per sample.
Eigen::Index default_block_rows(Eigen::Index inputs, Eigen::Index channels, Eigen::Index outputs,
                                Eigen::Index samples, double band_per_sample,
                                const IdentifyOptions& options);

}  // namespace midaas::ssid
