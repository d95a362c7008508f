#pragma once
// Analytic redundancy between sensor channels: a bias on one channel (a drifted or mis-calibrated
// unit that still looks valid) is caught because it breaks the agreement the airframe imposes
// on all of them. Below the structural band the sensors' response to every surface and gust
// input spans only a few directions (the basis, designed on nominal models outside the loop:
// fcs/app/sensor_consistency_setup.hpp); that span does not depend on the feedback laws, since
// every law acts through the same inputs. Each step the noise-scaled sensors are low-passed
// (second-order Butterworth at sensor_consistency_hz) and projected off the basis: what is left,
// the parity residual e, is noise and model error on a healthy aircraft. For a bias b on channel
// j alone, e = b (I - P P') e_j, so the channel with the largest |e_j| / sqrt(q_j)
// (q_j = 1 - |P_j|^2, the share of channel j outside the span) is the likeliest one; it is
// flagged kInconsistent when some statistic, in units of the channel's noise, has stayed above
// sensor_consistency_sigma for sensor_consistency_s, together with any channel it cannot be told
// from (a statistic within kTie of the largest).
//
// A single fault at a time, and reported only: the channel stays in the control
// laws, because a model-based test can take a model error for a bias and dropping a healthy
// channel would cost more than the bias it guards against. The adaptation thread does not
// design on a flagged channel. A channel inside the span (q_j near 0) has no redundancy here;
// the basis lists those as not covered. Fixed size, no allocation.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "fcs/config/dimensions.hpp"
#include "fcs/config/fcs_config.hpp"
#include "fcs/health/channel_flags.hpp"
#include "fcs/health/sensor_validator.hpp"

namespace midaas::fcs {

struct SensorConsistencyBasis {
  std::size_t sensors = 0;
  std::size_t rank = 0;                              // 0: no check
  std::array<double, kMaxSensors> inv_noise{};       // 1 / the channel's noise RMS
  std::array<double, kMaxSensors> inv_parity_rms{};  // 1 / sqrt(q_j); 0 for a channel not covered
  // Orthonormal columns of the low-band span, column-major, rank columns of `sensors` rows.
  std::array<double, kMaxSensors * kMaxConsistencyRank> basis{};
};

class SensorConsistencyMonitor {
 public:
  void configure(const HealthConfig& config, double period_s) {
    limit_sigma_ = config.sensor_consistency_sigma;
    persist_steps_ = static_cast<std::uint32_t>(std::ceil(config.sensor_consistency_s / period_s));
    settle_steps_ =
        static_cast<std::uint32_t>(std::ceil(1.0 / (config.sensor_consistency_hz * period_s)));
    // Bilinear transform with the cut-off pre-warped (sensor_consistency_hz is below Nyquist:
    // checked where the config is read).
    const double k = std::tan(std::numbers::pi * config.sensor_consistency_hz * period_s);
    const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
    b0_ = k * k * norm;
    a1_ = 2.0 * (k * k - 1.0) * norm;
    a2_ = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
  }
  void use(const SensorConsistencyBasis& basis) {
    basis_ = basis;
    reset();
  }
  void reset() {
    implied_.fill(0.0);
    clean_steps_.fill(0);
    excluded_.fill(false);
    pause_steps_ = 0;
    s1_.fill(0.0);
    s2_.fill(0.0);
    run_ = 0;
  }

  void apply(ValidatedSensors& out) {
    const std::size_t p = basis_.sensors;
    const std::size_t r = basis_.rank;
    if (r == 0)
      return;
    // Low-pass (transposed direct form II). A channel another check flagged, or back from one
    // for less than the low-pass's settling time (1 / sensor_consistency_hz), is not judged and
    // takes the value the others imply (last step's reconstruction): neither its dropout nor its
    // filter catching up reads as a bias, on it or, through the projection, on the others.
    bool excluded_changed = false;
    for (std::size_t i = 0; i < p; ++i) {
      const bool excluded = out.flags[i] != 0;
      excluded_changed = excluded_changed || excluded != excluded_[i];
      excluded_[i] = excluded;
      if (!excluded) {
        const double x = out.y[i] * basis_.inv_noise[i];
        const double z = b0_ * x + s1_[i];
        s1_[i] = 2.0 * b0_ * x - a1_ * z + s2_[i];
        s2_[i] = b0_ * x - a2_ * z;
        lp_[i] = z;
        clean_steps_[i] = clean_steps_[i] < settle_steps_ ? clean_steps_[i] + 1 : settle_steps_;
      } else {
        clean_steps_[i] = 0;
      }
      low_[i] = clean_steps_[i] >= settle_steps_ ? lp_[i] : implied_[i];
    }
    for (std::size_t c = 0; c < r; ++c) {
      const double* col = &basis_.basis[c * p];
      double dot = 0.0;
      for (std::size_t i = 0; i < p; ++i)
        dot += col[i] * low_[i];
      coeff_[c] = dot;
    }
    double worst_stat = 0.0;
    for (std::size_t i = 0; i < p; ++i) {
      double implied = 0.0;
      for (std::size_t c = 0; c < r; ++c)
        implied += basis_.basis[c * p + i] * coeff_[c];
      implied_[i] = implied;
      const bool judged = clean_steps_[i] >= settle_steps_;
      stat_[i] = judged ? std::fabs(low_[i] - implied) * basis_.inv_parity_rms[i] : 0.0;
      worst_stat = stat_[i] > worst_stat ? stat_[i] : worst_stat;
    }
    // A channel leaving or rejoining takes its share of the others' reconstruction with it: no
    // judgement until that has settled.
    pause_steps_ = excluded_changed ? settle_steps_ : (pause_steps_ > 0 ? pause_steps_ - 1 : 0);
    run_ = worst_stat > limit_sigma_ && pause_steps_ == 0 ? run_ + 1 : 0;
    if (run_ < persist_steps_)
      return;
    // Channels whose parity directions nearly coincide cannot be told apart: a bias on one gives
    // the others a statistic of |cos| times its own. Every channel that close to the worst is
    // a suspect.
    for (std::size_t i = 0; i < p; ++i) {
      if (stat_[i] > limit_sigma_ && stat_[i] >= kTie * worst_stat) {
        ++out.flagged;
        out.flags[i] |= sensor_flag::kInconsistent;
      }
    }
  }

 private:
  static constexpr double kTie = 0.9;

  SensorConsistencyBasis basis_{};
  double limit_sigma_ = 0.0;
  std::uint32_t persist_steps_ = 1;
  double b0_ = 0.0, a1_ = 0.0, a2_ = 0.0;  // b1 = 2 b0, b2 = b0
  std::array<double, kMaxSensors> s1_{}, s2_{}, lp_{}, low_{}, implied_{};
  std::array<std::uint32_t, kMaxSensors> clean_steps_{};  // steps since another check flagged it
  std::array<bool, kMaxSensors> excluded_{};              // flagged by another check last step
  std::uint32_t settle_steps_ = 1;
  std::uint32_t pause_steps_ = 0;
  std::array<double, kMaxConsistencyRank> coeff_{};
  std::array<double, kMaxSensors> stat_{};
  std::uint32_t run_ = 0;  // steps in a row some channel's statistic is over the limit
};

}  // namespace midaas::fcs
