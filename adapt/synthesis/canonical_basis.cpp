#include "adapt/synthesis/canonical_basis.hpp"

#include <lapacke.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "adapt/synthesis/eigenbasis.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;

// Below this fraction of its bound a coupling counts as zero (the mode is scaled by the other).
constexpr double kNegligible = 1e-12;

// Solves T11 X - X T22 = -T12 (quasi-triangular blocks of the ordered Schur form, disjoint
// spectra): [I X; 0 I] block-diagonalises the Schur form.
Result<Eigen::MatrixXd> decoupling(const Eigen::MatrixXd& schur, Eigen::Index r) {
  const Eigen::Index n = schur.rows(), nr = n - r;
  Eigen::MatrixXd t11 = schur.topLeftCorner(r, r);
  Eigen::MatrixXd t22 = schur.bottomRightCorner(nr, nr);
  Eigen::MatrixXd x = -schur.topRightCorner(r, nr);
  if (r == 0 || nr == 0)
    return x;
  double scale = 1.0;
  const lapack_int info = LAPACKE_dtrsyl(
      LAPACK_COL_MAJOR, 'N', 'N', -1, static_cast<lapack_int>(r), static_cast<lapack_int>(nr),
      t11.data(), static_cast<lapack_int>(r), t22.data(), static_cast<lapack_int>(nr), x.data(),
      static_cast<lapack_int>(r), &scale);
  if (info < 0 || !(scale > 0.0))
    return make_error("canonical basis",
                      "LAPACK dtrsyl failed (info " + std::to_string(info) + ")");
  x /= scale;
  if (!x.allFinite())
    return make_error("canonical basis", "rigid and non-rigid poles are not separable");
  return x;
}

}  // namespace

