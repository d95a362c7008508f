#include "adapt/ssid/subspace.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "adapt/ssid/blas.hpp"

namespace midaas::ssid {

namespace {

using Index = Eigen::Index;

Eigen::MatrixXd pick(const Eigen::MatrixXd& g, const std::vector<Index>& rows,
                     const std::vector<Index>& cols, const Eigen::VectorXd& w) {
  Eigen::MatrixXd out(static_cast<Index>(rows.size()), static_cast<Index>(cols.size()));
  for (Index j = 0; j < out.cols(); ++j) {
    const Index c = cols[static_cast<std::size_t>(j)];
    for (Index i = 0; i < out.rows(); ++i) {
      const Index r = rows[static_cast<std::size_t>(i)];
      out(i, j) = w(r) * w(c) * g(r, c);
    }
  }
  return out;
}

// Lower Cholesky factor in place; false when not positive definite.
bool cholesky_lower(Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  int info = 0;
  const char uplo = 'L';
  if (n > 0)
    dpotrf_(&uplo, &n, a.data(), &n, &info);
  a.triangularView<Eigen::StrictlyUpper>().setZero();
  return info == 0;
}

}  // namespace

Index default_block_rows(Index order, Index outputs, const IdentifyOptions& options) {
  const Index n = order > 0 ? order : options.max_order;
  return std::max<Index>(2, (n + outputs - 1) / outputs + options.block_rows_margin);
}

Index order_from_gap(const Eigen::VectorXd& sv, Index max_order, double tolerance) {
  const Index limit = std::min<Index>(max_order, sv.size() - 1);
  Index best = 1;
  double best_gap = -1.0;
  for (Index k = 1; k <= limit; ++k) {
    if (sv(k - 1) <= tolerance * sv(0))
      break;
    const double next = std::max(sv(k), tolerance * sv(0));
    const double gap = std::log(sv(k - 1) / next);
    if (gap > best_gap) {
      best_gap = gap;
      best = k;
    }
  }
  return best;
}

Result<SubspaceEstimate> estimate_subspace(const HankelCorrelation& hc, const IdentifyOptions& o) {
  const Index mi = hc.inputs();  // excitation channels first, then the model inputs
  const Index k_exc = o.excitation_channels;
  const Index m = mi - k_exc;
  const Index p = hc.outputs();
  const Index s = hc.block_rows();
  const Index dim = mi + p;
  const Index samples = hc.samples();
  const Index columns = samples - 2 * s + 1;
  if (k_exc < 0 || m < 1)
    return make_error("ssid", "need at least one model input besides the excitation channels");
  // The Gram of the stacked Hankel matrix is singular with fewer columns than rows.
  if (columns < 2 * s * dim) {
    std::ostringstream os;
    os << "too few samples: " << samples << " samples for s = " << s
       << " block rows with m = " << mi << ", p = " << p
       << " (need N >= 2 s (m + p + 1) - 1 = " << 2 * s * (dim + 1) - 1 << ")";
    return make_error("ssid", os.str());
  }
  auto gram = hc.gram();
  if (!gram)
    return gram.error();
  const Eigen::MatrixXd& g = *gram;

  // Channel scaling (RMS over the record), repeated for every block row.
  const Eigen::VectorXd energy = hc.channel_energy();
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(dim);
  for (Index c = 0; c < dim; ++c) {
    const double rms = std::sqrt(energy(c) / static_cast<double>(samples));
    if (!(rms > 0.0)) {
      std::ostringstream os;
      if (c < mi) {
        os << "input " << c << " is identically zero (no excitation)";
      } else {
        os << "output " << c - mi << " is identically zero";
      }
      return make_error("ssid", os.str());
    }
    if (o.normalize_channels)
      scale(c) = 1.0 / rms;
  }
  Eigen::VectorXd w(2 * s * dim);
  for (Index t = 0; t < 2 * s; ++t)
    w.segment(t * dim, dim) = scale;

  // Row sets of the Hankel matrix: U_f, instruments (U_p [, Y_p]), Y_f; R_p, R_f: excitation.
  std::vector<Index> uf, up, yp, yf, rp, rf;
  for (Index t = 0; t < s; ++t) {
    for (Index c = 0; c < k_exc; ++c) {
      rp.push_back(t * dim + c);
      rf.push_back((s + t) * dim + c);
    }
    for (Index c = k_exc; c < mi; ++c) {
      up.push_back(t * dim + c);
      uf.push_back((s + t) * dim + c);
    }
    for (Index c = 0; c < p; ++c) {
      yp.push_back(t * dim + mi + c);
      yf.push_back((s + t) * dim + mi + c);
    }
  }
  const bool excitation_iv = k_exc > 0;

  // Persistent excitation: the input Hankel Gram [U_f; U_p] (with excitation instruments:
  // [R_f; R_p]) must be well conditioned.
  {
    std::vector<Index> uu = excitation_iv ? rf : uf;
    uu.insert(uu.end(), excitation_iv ? rp.begin() : up.begin(),
              excitation_iv ? rp.end() : up.end());
    Eigen::MatrixXd guu = pick(g, uu, uu, w);
    const double mean_diag = guu.diagonal().mean();
    Eigen::MatrixXd l = guu;
    const bool pd = cholesky_lower(l);
    const double min_pivot = pd ? l.diagonal().cwiseAbs2().minCoeff() : 0.0;
    if (!pd || min_pivot < o.excitation_tolerance * mean_diag) {
      std::ostringstream os;
      os << (excitation_iv ? "excitation" : "input")
         << " is not persistently exciting of order 2s = " << 2 * s
         << " (the input block-Hankel matrix is rank deficient: relative Cholesky pivot "
         << min_pivot / mean_diag << " < " << o.excitation_tolerance
         << "); excite every input with a broadband signal";
      return make_error("ssid", os.str());
    }
  }

  // Leading rows of the factorisation: [U_f; Z] (PO/PI-MOESP: U_f is its own instrument), or
  // with excitation channels Z = [R_f; R_p; U_p [; Y_p]] alone: in closed loop U_f depends on
  // the noise through the feedback, the excitation and the past do not.
  std::vector<Index> lead = excitation_iv ? rf : uf;
  if (excitation_iv)
    lead.insert(lead.end(), rp.begin(), rp.end());
  lead.insert(lead.end(), up.begin(), up.end());
  if (o.method == Method::po_moesp)
    lead.insert(lead.end(), yp.begin(), yp.end());
  const Index nf = static_cast<Index>(uf.size());
  const Index nk = static_cast<Index>(lead.size());
  const Index ny = static_cast<Index>(yf.size());

  // Cholesky of the correlation of [U_f; Z] = the LQ factor of those Hankel rows.
  const Eigen::MatrixXd gkk = pick(g, lead, lead, w);
  const double ridge0 = o.regularization * gkk.diagonal().mean();
  Eigen::MatrixXd l;
  bool factored = false;
  for (double ridge = ridge0; ridge <= 1e4 * std::max(ridge0, 1e-300) && !factored; ridge *= 100) {
    l = gkk;
    l.diagonal().array() += ridge;
    factored = cholesky_lower(l);
    if (ridge0 == 0.0)
      break;
  }
  if (!factored) {
    return make_error("ssid",
                      "the instrument correlation matrix is not positive definite even "
                      "with regularisation (degenerate data)");
  }
  // L_yk = G_yk L^-T: Y_f's coordinates on the orthonormal rows of the LQ factor.
  Eigen::MatrixXd lyk = pick(g, yf, lead, w);
  {
    const char side = 'R', uplo = 'L', tr = 'T', diag = 'N';
    const int rows = static_cast<int>(ny), cols = static_cast<int>(nk);
    const double one = 1.0;
    dtrsm_(&side, &uplo, &tr, &diag, &rows, &cols, &one, l.data(), &cols, lyk.data(), &rows);
  }
  // Output weighting: every output row of the first future block is scaled by the inverse of
  // its one-step prediction error (the residual of y(k) given the leading rows, the Schur
  // complement of the factored Gram), so channels weigh by signal-to-noise, not by energy.
  Eigen::VectorXd yweight = Eigen::VectorXd::Ones(p);
  if (o.output_weighting == OutputWeighting::innovation) {
    for (Index c = 0; c < p; ++c) {
      const Index r = yf[static_cast<std::size_t>(c)];
      const double total = w(r) * w(r) * g(r, r);
      const double resid = std::max(total - lyk.row(c).squaredNorm(), o.innovation_floor * total);
      yweight(c) = std::sqrt(total / resid);
    }
    for (Index t = 0; t < s; ++t)
      lyk.middleRows(t * p, p) = yweight.asDiagonal() * lyk.middleRows(t * p, p);
  }
  // The part of Y_f along the instruments after U_f is removed; its left singular vectors span
  // Gamma. MOESP: the coordinates beyond U_f's. Excitation instruments: Y_f's coordinates on Z
  // minus their part along U_f's projection onto Z.
  Eigen::MatrixXd ob;
  Index rank_limit = nk - nf;
  if (excitation_iv) {
    Eigen::MatrixXd luk = pick(g, uf, lead, w);
    const char side = 'R', uplo = 'L', tr = 'T', diag = 'N';
    const int rows = static_cast<int>(nf), cols = static_cast<int>(nk);
    const double one = 1.0;
    dtrsm_(&side, &uplo, &tr, &diag, &rows, &cols, &one, l.data(), &cols, luk.data(), &rows);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(luk.transpose());
    const Eigen::MatrixXd q1 = qr.householderQ() * Eigen::MatrixXd::Identity(nk, nf);
    ob = lyk - (lyk * q1) * q1.transpose();
  } else {
    ob = lyk.rightCols(nk - nf);
  }
  Eigen::MatrixXd oo = Eigen::MatrixXd::Zero(ny, ny);
  detail::syrk_lower('N', static_cast<int>(ny), static_cast<int>(ob.cols()), 1.0, ob.data(),
                     static_cast<int>(ny), 0.0, oo.data(), static_cast<int>(ny));
  detail::symmetrize_from_lower(oo);
  Eigen::VectorXd eval(ny);
  {
    const char jobz = 'V', uplo = 'L';
    const int n = static_cast<int>(ny);
    int info = 0, lwork = -1, liwork = -1, iwq = 0;
    double wq = 0;
    dsyevd_(&jobz, &uplo, &n, oo.data(), &n, eval.data(), &wq, &lwork, &iwq, &liwork, &info);
    lwork = static_cast<int>(wq);
    liwork = iwq;
    std::vector<double> work(static_cast<std::size_t>(lwork));
    std::vector<int> iwork(static_cast<std::size_t>(liwork));
    dsyevd_(&jobz, &uplo, &n, oo.data(), &n, eval.data(), work.data(), &lwork, iwork.data(),
            &liwork, &info);
    if (info != 0)
      return make_error("ssid", "the SVD of the projected outputs did not converge");
  }
  SubspaceEstimate est;
  est.block_rows = s;
  est.singular_values.resize(ny);
  for (Index k = 0; k < ny; ++k)
    est.singular_values(k) = std::sqrt(std::max(0.0, eval(ny - 1 - k)));
  const Eigen::VectorXd& sv = est.singular_values;

  const Index shift_limit = (s - 1) * p;
  Index n = o.order;
  if (n == 0) {
    n = order_from_gap(sv, std::min(o.max_order, shift_limit), o.order_tolerance);
  }
  if (n > shift_limit || n > rank_limit) {
    std::ostringstream os;
    os << "order " << n << " is larger than s = " << s
       << " block rows support (need (s-1) p = " << shift_limit << " >= n and instrument rows "
       << rank_limit << " >= n); raise --block-rows";
    return make_error("ssid", os.str());
  }
  if (!(sv(n - 1) > o.order_tolerance * sv(0))) {
    std::ostringstream os;
    os << "order " << n << " is larger than the data support: singular value " << n << " is "
       << sv(n - 1) << " (relative " << sv(n - 1) / sv(0) << ")";
    return make_error("ssid", os.str());
  }
  est.order = n;
  // Gamma = U_1 (columns reversed: dsyevd returns ascending eigenvalues).
  Eigen::MatrixXd gamma(ny, n);
  for (Index k = 0; k < n; ++k)
    gamma.col(k) = oo.col(ny - 1 - k);
  est.A = gamma.topRows(shift_limit).colPivHouseholderQr().solve(gamma.bottomRows(shift_limit));
  est.input_scale = scale.segment(k_exc, m);
  est.output_scale = scale.tail(p).cwiseProduct(yweight);
  est.C = est.output_scale.cwiseInverse().asDiagonal() * gamma.topRows(p);
  return est;
}

}  // namespace midaas::ssid
