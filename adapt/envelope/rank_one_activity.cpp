#include "adapt/envelope/rank_one_activity.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "adapt/lti/lyapunov.hpp"
#include "adapt/synthesis/model/eigenbasis.hpp"

namespace midaas::envelope {
namespace {

using cd = std::complex<double>;

// As lti::LyapunovOptions::singularity_tolerance: lambda_i + conj lambda_j ~ 0 has no solution.
constexpr double kSingularity = 1e-12;

std::optional<RankOneActivity> untrusted() {
  return std::nullopt;
}

// A complex matrix by its real and imaginary parts: products with real matrices as real products
// (Eigen's complex kernels take several times the work).
struct Split {
  Eigen::MatrixXd re, im;
  explicit Split(const Eigen::MatrixXcd& Y) : re(Y.real()), im(Y.imag()) {}
  Eigen::MatrixXcd times(const Eigen::MatrixXd& B) const {  // Y B
    Eigen::MatrixXcd out(re.rows(), B.cols());
    out.real() = re * B;
    out.imag() = im * B;
    return out;
  }
  Eigen::MatrixXcd congruence(const Eigen::MatrixXd& N) const {  // Y N Y^H, N real
    return product(re * N, im * N);
  }
  Eigen::MatrixXcd gram() const { return product(re, im); }  // Y Y^H

