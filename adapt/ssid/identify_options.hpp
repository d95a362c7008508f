#pragma once
// Tunables of the identification, with their documented defaults (adapt/ssid/README.md). A JSON
// file with any subset of these keys overrides the defaults (`midaas identify --config`).

#include <Eigen/Dense>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "platform/core/result.hpp"

namespace midaas::ssid {

enum class Method {
  po_moesp,  // past inputs and outputs as instruments (Verhaegen's PO-MOESP; SLICOT METH='M')
  pi_moesp,  // past inputs only: consistent for any output noise colour in open loop
};

enum class OutputWeighting {
  rms,         // outputs scaled to unit RMS only (normalize_channels)
  innovation,  // then by the inverse of each output's one-step prediction error
};

enum class StabilityConstraint {
  none,     // report unstable poles, keep them
  reflect,  // move poles outside max_pole_radius to radius min(1/|z|, max_pole_radius)
};

struct IdentifyOptions {
  Eigen::Index order = 0;  // n; 0 = from the largest singular-value gap
  // Order of the subspace step. Identified above the model order, the extra states take up
  // noise, turbulence and modes outside the band; the model is then reduced to `order` states
  // by modal dominance. 0 = over_order_factor * n, within what the data support (the shift
  // (s-1) p, the instruments' numerical rank, singular values above the rank tolerance); a
  // value <= order = identify at the order.
  Eigen::Index identification_order = 0;
  double over_order_factor = 3.0;
  // Modal reduction ranks the modes with natural frequency up to this (Hz) before all others:
  // above the excitation bandwidth a mode's input coupling is not determined by the experiment.
  // 0 = from the inputs: the frequency below which they carry band_power_fraction of their
  // power per unit log-frequency (input_band.hpp; half: a Butterworth-2 excitation's cut-off);
  // at or above Nyquist = no band.
  double reduction_band_hz = 0.0;
  double band_power_fraction = 0.5;
  Eigen::Index max_order = 40;  // gap search range when order == 0
  // s; 0 = from the data: enough rows for the identification order's shift ((s-1) p, PI-MOESP
  // also s m instruments) plus block_rows_margin, and a past horizon of at least half a period
  // of the input band (oversampled band-limited data: shorter windows leave the past nearly
  // collinear), within what the record's length allows.
  Eigen::Index block_rows = 0;
  Eigen::Index block_rows_margin = 2;
  Method method = Method::po_moesp;
  // The first `excitation_channels` input columns of the data are the known excitation added at
  // the actuator commands (independent of the noise), used only as instruments: past and future
  // excitation replace U_f as the instrument of U_f, which makes the projection consistent on
  // closed-loop data. The model's inputs are the remaining columns. 0 = open-loop MOESP.
  Eigen::Index excitation_channels = 0;
  // Scale every channel to unit RMS before the SVD and the least squares, so sensors in
  // different units weigh alike (the model is returned in the original units).
  bool normalize_channels = true;
  // Innovation: channels weigh by signal-to-noise (sensors that see a mode through noise, next
  // to ones that see the rigid body's large motion); SLICOT's figures need rms.
  OutputWeighting output_weighting = OutputWeighting::innovation;
  // Innovation weighting: a prediction error below this fraction of the channel's energy is
  // raised to it (noise-free channels would otherwise get unbounded weight).
  double innovation_floor = 1e-6;
  // Rank decisions of the projection (rank-revealing Cholesky of the input and instrument
  // Grams, QR of the inputs' coordinates): a direction whose pivot^2 is below this times the
  // largest is dropped (a singular value below sqrt of it relative: round-off in the Gram).
  // Band-limited inputs and noise-free outputs make these Grams numerically singular; what
  // remains is projected exactly.
  double rank_tolerance = 1e-12;
  // sigma_n / sigma_1 below this: the data do not support order n (an error).
  double order_tolerance = 1e-12;
  bool estimate_d = true;
  bool estimate_x0 = true;
  StabilityConstraint stability = StabilityConstraint::reflect;
  double max_pole_radius = 1.0;
  // Remove real negative poles (no continuous-time equivalent; an artefact of the fit).
  bool drop_negative_real = true;
  // The real modal basis of A must have a 2-norm condition number below this.
  double modal_condition_limit = 1e10;
  Eigen::Index chunk = 512;  // samples per BLAS-3 block in the data passes

  // Progress for long runs: stage name and fraction done in [0, 1]. Not from JSON.
  std::function<void(std::string_view stage, double fraction)> progress;
};

const char* to_string(Method m);
const char* to_string(StabilityConstraint c);
const char* to_string(OutputWeighting w);

// Applies the keys present in the JSON text (an object) on top of `base`; unknown keys and
// values of the wrong type are errors naming the key.
Result<IdentifyOptions> options_from_json(const std::string& json_text, const IdentifyOptions& base,
                                          const std::string& where);
Result<IdentifyOptions> read_options(const std::filesystem::path& file,
                                     const IdentifyOptions& base = {});

}  // namespace midaas::ssid
