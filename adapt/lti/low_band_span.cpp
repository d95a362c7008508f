#include "adapt/lti/low_band_span.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <string>

namespace midaas::lti {

namespace {

// Real and imaginary parts of the scaled response at `points` frequencies, side by side.
Result<Eigen::MatrixXd> sampled_response(const DisturbedModel& model,
                                         const Eigen::VectorXd& inv_scale,
                                         const LowBandSpanOptions& options) {
  // The disturbances as inputs like the others: the span is of the response to all of them.
  const StateSpace sys = with_disturbance_inputs(model.sys, model.disturbances);
  const Eigen::Index n = sys.states(), p = sys.outputs(), m = sys.inputs();
  const double top_hz = options.band_hz * options.overlap;
  if (sys.is_discrete() && top_hz >= 0.5 / sys.Ts) {
    return make_error("low-band span", "band " + std::to_string(options.band_hz) +
                                           " Hz, with its overlap, is past the model's Nyquist "
                                           "frequency");
  }
  Eigen::MatrixXd stacked(p, 2 * m * options.points);
  const Eigen::MatrixXcd I = Eigen::MatrixXcd::Identity(n, n);
  for (int k = 1; k <= options.points; ++k) {
    const double w = 2.0 * std::numbers::pi * top_hz * k / options.points;
    const std::complex<double> s = sys.is_discrete()
                                       ? std::exp(std::complex<double>(0.0, w * sys.Ts))
                                       : std::complex<double>(0.0, w);
    const Eigen::MatrixXcd H =
        inv_scale.asDiagonal() *
        (sys.C.cast<std::complex<double>>() * (s * I - sys.A.cast<std::complex<double>>())
                                                  .partialPivLu()
                                                  .solve(sys.B.cast<std::complex<double>>()) +
         sys.D.cast<std::complex<double>>());
    if (!H.allFinite()) {
      return make_error("low-band span", "the response is not finite at " +
                                             std::to_string(w / (2.0 * std::numbers::pi)) +
                                             " Hz (a pole on the frequency axis)");
    }
    stacked.middleCols(2 * m * (k - 1), m) = H.real();
    stacked.middleCols(2 * m * (k - 1) + m, m) = H.imag();
  }
  return stacked;
}

}  // namespace

Result<LowBandSpan> low_band_span(const std::vector<DisturbedModel>& models,
                                  const Eigen::VectorXd& scale, const LowBandSpanOptions& options) {
  if (models.empty())
    return make_error("low-band span", "no model");
  const Eigen::Index p = models.front().sys.outputs();
  if (scale.size() != p || !scale.allFinite() || (scale.array() <= 0.0).any()) {
    return make_error("low-band span", "each of the " + std::to_string(p) +
                                           " outputs needs a finite positive scale");
  }
  if (!(options.band_hz > 0.0) || options.points < 1)
    return make_error("low-band span", "the band and the number of points must be positive");
  const Eigen::VectorXd inv_scale = scale.cwiseInverse();
  std::vector<Eigen::MatrixXd> blocks;
  Eigen::Index columns = 0;
  for (const DisturbedModel& model : models) {
    if (model.sys.outputs() != p) {
      return make_error("low-band span", "the models have " + std::to_string(p) + " and " +
                                             std::to_string(model.sys.outputs()) + " outputs");
    }
    auto block = sampled_response(model, inv_scale, options);
    if (!block.ok())
      return block.error();
    columns += block.value().cols();
    blocks.push_back(std::move(block).value());
  }
  Eigen::MatrixXd stacked(p, columns);
  Eigen::Index at = 0;
  for (const Eigen::MatrixXd& b : blocks) {
    stacked.middleCols(at, b.cols()) = b;
    at += b.cols();
  }
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(stacked, Eigen::ComputeThinU);
  const Eigen::VectorXd& sv = svd.singularValues();
  Eigen::Index r = 0;
  while (r < sv.size() && sv(r) > options.relative_tolerance * sv(0))
    ++r;
  LowBandSpan span;
  span.basis = svd.matrixU().leftCols(r);
  span.outside = (1.0 - span.basis.rowwise().squaredNorm().array()).cwiseMax(0.0);
  return span;
}

}  // namespace midaas::lti
