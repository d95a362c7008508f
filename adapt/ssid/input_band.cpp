#include "adapt/ssid/input_band.hpp"

#include <algorithm>
#include <cmath>

namespace midaas::ssid {

namespace {

using Index = Eigen::Index;

// Power per unit log-frequency, w S(w), of the spectrum S(w) = r0 + 2 sum_k (1 - k/L) r_k
// cos(w k), integrated over [0, w] (w in rad/sample), as a fraction of its integral over
// [0, pi]. On a log-frequency axis a strong low band (power near the rigid body) weighs little
// beside a broadband component: half of a Butterworth-2 excitation's w S lies below its cut-off.
double power_below(const Eigen::VectorXd& r, double w) {
  const auto lags = static_cast<double>(r.size());
  const auto integral = [&](double x) {
    double sum = 0.5 * x * x;
    for (Eigen::Index k = 1; k < r.size(); ++k) {
      const auto kd = static_cast<double>(k);
      const double ck = (1.0 - kd / lags) * r(k) / r(0);
      sum += 2.0 * ck * (x * std::sin(x * kd) / kd + (std::cos(x * kd) - 1.0) / (kd * kd));
    }
    return sum;
  };
  return integral(w) / integral(M_PI);
}

}  // namespace

double input_band_hz(const IoData& data, Index first, Index count, double Ts, double fraction) {
  const double nyquist = 0.5 / Ts;
  const Index samples = data.samples();
  if (samples < 8 || count < 1)
    return nyquist;
  // The input channels, contiguous (m columns of the record: small beside the outputs).
  const Index dim = data.inputs() + data.outputs();
  constexpr Index kChunk = 1024;
  Eigen::MatrixXd piece(dim, kChunk);
  Eigen::MatrixXd u(samples, count);
  for (Index t = 0; t < samples; t += kChunk) {
    const Index len = std::min(kChunk, samples - t);
    gather(data, t, len, piece.leftCols(len));
    u.middleRows(t, len) = piece.block(first, 0, count, len).transpose();
  }
  // A quarter of the record in lags: ~1 Hz resolution on a 20 s record at 250 Hz, cost N L m.
  const Index lags = std::min<Index>(256, samples / 4);
  double band = 0.0;
  for (Index c = 0; c < count; ++c) {
    Eigen::VectorXd r(lags);
    for (Index k = 0; k < lags; ++k)
      r(k) = u.col(c).head(samples - k).dot(u.col(c).tail(samples - k));
    if (!(r(0) > 0.0))
      continue;
    // Bisection on the monotone cumulative power.
    double lo = 0.0, hi = M_PI;
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (lo + hi);
      (power_below(r, mid) < fraction ? lo : hi) = mid;
    }
    band = std::max(band, hi / (2.0 * M_PI * Ts));
  }
  return band > 0.0 ? band : nyquist;
}

}  // namespace midaas::ssid
