#include "adapt/synthesis/model/frequency_response.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "adapt/synthesis/model/closed_loop.hpp"
#include "adapt/synthesis/model/eigenbasis.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

Result<FrequencyResponse> FrequencyResponse::create(const lti::StateSpace& sys) {
  FrequencyResponse fr;
  fr.sys_ = sys;
  auto eb = compute_eigenbasis(sys.A);
  // The modal form is O(n) per frequency; a poorly conditioned basis falls back to solves.
  if (eb.ok() && eb->condition < 1e8) {
    fr.modal_ = true;
    fr.lambda_ = eb->lambda;
    fr.CX_ = sys.C.cast<cd>() * eb->X;
    fr.YB_ = eb->Y * sys.B.cast<cd>();
  }
  return fr;
}

Eigen::VectorXcd FrequencyResponse::column(Eigen::Index input, double w) const {
  const cd s{0.0, w};
  if (modal_) {
    Eigen::VectorXcd r(lambda_.size());
    for (Eigen::Index i = 0; i < r.size(); ++i)
      r(i) = YB_(i, input) / (s - lambda_(i));
    return CX_ * r + sys_.D.col(input).cast<cd>();
  }
  const Eigen::Index n = sys_.A.rows();
  const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - sys_.A.cast<cd>();
  const Eigen::VectorXcd x = M.partialPivLu().solve(sys_.B.col(input).cast<cd>());
  return sys_.C.cast<cd>() * x + sys_.D.col(input).cast<cd>();
}

cd FrequencyResponse::entry(Eigen::Index output, Eigen::Index input, double w) const {
  const cd s{0.0, w};
  if (modal_) {
    cd acc = sys_.D(output, input);
    for (Eigen::Index i = 0; i < lambda_.size(); ++i) {
      acc += CX_(output, i) * YB_(i, input) / (s - lambda_(i));
    }
    return acc;
  }
  return column(input, w)(output);
}

std::vector<cd> FrequencyResponse::row_response(const Eigen::RowVectorXd& r, Eigen::Index input,
                                                const std::vector<double>& w) const {
  std::vector<cd> out(w.size());
  const Eigen::RowVectorXcd rc = r.cast<cd>();
  if (!modal_) {
    for (size_t i = 0; i < w.size(); ++i)
      out[i] = (rc * column(input, w[i])).value();
    return out;
  }
  const Eigen::RowVectorXcd rCX = rc * CX_;
  const cd rD = (rc * sys_.D.col(input).cast<cd>()).value();
  for (size_t k = 0; k < w.size(); ++k) {
    const cd s{0.0, w[k]};
    cd acc = rD;
    for (Eigen::Index i = 0; i < lambda_.size(); ++i)
      acc += rCX(i) * YB_(i, input) / (s - lambda_(i));
    out[k] = acc;
  }
  return out;
}

std::vector<double> log_grid(double w_min, double w_max, int points) {
  std::vector<double> w(static_cast<size_t>(std::max(points, 2)));
  const double a = std::log(w_min), b = std::log(w_max);
  for (size_t i = 0; i < w.size(); ++i) {
    w[i] = std::exp(a + (b - a) * static_cast<double>(i) / static_cast<double>(w.size() - 1));
  }
  return w;
}

LoopMargins loop_margins(const std::vector<double>& w, const std::vector<cd>& L) {
  LoopMargins m;
  m.gain_margin_db = kInf;
  m.phase_margin_deg = kInf;
  for (size_t i = 0; i < L.size(); ++i)
    m.peak_gain = std::max(m.peak_gain, std::abs(L[i]));
  for (size_t i = 1; i < L.size(); ++i) {
    const cd a = L[i - 1], b = L[i];
    // Phase crossover: L crosses the negative real axis (Im changes sign with Re < 0).
    if ((a.imag() <= 0.0) != (b.imag() <= 0.0)) {
      const double t = a.imag() / (a.imag() - b.imag());
      const cd x = a + t * (b - a);
      if (x.real() < 0.0) {
        const double gm = -20.0 * std::log10(std::abs(x.real()));
        if (std::abs(gm) < std::abs(m.gain_margin_db)) {
          m.gain_margin_db = gm;
          m.gain_crossover_phase_w = w[i - 1] + t * (w[i] - w[i - 1]);
        }
      }
    }
    // Gain crossover: |L| crosses 1.
    const double ma = std::abs(a) - 1.0, mb = std::abs(b) - 1.0;
    if ((ma < 0.0) != (mb < 0.0)) {
      const double t = ma / (ma - mb);
      const cd x = a + t * (b - a);
      // Angle between L(jw_c) and the critical point -1 (a lead of +44 deg is 136 deg away).
      const double pm = 180.0 - std::abs(std::arg(x)) * 180.0 / std::numbers::pi;
      if (std::abs(pm) < std::abs(m.phase_margin_deg)) {
        m.phase_margin_deg = pm;
        m.phase_margin_w = w[i - 1] + t * (w[i] - w[i - 1]);
      }
    }
  }
  return m;
}

Result<LoopMargins> input_loop_margins(const lti::StateSpace& sys, const Eigen::MatrixXd& G,
                                       Eigen::Index k, const std::vector<double>& w,
                                       std::vector<cd>* response) {
  if (k < 0 || k >= sys.B.cols())
    return make_error("loop margins", "input index out of range");
  Eigen::MatrixXd others = G;
  others.row(k).setZero();
  auto cl = close_loop(sys, others);
  if (!cl.ok())
    return cl.error();
  auto fr = FrequencyResponse::create(cl.value());
  if (!fr.ok())
    return fr.error();
  const std::vector<cd> L = fr->row_response(G.row(k), k, w);
  if (response)
    *response = L;
  return loop_margins(w, L);
}

}  // namespace midaas::synthesis