 private:
  // (a + j b) Y^H for the real and imaginary parts a, b of Y N.
  Eigen::MatrixXcd product(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) const {
    Eigen::MatrixXcd out(re.rows(), re.rows());
    out.real() = a * re.transpose() + b * im.transpose();
    out.imag() = b * re.transpose() - a * im.transpose();
    return out;
  }
};

}  // namespace

Result<std::optional<RankOneActivity>> RankOneActivity::create(const SurfaceActivity& activity,
                                                               const Eigen::MatrixXd& G0,
                                                               double max_condition) {
  const ActivityQuotient& q = activity.quotient();
  const Eigen::Index nf = q.filter_states, np = q.A.rows() - nf;
  auto M0 = q.feedback(G0);
  if (!M0)
    return M0.error();
  const Eigen::MatrixXd BuM = q.Bu * *M0;
  const Eigen::MatrixXd A0 = q.A - BuM * q.C;   // [[Ap0, F0], [0, Af]]
  const Eigen::MatrixXd B0 = q.Bw - BuM * q.Z;  // [[Bp0], [Bf]]
  auto basis = synthesis::compute_eigenbasis(A0.topLeftCorner(np, np));
  if (!basis)
    return make_error("surface activity", basis.error().message);
  const synthesis::Eigenbasis& eb = *basis;
  if (!(eb.condition <= max_condition))
    return untrusted();
  const Eigen::MatrixXd Af = A0.bottomRightCorner(nf, nf);
  if (nf > 0) {
    auto filter_poles = synthesis::eigenvalues_of(Af);
    if (!filter_poles || !(synthesis::spectral_abscissa(*filter_poles) < 0.0))
      return untrusted();  // the dense path names it
  }
  RankOneActivity out;
  const double scale = std::max(1.0, eb.lambda.cwiseAbs().maxCoeff());
  out.cauchy_.resize(np, np);
  for (Eigen::Index j = 0; j < np; ++j) {
    for (Eigen::Index i = 0; i < np; ++i) {
      const cd s = eb.lambda(i) + std::conj(eb.lambda(j));
      if (!(std::abs(s) > kSingularity * scale))
        return untrusted();
      out.cauchy_(i, j) = -1.0 / s;
    }
  }
  const Eigen::VectorXd& W = q.intensity;
  const Eigen::MatrixXd Bp0 = B0.topRows(np), Bf = B0.bottomRows(nf);
  Eigen::MatrixXd Pff = Eigen::MatrixXd::Zero(nf, nf);
  if (nf > 0) {
    auto P = lti::solve_continuous_lyapunov(Af, Bf * W.asDiagonal() * Bf.transpose());
    if (!P)
      return make_error("surface activity", P.error().message);
    Pff = std::move(P).value();
  }
  const Split Y(eb.Y), Xt(eb.X.transpose());
  const Eigen::MatrixXcd YR0 =
      Y.times(A0.topRightCorner(np, nf) * Pff + Bp0 * W.asDiagonal() * Bf.transpose());
  out.X0_.resize(np, nf);
  const Eigen::MatrixXcd Aft = Af.transpose().cast<cd>();
  for (Eigen::Index i = 0; i < np; ++i) {
    const Eigen::MatrixXcd shifted = Aft + eb.lambda(i) * Eigen::MatrixXcd::Identity(nf, nf);
    const Eigen::FullPivLU<Eigen::MatrixXcd> lu(shifted);
    if (!lu.isInvertible())
      return untrusted();
    out.H_.push_back(lu.inverse());
    out.X0_.row(i) = -YR0.row(i) * out.H_.back();
  }
  out.activity_ = &activity;
  out.M0_ = std::move(M0).value();
  const Eigen::Index m = G0.rows();
  out.E0_ = (Eigen::MatrixXd::Identity(m, m) + G0 * q.D).inverse();
  out.np_ = np;
  out.partner_ = eb.partner;
  out.pairs_ = synthesis::ConjugatePairs(eb.partner);
  out.YBu_ = Y.times(q.Bu.topRows(np));
  out.XtCp_ = Xt.times(q.C.leftCols(np).transpose());
  out.YF0_ = Y.times(A0.topRightCorner(np, nf));
  out.Cf_ = q.C.rightCols(nf);
  out.Rl_ = out.Cf_ * Pff + q.Z * W.asDiagonal() * Bf.transpose();
  out.hZ_ = Y.times(Bp0 * W.asDiagonal() * q.Z.transpose());
  out.ZWZt_ = q.Z * W.asDiagonal() * q.Z.transpose();
  out.P0_ = out.cauchy_.cwiseProduct(Y.congruence(Bp0 * W.asDiagonal() * Bp0.transpose()));
  out.S0_ = out.cauchy_.cwiseProduct(Y.gram());
  out.Xhe_ = Xt.times(q.actuator_rows.leftCols(np).transpose()).conjugate();
  return std::optional<RankOneActivity>{std::move(out)};
}

Result<std::vector<synthesis::SurfaceActivityFigure>> RankOneActivity::evaluate(
    const Eigen::VectorXd& K, const Eigen::RowVectorXd& L) const {
  const ActivityQuotient& q = activity_->quotient();
  const Eigen::Index np = np_, nf = q.filter_states;
  const Eigen::RowVectorXd LD = L * q.D;
  const double loop = 1.0 + (LD * E0_ * K).value();
  if (!(std::abs(loop) > kSingularity))
    return make_error("surface activity", "I + G D is singular (algebraic loop)");
  const Eigen::VectorXd k = E0_ * K / loop;
  const Eigen::RowVectorXd l = L - LD * M0_;
  const Eigen::VectorXcd b = YBu_ * k.cast<cd>();                // Y b
  const Eigen::VectorXcd ct = XtCp_ * l.transpose().cast<cd>();  // X^T cp
  const Eigen::VectorXcd c = ct.conjugate();                     // X^H cp
  const Eigen::VectorXcd h = hZ_ * l.transpose().cast<cd>();     // Y h
  const double g = (l * ZWZt_ * l.transpose()).value();
  // The plant-filter covariance X~ = Y Ppf: s' = r' + cp' Ppf from an nf x nf system.
  Eigen::MatrixXcd T = Eigen::MatrixXcd::Zero(np, np);  // Y (F Ppf' + Ppf F') Y^H
  if (nf > 0) {
    Eigen::MatrixXcd Ms = Eigen::MatrixXcd::Zero(nf, nf);
    for (Eigen::Index i = 0; i < np; ++i)
      Ms += (ct(i) * b(i)) * H_[size_t(i)];
    const Eigen::RowVectorXcd r = (l * Rl_).cast<cd>() + ct.transpose() * X0_;
    const Eigen::RowVectorXcd s = (Eigen::MatrixXcd::Identity(nf, nf) - Ms)
                                      .transpose()
                                      .partialPivLu()
                                      .solve(r.transpose())
                                      .transpose()
                                      .real()
                                      .cast<cd>();
    Eigen::MatrixXcd Xt = X0_;
    for (Eigen::Index i = 0; i < np; ++i)
      Xt.row(i) += b(i) * (s * H_[size_t(i)]);
    const Eigen::MatrixXcd Fy = YF0_ - b * (l * Cf_).cast<cd>();
    T.noalias() = Fy * Xt.adjoint();
    T += T.adjoint().eval();
  }
  T -= b * h.adjoint() + h * b.adjoint() - g * b * b.adjoint();
  const Eigen::MatrixXcd Pfix = P0_ + cauchy_.cwiseProduct(T);
  // u~ + d .* u~ + diag(b~) Cauchy diag(c~) conj(u~) = Pfix c~, where conj(u~) is u~ permuted to
  // the conjugate partners (u = Ppp cp is real); the same with S0 for the inertia test. The
  // system, its right-hand sides and S~ have the pair structure: solved in their real forms.
  const Eigen::VectorXcd d = cauchy_ * b.conjugate().cwiseProduct(c);
  Eigen::MatrixXd system;
  pairs_.to_real(
      [&](Eigen::Index i, Eigen::Index j) {
        const Eigen::Index pj = partner_[size_t(j)];
        return b(i) * cauchy_(i, pj) * c(pj) + (i == j ? 1.0 + d(i) : cd(0.0));
      },
      system);
  Eigen::MatrixXd rhs(np, 2);
  rhs.col(0) = pairs_.to_real(Pfix * c);
  rhs.col(1) = pairs_.to_real(S0_ * c);
  const Eigen::MatrixXd y = Eigen::PartialPivLU<Eigen::MatrixXd>(system).solve(rhs);
  if (!y.allFinite())
    return make_error("surface activity", "the rank-one covariance solve is singular");
  const Eigen::VectorXcd u = pairs_.from_real(y.col(0));
  const Eigen::VectorXcd v = pairs_.from_real(y.col(1));
  Eigen::MatrixXd S;
  pairs_.to_real(
      [&](Eigen::Index i, Eigen::Index j) {
        return S0_(i, j) - cauchy_(i, j) * (b(i) * std::conj(v(j)) + v(i) * std::conj(b(j)));
      },
      S);
  if (Eigen::LLT<Eigen::MatrixXd>(S).info() != Eigen::Success) {
    return make_error("surface activity",
                      "the non-rigid closed loop is not stable: the RMS is unbounded");
  }
  // e' P e = e~^H P~ e~, P~ = Pfix - Cauchy .* (b~ u~^H + u~ b~^H), e~ = X^H e: the two rank-one
  // terms are conjugates (Cauchy is Hermitian).
  const Eigen::Index rows = Xhe_.cols();
  const Eigen::MatrixXcd left =
      cauchy_.transpose() * Xhe_.conjugate().cwiseProduct(b.replicate(1, rows));
  const Eigen::MatrixXcd ue = Xhe_.cwiseProduct(u.conjugate().replicate(1, rows));
  const Eigen::VectorXd variances = (Xhe_.adjoint() * Pfix * Xhe_).diagonal().real() -
                                    2.0 * left.cwiseProduct(ue).colwise().sum().real().transpose();
  return activity_->figures(variances);
}

}  // namespace midaas::envelope
