#include "adapt/synthesis/model/canonical_basis.hpp"

#include <lapacke.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "adapt/synthesis/model/eigenbasis.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;

// Below this fraction of its bound a coupling counts as zero (the mode is scaled by the other).
constexpr double kNegligible = 1e-12;
// Poles this close (relative) are one repeated pole.
constexpr double kSameEigenvalue = 1e-8;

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
  // info 1: T11 and T22 have (near) common eigenvalues and dtrsyl solved a perturbed equation;
  // the decoupling X would be meaningless, so that is an error like a failed call.
  if (info > 0)
    return make_error("canonical basis",
                      "rigid and non-rigid blocks share (near) eigenvalues (LAPACK dtrsyl info " +
                          std::to_string(info) + ")");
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
  const Eigen::Index n = sys.A.rows();
  // Diagonal balancing first (LAPACK dgebal, powers of 2, so exact): it undoes a badly scaled
  // state basis before the orthogonal Schur transformation mixes the scales (1e-3..1e3 state
  // scales otherwise leave roundoff of ~1e-8 in C T, enough to upset the blend's rank decisions).
  lti::StateSpace bal = sys;
  Eigen::VectorXd dscale = Eigen::VectorXd::Ones(n);
  lapack_int ilo = 0, ihi = 0;
  if (n > 0 && LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', static_cast<lapack_int>(n), bal.A.data(),
                              static_cast<lapack_int>(n), &ilo, &ihi, dscale.data()) != 0)
    return make_error("canonical basis", "LAPACK dgebal failed");
  bal.B = dscale.cwiseInverse().asDiagonal() * sys.B;
  bal.C = sys.C * dscale.asDiagonal();
  auto split = split_rigid_body(bal.A, rigid_max_rad_s);
  if (!split.ok())
    return split.error();
  const Eigen::Index r = split->V.cols(), nr = n - r;
  auto X12 = decoupling(split->schur, r);
  if (!X12.ok())
    return X12.error();
  // Non-rigid invariant subspace P (A P = P T22) and its left projector Q2' (Q2' P = I, Q2' V = 0).
  const Eigen::MatrixXd P = split->W + split->V * X12.value();
  auto eb = compute_eigenbasis(split->schur.bottomRightCorner(nr, nr));
  if (!eb.ok())
    return make_error("canonical basis", eb.error().message);

  // The synthesis inputs' columns of B and D: the sensor scales below see only these inputs.
  Eigen::MatrixXd Bu(n, static_cast<Eigen::Index>(inputs.size()));
  Eigen::MatrixXd Du(sys.D.rows(), static_cast<Eigen::Index>(inputs.size()));
  for (size_t j = 0; j < inputs.size(); ++j) {
    Bu.col(static_cast<Eigen::Index>(j)) = bal.B.col(inputs[j]);
    Du.col(static_cast<Eigen::Index>(j)) = sys.D.col(inputs[j]);
  }
  const Eigen::MatrixXcd yB = eb->Y * (split->W.transpose() * Bu).cast<cd>();
  const Eigen::MatrixXcd Cx = (bal.C * P).cast<cd>() * eb->X;
  // Modes (the Im >= 0 member of each pair) in increasing frequency: a fixed order of coordinates.
  // is_real(i): the i-th of them is a real pole (its own partner), one coordinate, not two.
  std::vector<Eigen::Index> modes;
  auto is_real = [&](size_t i) { return eb->partner[size_t(modes[i])] == modes[i]; };
  for (Eigen::Index j = 0; j < nr; ++j) {
    if (eb->lambda(j).imag() >= 0.0)
      modes.push_back(j);
  }
  std::stable_sort(modes.begin(), modes.end(), [&](Eigen::Index a, Eigen::Index b) {
    const double fa = std::abs(eb->lambda(a)), fb = std::abs(eb->lambda(b));
    return fa != fb ? fa < fb : eb->lambda(a).real() < eb->lambda(b).real();
  });
  // Repeated poles (identical actuators): their eigenvectors are any basis of the eigenspace, so
  // only the eigenspace's residue C X_E Y_E B is a property of the system. Groups of `modes`: each
  // mode with every later one of its kind (real or pair) whose pole is within the tolerance of it,
  // compared pole to pole (roundoff can sort another pole of the same modulus between two members
  // of a group); the members are moved next to each other, their coordinates are one block.
  std::vector<std::pair<size_t, size_t>> groups;
  std::vector<Eigen::Index> grouped;
  std::vector<bool> taken(modes.size(), false);
  for (size_t i = 0; i < modes.size(); ++i) {
    if (taken[i])
      continue;
    const cd lam = eb->lambda(modes[i]);
    const size_t first = grouped.size();
    for (size_t j = i; j < modes.size(); ++j) {
      if (!taken[j] && is_real(j) == is_real(i) &&
          std::abs(eb->lambda(modes[j]) - lam) <= kSameEigenvalue * std::max(1.0, std::abs(lam))) {
        taken[j] = true;
        grouped.push_back(modes[j]);
      }
    }
    groups.emplace_back(first, grouped.size());
  }
  modes = std::move(grouped);
  // Each sensor normalised by its modal residue norm sqrt(sum_E |C_i X_E Y_E B|^2 + |D_i|^2) over
  // the eigenspaces E (a pair counts with its conjugate): unit-free and the same in every basis.
  Eigen::VectorXd sensor(bal.C.rows());
  Eigen::VectorXd s2 = Du.rowwise().squaredNorm();
  for (const auto& [first, last] : groups) {
    Eigen::MatrixXcd residue = Eigen::MatrixXcd::Zero(bal.C.rows(), yB.cols());
    for (size_t k = first; k < last; ++k)
      residue += Cx.col(modes[k]) * yB.row(modes[k]);
    const double copies = is_real(first) ? 1.0 : 2.0;
    s2 += copies * residue.rowwise().squaredNorm();
  }
  for (Eigen::Index i = 0; i < sensor.size(); ++i)
    sensor(i) = s2(i) > 0.0 ? 1.0 / std::sqrt(s2(i)) : 0.0;
  const double B_scale = Bu.norm(), C_scale = (sensor.asDiagonal() * bal.C * P).norm();

  // Scaled eigenvector pairs (y x = 1), in the order of `modes`.
  Eigen::MatrixXcd Xs(nr, static_cast<Eigen::Index>(modes.size()));
  Eigen::MatrixXcd Ys(static_cast<Eigen::Index>(modes.size()), nr);
  for (auto [i, end] : groups) {
    // A repeated pole's canonical basis makes its input couplings orthonormal (y B rows), unique
    // up to a unitary change that X0 = I does not see.
    const bool real = is_real(i);
    const auto d = static_cast<Eigen::Index>(end - i);
    if (d > 1) {
      Eigen::MatrixXcd F(d, yB.cols()), XE(nr, d), YE(d, nr);
      for (Eigen::Index k = 0; k < d; ++k) {
        F.row(k) = yB.row(modes[i + size_t(k)]);
        XE.col(k) = eb->X.col(modes[i + size_t(k)]);
        YE.row(k) = eb->Y.row(modes[i + size_t(k)]);
      }
      // (A real repeated pole keeps real vectors.)
      Eigen::MatrixXcd U;
      Eigen::VectorXd sv;
      if (real) {
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(F.real(), Eigen::ComputeFullU);
        U = svd.matrixU().cast<cd>();
        sv = svd.singularValues();
      } else {
        const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(F, Eigen::ComputeFullU);
        U = svd.matrixU();
        sv = svd.singularValues();
      }
      if (sv.size() == d && sv(d - 1) > kNegligible * YE.norm() * B_scale) {
        Xs.middleCols(Eigen::Index(i), d) = XE * U * sv.cast<cd>().asDiagonal();
        Ys.middleRows(Eigen::Index(i), d) =
            sv.cwiseInverse().cast<cd>().asDiagonal() * U.adjoint() * YE;
        continue;
      }
    }
    for (; i < end; ++i) {  // one mode at a time (also a repeated pole the inputs do not span)
      const Eigen::Index j = modes[i];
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
      Xs.col(Eigen::Index(i)) = eb->X.col(j) * (gamma * phase);
      Ys.row(Eigen::Index(i)) = eb->Y.row(j) / (gamma * phase);
    }
  }
  Eigen::MatrixXd R(nr, nr), R_inv(nr, nr);
  Eigen::Index col = 0;
  for (size_t i = 0; i < modes.size(); ++i) {
    const Eigen::VectorXcd x = Xs.col(Eigen::Index(i));
    const Eigen::RowVectorXcd y = Ys.row(Eigen::Index(i));
    if (is_real(i)) {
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
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(r, r), M_inv = M;
  if (r > 0) {  // (Eigen's SVD does not take an empty matrix)
    const Eigen::JacobiSVD<Eigen::MatrixXd> seen(sensor.asDiagonal() * bal.C * split->V,
                                                 Eigen::ComputeFullV);
    const Eigen::VectorXd& sv = seen.singularValues();
    Eigen::Index q = 0;
    while (q < sv.size() && sv(q) > rank_tolerance * sv(0))
      ++q;
    Eigen::VectorXd stretch = Eigen::VectorXd::Ones(r);
    stretch.head(q) = sv.head(q);
    M = seen.matrixV() * stretch.cwiseInverse().asDiagonal();
    M_inv = stretch.asDiagonal() * seen.matrixV().transpose();
  }

  CanonicalModel out;
  out.modes = {eb->lambda, Cx, yB};
  out.T.resize(n, n);
  out.T << split->V * M, P * R;
  out.T_inv.resize(n, n);
  out.T_inv << M_inv * (split->V.transpose() - X12.value() * split->W.transpose()),
      R_inv * split->W.transpose();
  out.sys = sys;
  out.sys.A = out.T_inv * bal.A * out.T;
  // The coupling blocks are zero up to roundoff by construction; exact zeros make V and W below
  // exactly invariant.
  out.sys.A.topRightCorner(r, nr).setZero();
  out.sys.A.bottomLeftCorner(nr, r).setZero();
  out.sys.B = out.T_inv * bal.B;
  out.sys.C = bal.C * out.T;
  out.T = dscale.asDiagonal() * out.T;
  out.T_inv = out.T_inv * dscale.cwiseInverse().asDiagonal();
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
