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

// Rank-revealing Cholesky of a Gram (LAPACK dpstrf, complete pivoting): the rows it keeps, in
// pivot order, span the others to within `tolerance` (pivot^2 relative to the largest
// diagonal), and l (rank x rank, lower) factors the Gram of those rows.
struct PivotedCholesky {
  std::vector<Index> rows;  // indices into the Gram
  Eigen::MatrixXd l;
};

PivotedCholesky pivoted_cholesky(Eigen::MatrixXd g, double tolerance) {
  const int n = static_cast<int>(g.rows());
  PivotedCholesky out;
  if (n == 0)
    return out;
  const double max_diag = g.diagonal().maxCoeff();
  if (!(max_diag > 0.0))
    return out;
  std::vector<int> piv(static_cast<std::size_t>(n));
  std::vector<double> work(2 * static_cast<std::size_t>(n));
  int rank = 0, info = 0;
  const double tol = tolerance * max_diag;
  const char uplo = 'L';
  dpstrf_(&uplo, &n, g.data(), &n, piv.data(), &rank, &tol, work.data(), &info);
  if (info < 0)
    return out;
  for (int k = 0; k < rank; ++k)
    out.rows.push_back(piv[static_cast<std::size_t>(k)] - 1);
  out.l = g.topLeftCorner(rank, rank).triangularView<Eigen::Lower>();
  return out;
}

// b L^-T in place (b: rows x rank).
void solve_right_lower_transposed(const Eigen::MatrixXd& l, Eigen::MatrixXd& b) {
  const char side = 'R', uplo = 'L', tr = 'T', diag = 'N';
  const int rows = static_cast<int>(b.rows()), cols = static_cast<int>(l.rows());
  const double one = 1.0;
  if (rows > 0 && cols > 0)
    dtrsm_(&side, &uplo, &tr, &diag, &rows, &cols, &one, l.data(), &cols, b.data(), &rows);
}

std::vector<Index> subset(const std::vector<Index>& of, const std::vector<Index>& at) {
  std::vector<Index> out;
  for (const Index k : at)
    out.push_back(of[static_cast<std::size_t>(k)]);
  return out;
}

// The identification order asked for around model order n (before the data's limits).
Index over_order(Index n, const IdentifyOptions& o) {
  if (o.identification_order > 0)
    return std::max(n, o.identification_order);
  return std::max(n, static_cast<Index>(std::ceil(o.over_order_factor * static_cast<double>(n))));
}

}  // namespace

