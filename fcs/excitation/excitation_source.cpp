#include "fcs/excitation/excitation_source.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace midaas::fcs {

namespace {

std::uint64_t rotl(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

std::uint64_t next_u64(std::array<std::uint64_t, 4>& s) {
  const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
  const std::uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

// splitmix64: spreads one seed over the generator's 256-bit state.
std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

ExcitationSource::ExcitationSource(const ExcitationConfig& config, double dt_s)
    : max_rms_(config.max_rms_rad) {
  // Bilinear-transform Butterworth, cut-off prewarped; kept below Nyquist.
  const double fc = std::min(config.bandwidth_hz, 0.45 / dt_s);
  const double k = std::tan(std::numbers::pi * fc * dt_s);
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
  b0_ = k * k * norm;
  b1_ = 2.0 * b0_;
  b2_ = b0_;
  a1_ = 2.0 * (k * k - 1.0) * norm;
  a2_ = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
  // Unit-variance white noise in: the output variance is the impulse response's energy.
  double x1 = 0.0, x2 = 0.0, y1 = 0.0, y2 = 0.0, energy = 0.0;
  for (int n = 0; n < 1 << 16; ++n) {
    const double x = n == 0 ? 1.0 : 0.0;
    const double y = b0_ * x + b1_ * x1 + b2_ * x2 - a1_ * y1 - a2_ * y2;
    x2 = x1;
    x1 = x;
    y2 = y1;
    y1 = y;
    energy += y * y;
  }
  unit_scale_ = 1.0 / std::sqrt(energy);
  std::uint64_t seed = config.seed;
  for (Stream& s : streams_) {
    for (auto& word : s.state)
      word = splitmix(seed);
  }
}

void ExcitationSource::set_rms(double rms_rad) {
  const double r = std::isfinite(rms_rad) ? std::clamp(rms_rad, 0.0, max_rms_) : 0.0;
  rms_.store(r, std::memory_order_relaxed);
}

double ExcitationSource::gaussian(Stream& s) {
  if (s.has_spare) {
    s.has_spare = false;
    return s.spare;
  }
  // Two uniforms in (0, 1]: 53 random bits each.
  const double u1 = (static_cast<double>(next_u64(s.state) >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(next_u64(s.state) >> 11) * 0x1.0p-53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  s.spare = r * std::sin(2.0 * std::numbers::pi * u2);
  s.has_spare = true;
  return r * std::cos(2.0 * std::numbers::pi * u2);
}

void ExcitationSource::next(std::array<double, kInputs>& out) {
  const double level = rms_.load(std::memory_order_relaxed) * unit_scale_;
  out.fill(0.0);
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    Stream& s = streams_[i];
    const double x = gaussian(s);
    const double y = b0_ * x + b1_ * s.x1 + b2_ * s.x2 - a1_ * s.y1 - a2_ * s.y2;
    s.x2 = s.x1;
    s.x1 = x;
    s.y2 = s.y1;
    s.y1 = y;
    out[i] = level * y;
  }
}

}  // namespace midaas::fcs