Result<CanonicalModel> canonical_basis(const lti::StateSpace& sys,
                                       const std::vector<Eigen::Index>& inputs,
                                       double rigid_max_rad_s, double rank_tolerance,
                                       StateBasis rule) {
  if (rule == StateBasis::model)
    return make_error("canonical basis", "rule 'model' keeps the model's coordinates");
  auto split = split_rigid_body(sys.A, rigid_max_rad_s);
  if (!split.ok())
    return split.error();
  const Eigen::Index n = sys.A.rows(), r = split->V.cols(), nr = n - r;
  auto X12 = decoupling(split->schur, r);
  if (!X12.ok())
    return X12.error();
  // Non-rigid invariant subspace P (A P = P T22) and its left projector Q2' (Q2' P = I, Q2' V = 0).
  const Eigen::MatrixXd P = split->W + split->V * X12.value();
  auto eb = compute_eigenbasis(split->schur.bottomRightCorner(nr, nr));
  if (!eb.ok())
    return make_error("canonical basis", eb.error().message);

  Eigen::MatrixXd Bu(n, static_cast<Eigen::Index>(inputs.size()));
  for (size_t j = 0; j < inputs.size(); ++j)
    Bu.col(static_cast<Eigen::Index>(j)) = sys.B.col(inputs[j]);
  const Eigen::MatrixXcd yB = eb->Y * (split->W.transpose() * Bu).cast<cd>();
  const Eigen::MatrixXcd Cx = (sys.C * P).cast<cd>() * eb->X;
  // Each sensor normalised by its modal residue norm sqrt(sum_j |C_i x_j|^2 |y_j B|^2 + |D_i|^2):
  // unit-free, and a product of x_j and y_j, so the same in every state basis.
  Eigen::VectorXd sensor(sys.C.rows());
  for (Eigen::Index i = 0; i < sys.C.rows(); ++i) {
    double s = sys.D.row(i).squaredNorm();
    for (Eigen::Index j = 0; j < nr; ++j)
      s += std::norm(Cx(i, j)) * yB.row(j).squaredNorm();
    sensor(i) = s > 0.0 ? 1.0 / std::sqrt(s) : 0.0;
  }
  const double B_scale = Bu.norm(), C_scale = (sensor.asDiagonal() * sys.C * P).norm();

  // Modes (the Im >= 0 member of each pair) in increasing frequency: a fixed order of coordinates.
  std::vector<Eigen::Index> modes;
  for (Eigen::Index j = 0; j < nr; ++j) {
    if (eb->lambda(j).imag() >= 0.0)
      modes.push_back(j);
  }
  std::stable_sort(modes.begin(), modes.end(), [&](Eigen::Index a, Eigen::Index b) {
    const double fa = std::abs(eb->lambda(a)), fb = std::abs(eb->lambda(b));
    return fa != fb ? fa < fb : eb->lambda(a).real() < eb->lambda(b).real();
  });
  Eigen::MatrixXd R(nr, nr), R_inv(nr, nr);
  Eigen::Index col = 0;
  for (const Eigen::Index j : modes) {
    const double a = yB.row(j).norm();
    const Eigen::VectorXcd cx = sensor.asDiagonal() * Cx.col(j);
    const double c = cx.norm();
    const bool has_a = a > kNegligible * eb->Y.row(j).norm() * B_scale;
    const bool has_c = c > kNegligible * eb->X.col(j).norm() * C_scale;
    // x_j -> gamma x_j, y_j -> y_j / gamma; the phase makes the largest input (else sensor)
    // coupling real and positive, so the coordinates are fixed up to ties.
    double gamma = 1.0;
    if (rule == StateBasis::modal_balanced && has_a && has_c) {
      gamma = std::sqrt(a / c);
    } else if (has_a) {
      gamma = a;
    } else if (has_c) {
      gamma = 1.0 / c;
    }
    cd phase = 1.0;
    Eigen::Index at = 0;
    if (has_a) {
      yB.row(j).cwiseAbs().maxCoeff(&at);
      phase = std::polar(1.0, std::arg(yB(j, at)));
    } else if (has_c) {
      cx.cwiseAbs().maxCoeff(&at);
      phase = std::polar(1.0, -std::arg(cx(at)));
    }
    const Eigen::VectorXcd x = eb->X.col(j) * (gamma * phase);
    const Eigen::RowVectorXcd y = eb->Y.row(j) / (gamma * phase);
    if (eb->partner[size_t(j)] == j) {
      R.col(col) = x.real();
      R_inv.row(col) = y.real();
      ++col;
    } else {
      // Real form of the pair: [x, conj x] U with U unitary, so X0 = I means the same as on the
      // complex modal coordinates.
      R.col(col) = std::numbers::sqrt2 * x.real();
      R.col(col + 1) = std::numbers::sqrt2 * x.imag();
      R_inv.row(col) = std::numbers::sqrt2 * y.real();
      R_inv.row(col + 1) = -std::numbers::sqrt2 * y.imag();
      col += 2;
    }
  }

  // Rigid block: coordinates in which the normalised sensors see it through orthonormal columns
  // (C_s V M = [U, 0]), so a sensor row's norm -- which the blend's rank decisions and minimum-norm
  // choice use -- is the same in every basis. Directions no sensor sees keep the Schur basis.
  const Eigen::JacobiSVD<Eigen::MatrixXd> seen(sensor.asDiagonal() * sys.C * split->V,
                                               Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = seen.singularValues();
  Eigen::Index q = 0;
  while (q < sv.size() && sv(q) > rank_tolerance * sv(0))
    ++q;
  Eigen::VectorXd stretch = Eigen::VectorXd::Ones(r);
  stretch.head(q) = sv.head(q);
  const Eigen::MatrixXd M = seen.matrixV() * stretch.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd M_inv = stretch.asDiagonal() * seen.matrixV().transpose();

  CanonicalModel out;
  out.T.resize(n, n);
  out.T << split->V * M, P * R;
  out.T_inv.resize(n, n);
  out.T_inv << M_inv * (split->V.transpose() - X12.value() * split->W.transpose()),
      R_inv * split->W.transpose();
  out.sys = sys;
  out.sys.A = out.T_inv * sys.A * out.T;
  // The coupling blocks are zero up to roundoff by construction; exact zeros make V and W below
  // exactly invariant.
  out.sys.A.topRightCorner(r, nr).setZero();
  out.sys.A.bottomLeftCorner(nr, r).setZero();
  out.sys.B = out.T_inv * sys.B;
  out.sys.C = sys.C * out.T;
  out.split.V = Eigen::MatrixXd::Identity(n, r);
  out.split.W = Eigen::MatrixXd::Identity(n, n).rightCols(nr);
  out.split.rigid_poles = split->rigid_poles;
  out.split.nonrigid_poles = split->nonrigid_poles;
  out.split.schur = out.sys.A;
  if (!out.sys.A.allFinite() || !out.sys.B.allFinite() || !out.sys.C.allFinite())
    return make_error("canonical basis", "non-finite canonical model (near-defective modes)");
  return out;
}

}  // namespace midaas::synthesis