Index default_block_rows(Index inputs, Index channels, Index outputs, Index samples,
                         double band_per_sample, const IdentifyOptions& o) {
  const Index states = over_order(o.order > 0 ? o.order : o.max_order, o);
  Index s = (states + outputs - 1) / outputs + o.block_rows_margin;
  // The rules beyond the shift stop at s (m + p) = 1024: a 2048-square Gram (32 MB), about a
  // second for the subspace step on one core (the over-order then gives way to the rank).
  const Index affordable = 1024 / (channels + outputs);
  Index wanted = 0;
  if (o.method == Method::pi_moesp)
    wanted = (states + inputs - 1) / inputs + o.block_rows_margin;
  if (band_per_sample > 0.0)
    wanted = std::max(wanted, static_cast<Index>(std::ceil(0.5 / band_per_sample)));
  s = std::max(s, std::min(wanted, affordable));
  // The correlation needs N >= 2 s (m + p + 1) - 1 samples.
  const Index longest = (samples + 1) / (2 * (channels + outputs + 1));
  return std::max<Index>(2, std::min(s, longest));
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

Result<SubspaceEstimate> estimate_subspace(const HankelCorrelation& hc, const IdentifyOptions& o,
                                           double input_band_hz) {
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

  // Excitation: the numerical rank of the input Hankel rows [U_f; U_p] (with excitation
  // instruments: [R_f; R_p]); a band-limited input leaves it below 2 s m.
  std::vector<Index> uu = excitation_iv ? rf : uf;
  uu.insert(uu.end(), excitation_iv ? rp.begin() : up.begin(), excitation_iv ? rp.end() : up.end());
  const auto input_rank =
      static_cast<Index>(pivoted_cholesky(pick(g, uu, uu, w), o.rank_tolerance).rows.size());

  // Leading rows of the factorisation: [U_f; Z] (PO/PI-MOESP: U_f is its own instrument), or
  // with excitation channels Z = [R_f; R_p; U_p [; Y_p]] alone: in closed loop U_f depends on
  // the noise through the feedback, the excitation and the past do not.
  std::vector<Index> lead = excitation_iv ? rf : uf;
  if (excitation_iv)
    lead.insert(lead.end(), rp.begin(), rp.end());
  lead.insert(lead.end(), up.begin(), up.end());
  if (o.method == Method::po_moesp)
    lead.insert(lead.end(), yp.begin(), yp.end());
  const Index ny = static_cast<Index>(yf.size());

  // Rank-revealing Cholesky of their correlation = the row-pivoted LQ factor of those Hankel
  // rows: the kept rows span the rest (band-limited inputs, noise-free past outputs).
  const PivotedCholesky basis = pivoted_cholesky(pick(g, lead, lead, w), o.rank_tolerance);
  const std::vector<Index> kept = subset(lead, basis.rows);
  const auto nk = static_cast<Index>(kept.size());
  // Y_f's and U_f's coordinates on the orthonormal rows of the factor: G_yk L^-T.
  Eigen::MatrixXd lyk = pick(g, yf, kept, w);
  solve_right_lower_transposed(basis.l, lyk);
  Eigen::MatrixXd luk = pick(g, uf, kept, w);
  solve_right_lower_transposed(basis.l, luk);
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
  // Gamma. U_f's span on the factor's rows comes from a rank-revealing QR of its coordinates
  // (U_f itself among the rows for MOESP, its projection onto the instruments with excitation
  // channels); its directions below the rank tolerance carry no excitation to remove.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(luk.transpose());
  qr.setThreshold(std::sqrt(o.rank_tolerance));
  const Index uf_rank = qr.rank();
  const Eigen::MatrixXd q1 = qr.householderQ() * Eigen::MatrixXd::Identity(nk, uf_rank);
  const Eigen::MatrixXd ob = lyk - (lyk * q1) * q1.transpose();
  const Index rank_limit = nk - uf_rank;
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
    n = order_from_gap(sv, std::min({o.max_order, shift_limit, rank_limit}), o.order_tolerance);
  }
  if (n > shift_limit) {
    std::ostringstream os;
    os << "order " << n << " is larger than s = " << s
       << " block rows support (need (s-1) p = " << shift_limit << " >= n); raise --block-rows";
    return make_error("ssid", os.str());
  }
  // Refuse only what carries too little: inputs whose Hankel rows fall short of full rank must
  // still excite n directions, and the instruments must keep n after U_f is removed.
  const auto input_rows = static_cast<Index>(uu.size());
  if ((input_rank < input_rows && input_rank < n) || rank_limit < n) {
    std::ostringstream os;
    os << (excitation_iv ? "excitation" : "input")
       << " is not persistently exciting enough for order " << n << ": the " << input_rows
       << " input block-Hankel rows (2s m, s = " << s << ") have numerical rank " << input_rank
       << " and the instruments keep rank " << rank_limit
       << " after the inputs are removed (relative pivot^2 tolerance " << o.rank_tolerance
       << "); order " << n << " needs both >= " << n << ". The inputs carry "
       << 100.0 * o.band_power_fraction << " % of their power below " << input_band_hz
       << " Hz: excite a wider band, every input, or identify a lower order";
    return make_error("ssid", os.str());
  }
  if (!(sv(n - 1) > o.order_tolerance * sv(0))) {
    std::ostringstream os;
    os << "order " << n << " is larger than the data support: singular value " << n << " is "
       << sv(n - 1) << " (relative " << sv(n - 1) / sv(0) << ")";
    return make_error("ssid", os.str());
  }
  // The subspace step's order: above n by the over-order (an explicit one must fit the shift),
  // within the shift, the instruments' rank and the singular values the data resolve.
  Index states = over_order(n, o);
  if (o.identification_order > n && states > std::min(shift_limit, rank_limit)) {
    std::ostringstream os;
    os << "identification order " << states << " is larger than s = " << s
       << " block rows support (need (s-1) p = " << shift_limit << " and instrument rank "
       << rank_limit << " >= it); raise --block-rows";
    return make_error("ssid", os.str());
  }
  if (o.identification_order == 0) {
    const double floor = std::sqrt(o.rank_tolerance) * sv(0);
    Index resolved = n;
    while (resolved < sv.size() && sv(resolved) > floor)
      ++resolved;
    states = std::min({states, shift_limit, rank_limit, resolved});
  }
  est.order = n;
  est.states = states;
  est.input_rank = input_rank;
  // Gamma = U_1 (columns reversed: dsyevd returns ascending eigenvalues).
  Eigen::MatrixXd gamma(ny, states);
  for (Index k = 0; k < states; ++k)
    gamma.col(k) = oo.col(ny - 1 - k);
  est.A = gamma.topRows(shift_limit).colPivHouseholderQr().solve(gamma.bottomRows(shift_limit));
  est.input_scale = scale.segment(k_exc, m);
  est.output_scale = scale.tail(p).cwiseProduct(yweight);
  est.C = est.output_scale.cwiseInverse().asDiagonal() * gamma.topRows(p);
  return est;
}

}  // namespace midaas::ssid
