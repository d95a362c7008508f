#pragma once
// Output blend L (1 x p) and the complex weight alpha (ALGORITHM.md sections 2 and 3).
// Minimise ||L C - w||_2 subject to L D = 0 and L C V = 0: with Z an orthonormal basis of the left
// null space of N = [D, C V], L = z Z', z = w (Z' C)^+ (minimum norm, rank tolerant). D is the
// feed-through of every input the blend must not see: all model inputs, and the declared
// disturbances the synthesis appends. The fit is linear in w, so a mode needs two fits (Re y,
// Im y) and any alpha is a combination of them.

#include <Eigen/Dense>
#include <complex>

#include "platform/core/result.hpp"

namespace midaas::synthesis {

enum class AlphaRule { zero_at_origin, exact_dc };
// fit: least-squares fit of Re(alpha y) (section 2). modal_filter: fix the target's content
// L C x_k = alpha / 2 and minimise the other modes' residues sum_j |y_j B|^2 |L C x_j|^2 (plus a
// small ridge) -- isolates a mode whose sensor signature is weak next to its neighbours'.
// automatic: the fit, and the modal filter for a mode the fit cannot damp to the goal.
enum class BlendRule { fit, modal_filter, automatic };

// Blends for alpha = 1 and alpha = j (not normalised): the blend for any alpha is
// Re(alpha) for_one + Im(alpha) for_j.
struct BlendPair {
  Eigen::RowVectorXd for_one, for_j;
};

class OutputBlend {
 public:
  // C p x n, D p x m, V n x r (orthonormal rigid-body basis). rank_tolerance is relative to the
  // largest singular value of N (the constraints).
  // noise_rms (p, optional): each sensor's noise; the minimum-norm fits are then taken in
  // noise units, so a blend is the fit of least sensor noise (a weak channel is not amplified).
  // Empty: each sensor row is scaled by its own norm.
  // fit_tolerance (0: rank_tolerance): the relative singular value of Z' C below which a fit
  // direction is dropped -- larger for a model whose C is known only roughly (identified).
  static Result<OutputBlend> create(const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
                                    const Eigen::MatrixXd& V, double rank_tolerance,
                                    const Eigen::VectorXd& noise_rms = Eigen::VectorXd(),
                                    double fit_tolerance = 0.0);

  // Minimum-norm constrained fit (not normalised): L with L C ~ w.
  Eigen::RowVectorXd fit(const Eigen::RowVectorXd& w) const;
  // Modal filter (BlendRule::modal_filter). X: right eigenvectors (n x r, full coordinates) of the
  // non-rigid modes, k the target column, partner its conjugate's column, weight_j = |y_j B|;
  // ridge relative to the mean leakage weight. Error if the target is unobservable.
  Result<BlendPair> isolate(const Eigen::MatrixXcd& X, Eigen::Index k, Eigen::Index partner,
                            const Eigen::VectorXd& weight, double ridge) const;
  // Number of independent blends left after the constraints (p - rank N).
  Eigen::Index free_dimension() const { return Z_.cols(); }
  const Eigen::MatrixXd& C() const { return C_; }

 private:
  Eigen::MatrixXd C_;
  Eigen::VectorXd row_scale_;  // 1 / (noise or norm of each sensor row of [C, D]): unit-free
  Eigen::MatrixXd Z_;          // p x k
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod_;  // of (Z' C)' (n x k)
  double fit_tolerance_ = 0.0;
};

// alpha = -j sgn(Im p) (p / |p|) conj(y b) / |y b|: puts the zero of the ideally isolated blended
// response at s = 0 and makes the blended signal a positive modal rate (negative feedback damps).
// Invariant to y -> gamma y for any complex gamma (the blend uses Re(alpha y)).
std::complex<double> alpha_zero_at_origin(std::complex<double> pole, std::complex<double> yb);

// Exact-DC option: alpha proportional to g_i + j g_r, where g_r, g_i are the DC gains of the blends
// fitted to Re y and Im y; the overall sign follows `reference` (the zero-at-origin alpha).
std::complex<double> alpha_exact_dc(double dc_gain_re, double dc_gain_im,
                                    std::complex<double> reference);

}  // namespace midaas::synthesis
