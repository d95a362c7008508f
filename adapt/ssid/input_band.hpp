#pragma once
// Where the experiment put its power: the frequency below which the inputs of a record carry a
// given fraction of their power. It sets the defaults that depend on the excitation (the
// reduction band, the block rows) and is quoted when a record does not excite the order asked.

#include <Eigen/Dense>

#include "adapt/ssid/signal_view.hpp"

namespace midaas::ssid {

// For input channels [first, first + count) of `data` sampled every Ts seconds: per channel, the
// frequency (Hz) below which `fraction` of its power per unit log-frequency (f S(f)) lies, from
// the Blackman-Tukey spectrum of the biased autocorrelation with a Bartlett lag window (never
// negative, so the cumulative power rises monotonically); the largest over the channels (the
// widest excitation). On a log-frequency axis a strong low band weighs little beside a broadband
// component (the aircraft experiment's 0.6 Hz band beside its 10.5 Hz one). Nyquist for a record
// too short to estimate (fewer than 8 samples) or a silent channel set.
double input_band_hz(const IoData& data, Eigen::Index first, Eigen::Index count, double Ts,
                     double fraction);

}  // namespace midaas::ssid
