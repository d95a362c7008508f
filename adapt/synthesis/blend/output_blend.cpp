#include "adapt/synthesis/blend/output_blend.hpp"

#include <cmath>

namespace midaas::synthesis {

Result<OutputBlend> OutputBlend::create(const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
                                        const Eigen::MatrixXd& V, double rank_tolerance,
                                        const Eigen::VectorXd& noise_rms, double fit_tolerance) {
  if (D.rows() != C.rows() || V.rows() != C.cols()) {
    return make_error("output blend", "C, D and V have inconsistent shapes");
  }
  if (noise_rms.size() != 0 && (noise_rms.size() != C.rows() || !(noise_rms.array() > 0.0).all())) {
    return make_error("output blend", "sensor noise must give every sensor a positive RMS");
  }
  OutputBlend out;
  out.C_ = C;
  const Eigen::Index p = C.rows();
  // Normalise each sensor row of [C, D]: the rank decisions below then do not depend on units.
  out.row_scale_.resize(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    const double r = noise_rms.size() != 0
                         ? noise_rms(i)
                         : std::sqrt(C.row(i).squaredNorm() + D.row(i).squaredNorm());
    out.row_scale_(i) = r > 0.0 ? 1.0 / r : 0.0;
  }
  const Eigen::MatrixXd Cs = out.row_scale_.asDiagonal() * C;
  const Eigen::MatrixXd Ds = out.row_scale_.asDiagonal() * D;
  Eigen::MatrixXd N(p, D.cols() + V.cols());
  N << Ds, Cs * V;
  if (N.cols() == 0) {
    out.Z_ = Eigen::MatrixXd::Identity(p, p);
  } else {
    // Left null space of N from its SVD: columns of U beyond the numerical rank.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(N, Eigen::ComputeFullU);
    const Eigen::VectorXd& s = svd.singularValues();
    const double smax = s.size() > 0 ? s(0) : 0.0;
    Eigen::Index rank = 0;
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      if (s(i) > rank_tolerance * smax && s(i) > 0.0)
        ++rank;
    }
    out.Z_ = svd.matrixU().rightCols(p - rank);
  }
  if (out.Z_.cols() == 0) {
    return make_error(
        "output blend",
        "no sensor combination satisfies L D = 0 and L C V = 0 (constraints use all " +
            std::to_string(p) + " outputs; D holds every input's feed-through, declared " +
            "disturbances included)");
  }
  const Eigen::MatrixXd M = (out.Z_.transpose() * Cs).transpose();  // n x k
  out.fit_tolerance_ = fit_tolerance > 0.0 ? fit_tolerance : rank_tolerance;
  out.cod_.setThreshold(out.fit_tolerance_);
  out.cod_.compute(M);
  return out;
}

Result<BlendPair> OutputBlend::isolate(const Eigen::MatrixXcd& X, Eigen::Index k,
                                       Eigen::Index partner, const Eigen::VectorXd& weight,
                                       double ridge) const {
  // Admissible L C = z Z' Cs: an orthonormal basis of that row space, from Z' Cs = V S U' (the
  // SVD of M = (Z' Cs)'); the minimum-norm z for L C = t U' is z = t S^-1 V'. Only this rule
  // needs it, so the fit does not pay for it.
  const Eigen::MatrixXd Cs = row_scale_.asDiagonal() * C_;
  const Eigen::MatrixXd M = (Z_.transpose() * Cs).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::Index r = 0;
  while (r < s.size() && s(r) > fit_tolerance_ * s(0))
    ++r;
  const Eigen::MatrixXd range = svd.matrixU().leftCols(r).transpose();  // r x n
  const Eigen::MatrixXd to_blend =
      svd.matrixV().leftCols(r) * s.head(r).cwiseInverse().asDiagonal();
  const Eigen::MatrixXcd H = range.cast<std::complex<double>>() * X;  // c x_j = t H_j
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(r, r);
  double total = 0.0;
  for (Eigen::Index j = 0; j < H.cols(); ++j) {
    if (j == k || j == partner)
      continue;
    const double w2 = weight(j) * weight(j);
    gram += w2 * (H.col(j).real() * H.col(j).real().transpose() +
                  H.col(j).imag() * H.col(j).imag().transpose());
    total += w2 * H.col(j).squaredNorm();
  }
  // The ridge keeps t bounded where no mode leaks (and sets the scale of "negligible" leakage).
  gram.diagonal().array() += ridge * std::max(total / double(std::max<Eigen::Index>(r, 1)), 1e-300);
  Eigen::MatrixXd E(r, 2);
  E.col(0) = H.col(k).real();
  E.col(1) = H.col(k).imag();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(gram);
  const Eigen::MatrixXd GiE = ldlt.solve(E);  // r x 2
  const Eigen::Matrix2d S = E.transpose() * GiE;
  const Eigen::FullPivLU<Eigen::Matrix2d> lu(S);
  if (r == 0 || !lu.isInvertible() || !(std::abs(S.determinant()) > 0.0))
    return make_error("output blend", "target mode is unobservable in the admissible blends");
  // min t G t' subject to t E = rhs: t = rhs S^-1 (G^-1 E)'; alpha = a + j b puts
  // c x_k = alpha / 2.
  auto blend_of = [&](double a, double b) {
    const Eigen::RowVector2d rhs(0.5 * a, 0.5 * b);
    const Eigen::RowVectorXd t = (rhs * lu.inverse()) * GiE.transpose();
    const Eigen::VectorXd z = to_blend * t.transpose();
    return Eigen::RowVectorXd((Z_ * z).cwiseProduct(row_scale_).transpose());
  };
  return BlendPair{blend_of(1.0, 0.0), blend_of(0.0, 1.0)};
}

Eigen::RowVectorXd OutputBlend::fit(const Eigen::RowVectorXd& w) const {
  const Eigen::VectorXd z = cod_.solve(w.transpose());
  return (Z_ * z).cwiseProduct(row_scale_).transpose();
}

std::complex<double> alpha_zero_at_origin(std::complex<double> pole, std::complex<double> yb) {
  const std::complex<double> j{0.0, 1.0};
  const double sgn = pole.imag() >= 0.0 ? 1.0 : -1.0;
  return -j * sgn * (pole / std::abs(pole)) * std::conj(yb) / std::abs(yb);
}

std::complex<double> alpha_exact_dc(double dc_gain_re, double dc_gain_im,
                                    std::complex<double> reference) {
  std::complex<double> a{dc_gain_im, dc_gain_re};
  const double mag = std::abs(a);
  if (mag == 0.0)
    return reference;
  a /= mag;
  // alpha and -alpha give the same zero; keep the one closest to the zero-at-origin weight so the
  // blended signal keeps the sign that negative feedback damps.
  if ((a * std::conj(reference)).real() < 0.0)
    a = -a;
  return a;
}

}  // namespace midaas::synthesis
