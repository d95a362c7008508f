#pragma once
// Experiment design for identification flights: band-limited random excitation added at the
// actuator commands (ALGORITHM.md section 7). Each channel is unit white Gaussian noise through
// a Butterworth low-pass, scaled to its own RMS over the record. Per-channel RMS matters on an
// aircraft: the symmetric structural modes are reached only through the stabilator, the
// antisymmetric ones through aileron and rudder, so equal RMS per surface starves the symmetric
// band (adapt/ssid/README.md, "Experiment design"). Deterministic for a seed (own normal
// transform over std::mt19937_64). The record is known to the flight computer, which is what
// lets it serve as the instrument for closed-loop data (IdentifyOptions::excitation_channels).

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "platform/core/result.hpp"

namespace midaas::ssid {

struct ExcitationDesign {
  std::vector<double> rms;     // per channel (rad); 0 leaves a channel silent
  double bandwidth_hz = 12.0;  // -3 dB frequency of the low-pass
  int filter_order = 2;        // Butterworth order, even, 2 .. 8
  std::uint64_t seed = 1;
  // Optional second, independent component per channel through its own low-pass at
  // low_bandwidth_hz (same filter order), added to the first: more energy where the rigid
  // body responds (turbulence competes there) without raising the surface rates, which the
  // high band sets. Empty = none; otherwise one entry per channel.
  std::vector<double> low_rms;
  double low_bandwidth_hz = 1.0;
};

// JSON object {"rms": [...], "bandwidth_hz": f, "filter_order": k, "seed": s, "low_rms": [...],
// "low_bandwidth_hz": f}; missing keys keep the defaults, bad values are errors naming `where`
// and the key.
Result<ExcitationDesign> excitation_from_json(const std::string& json_text,
                                              const std::string& where);

// samples x channels; errors for a bandwidth at or above Nyquist, a bad order, negative RMS.
Result<Eigen::MatrixXd> band_limited_excitation(const ExcitationDesign& design,
                                                Eigen::Index samples, double Ts);

}  // namespace midaas::ssid
