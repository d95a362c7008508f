#include "adapt/ssid/identify.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <sstream>

#include "adapt/ssid/hankel_correlation.hpp"
#include "adapt/ssid/input_band.hpp"
#include "adapt/ssid/output_equation.hpp"
#include "adapt/ssid/subspace.hpp"
#include "platform/core/blas_threads.hpp"

namespace midaas::ssid {

namespace {

using Index = Eigen::Index;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

Result<Identification> identify(const IoData& data, double Ts, const IdentifyOptions& o) {
  platform::ensure_blas_threads();
  if (auto st = validate(data, "ssid data"); !st)
    return st.error();
  if (!(Ts > 0.0) || !std::isfinite(Ts))
    return make_error("ssid", "sample time Ts must be > 0");
  const Index m = data.inputs() - o.excitation_channels;
  const Index p = data.outputs();
  if (o.excitation_channels < 0 || o.excitation_channels >= data.inputs()) {
    return make_error("ssid", "excitation_channels must leave at least one model input (got " +
                                  std::to_string(o.excitation_channels) + " of " +
                                  std::to_string(data.inputs()) + " input channels)");
  }
  if (m < 1)
    return make_error("ssid", "need at least one input channel");
  if (p < 1)
    return make_error("ssid", "need at least one output channel");
  if (o.order < 0 || (o.order == 0 && o.max_order < 1)) {
    return make_error("ssid", "order must be >= 1 (or 0 with max_order >= 1)");
  }
  // The excitation's band: of the known excitation when given (the leading channels; in closed
  // loop the model inputs also carry the feedback), else of the model inputs.
  const Index band_channels = o.excitation_channels > 0 ? o.excitation_channels : m;
  const double input_band = input_band_hz(data, 0, band_channels, Ts, o.band_power_fraction);
  const double band = o.reduction_band_hz > 0.0 ? o.reduction_band_hz : input_band;
  const Index s = o.block_rows > 0
                      ? o.block_rows
                      : default_block_rows(m, data.inputs(), p, data.samples(), band * Ts, o);
  const auto report = [&](const char* stage, Index done, Index total) {
    if (o.progress)
      o.progress(stage, total > 0 ? double(done) / double(total) : 1.0);
  };

  Identification id;
  auto t0 = Clock::now();
  auto hc = HankelCorrelation::create(data.inputs(), p, s, o.chunk);
  if (!hc)
    return hc.error();
  hc->add(data, [&](Index d, Index t) { report("correlation", d, t); });
  id.seconds_correlation = since(t0);

  t0 = Clock::now();
  // The subspace step runs at its identification order (sub->states); when that is above the
  // model order the model is reduced to sub->order states by modal dominance (below).
  auto sub = estimate_subspace(*hc, o, input_band);
  if (!sub)
    return sub.error();
  id.singular_values = sub->singular_values;
  id.svd_order = sub->states;
  id.block_rows = s;
  id.reduction_band_hz = band;
  auto modal = real_modal_form(sub->A, o.modal_condition_limit);
  if (!modal)
    return modal.error();
  id.modal_condition = modal->condition;
  for (const ModalBlock& b : modal->blocks) {
    id.unconstrained_poles.push_back(b.pole);
    if (b.size == 2)
      id.unconstrained_poles.push_back(std::conj(b.pole));
  }
  std::vector<ModalBlock> blocks = modal->blocks;
  std::vector<Index> kept(static_cast<std::size_t>(sub->states));
  std::iota(kept.begin(), kept.end(), Index{0});
  id.pole_issues = constrain_poles(blocks, kept, o);
  const Index n = static_cast<Index>(kept.size());
  if (n == 0)
    return make_error("ssid", "every identified pole was removed as non-physical");
  const Eigen::MatrixXd ct = sub->C * modal->T;
  Eigen::MatrixXd cm(p, n);
  for (Index k = 0; k < n; ++k)
    cm.col(k) = ct.col(kept[static_cast<std::size_t>(k)]);
  id.seconds_subspace = since(t0);

  t0 = Clock::now();
  const IoData model_data = without_leading_inputs(data, o.excitation_channels);
  auto fit =
      fit_output_equation(blocks, cm, model_data, sub->output_scale, o.estimate_d, o.estimate_x0,
                          o.chunk, [&](Index d, Index t) { report("least squares", d, t); });
  if (!fit)
    return fit.error();
  Index n_kept = n;
  const Index order = sub->order;
  if (n > order) {
    // Modal reduction: keep the `order` states of the most dominant modal terms (peak gain in
    // weighted units: outputs as in the subspace step, inputs per unit RMS), modes inside
    // the band first; then refit B, D, x0 for the kept ones.
    const auto dominance = modal_peak_gains(blocks, sub->output_scale.asDiagonal() * cm,
                                            fit->B * sub->input_scale.cwiseInverse().asDiagonal());
    std::vector<char> in_band(blocks.size(), 1);
    for (std::size_t j = 0; j < blocks.size(); ++j) {
      const double hz = std::abs(std::log(blocks[j].pole)) / (2.0 * M_PI * Ts);
      in_band[j] = hz <= band;
    }
    Eigen::MatrixXd cr(p, order);
    std::vector<ModalBlock> reduced;
    Index next = 0;
    for (const std::size_t j : select_dominant_modes(blocks, dominance, in_band, order)) {
      ModalBlock b = blocks[j];
      cr.middleCols(next, b.size) = cm.middleCols(b.start, b.size);
      b.start = next;
      next += b.size;
      reduced.push_back(b);
    }
    n_kept = next;
    cm = cr.leftCols(n_kept);
    blocks = reduced;
    fit =
        fit_output_equation(blocks, cm, model_data, sub->output_scale, o.estimate_d, o.estimate_x0,
                            o.chunk, [&](Index d, Index t) { report("least squares", d, t); });
    if (!fit)
      return fit.error();
  }
  id.seconds_least_squares = since(t0);
  const Index n_model = n_kept;

  id.order = n_model;
  id.model.A = block_diagonal(blocks, n_model);
  id.model.B = fit->B;
  id.model.C = cm;
  id.model.D = fit->D;
  id.model.Ts = Ts;
  id.x0 = fit->x0;
  return id;
}

}  // namespace midaas::ssid
