#pragma once
// Band-limited random excitation summed at the surface commands, so that the loop's own data
// identify the structural modes (the adaptation thread sets the level; 0 switches it off). Each
// surface has its own stream of unit Gaussian white noise (xoshiro256** and Box-Muller, fixed
// seed: a lockstep run is repeatable) through a second-order Butterworth low-pass at the
// configured bandwidth, normalised to unit RMS. The streams always advance, so a run's
// excitation does not depend on when the level changed. Fixed size, no allocation; the level
// is a relaxed atomic any thread may set.

#include <array>
#include <atomic>
#include <cstdint>

#include "fcs/config/dimensions.hpp"
#include "fcs/config/fcs_config.hpp"

namespace midaas::fcs {

class ExcitationSource {
 public:
  ExcitationSource(const ExcitationConfig& config, double dt_s);

  // Any thread: RMS per surface in rad, clamped to [0, config.max_rms_rad].
  void set_rms(double rms_rad);
  double rms() const { return rms_.load(std::memory_order_relaxed); }

  // Loop: the next sample per input (throttle row always 0).
  void next(std::array<double, kInputs>& out);

 private:
  struct Stream {
    std::array<std::uint64_t, 4> state{};
    double spare = 0.0;
    bool has_spare = false;
    double x1 = 0.0, x2 = 0.0, y1 = 0.0, y2 = 0.0;
  };
  double gaussian(Stream& s);

  double max_rms_ = 0.0;
  double b0_ = 0.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  double unit_scale_ = 1.0;  // makes the filtered noise unit RMS
  std::array<Stream, kSurfaces> streams_{};
  std::atomic<double> rms_{0.0};
};

}  // namespace midaas::fcs
