#pragma once
// Real modal (block-diagonal) form of an identified discrete A: A T = T A_m with 1x1 blocks for
// real poles and 2x2 blocks [[sigma, omega], [-omega, sigma]] for a pair sigma +- j omega. The
// identified model is returned in this basis: its poles are exactly the block values, spurious
// poles can be moved or removed block by block, and the least squares for B, D and x0 become
// sums of scalar recursions (output_equation.hpp).

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "adapt/ssid/identify_options.hpp"
#include "platform/core/result.hpp"

namespace midaas::ssid {

struct ModalBlock {
  Eigen::Index start = 0;     // first state of the block
  int size = 1;               // 1 (real pole) or 2 (complex pair)
  std::complex<double> pole;  // discrete pole (Im > 0 for a pair)
};

struct RealModalForm {
  Eigen::MatrixXd T;               // columns: real basis (Re v, Im v for a pair)
  std::vector<ModalBlock> blocks;  // by increasing |log z| (continuous frequency)
  double condition = 1.0;          // 2-norm condition number of T
};

// Fails when A has no usable eigenvector basis (condition above `condition_limit`).
Result<RealModalForm> real_modal_form(const Eigen::MatrixXd& A, double condition_limit);

// The block-diagonal matrix of `blocks` (n x n).
Eigen::MatrixXd block_diagonal(const std::vector<ModalBlock>& blocks, Eigen::Index n);

// Dominance of every modal term of (A, Cw, Bw) in the real modal form: the 2-norm of
// Cw_b (z I - A_b)^-1 Bw_b at the block's own resonance (z = e^{j arg pole}; z = +-1 for a real
// pole), i.e. the peak gain of that term (the dominant-pole index |R| / |Re lambda|).
std::vector<double> modal_peak_gains(const std::vector<ModalBlock>& blocks,
                                     const Eigen::MatrixXd& Cw, const Eigen::MatrixXd& Bw);

// Indices (ascending) of the blocks kept by modal reduction to `states` states: blocks with
// in_band[j] first, each group by decreasing `dominance`; a pair needs two states. When one
// state is left over and no real block remains, the least dominant kept real block gives way
// to the most dominant pair left out, so the result has exactly `states` states whenever the
// blocks allow it.
std::vector<std::size_t> select_dominant_modes(const std::vector<ModalBlock>& blocks,
                                               const std::vector<double>& dominance,
                                               const std::vector<char>& in_band,
                                               Eigen::Index states);

// A pole that synthesis must not trust, and what was done with it.
struct PoleIssue {
  std::complex<double> original;  // discrete pole as identified
  std::complex<double> replaced;  // after the constraint (== original when kept)
  std::string reason;             // "unstable |z| = 1.0123", "negative real z = -0.41"
  std::string action;             // "reflected", "removed", "kept"
};

// Applies the stability constraint and the negative-real rule of `options` to `blocks` (in
// place; removed blocks disappear and the remaining blocks are renumbered). Returns what was
// found. The kept states are those of `kept_states` (indices into the original state vector).
std::vector<PoleIssue> constrain_poles(std::vector<ModalBlock>& blocks,
                                       std::vector<Eigen::Index>& kept_states,
                                       const IdentifyOptions& options);

}  // namespace midaas::ssid
