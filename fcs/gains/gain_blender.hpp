#pragma once
// Applies the MIDAAS term -G y. A new gain set is adopted only when offer() is called (the loop
// calls it at the start of a step) and is faded in linearly from the gain in force, so the
// command is continuous (bumpless). SAS-only on command fades out over the same time; SAS-only
// on fault drops the gains at once (a faulted gain set must not keep acting for a fade time).

#include <array>
#include <cstddef>
#include <cstdint>

#include "fcs/config/dimensions.hpp"
#include "fcs/gains/gain_set.hpp"

namespace midaas::fcs {

enum class GainMode : std::uint8_t { kSasOnly = 0, kFading = 1, kMidaas = 2 };

enum class GainRejection : std::uint8_t {
  kNone = 0,
  kNotNewer,       // same or older version than the one in force: ignored
  kInvalid,        // valid flag clear
  kShapeMismatch,  // rows/columns do not match the loop's inputs/sensors
  kNotFinite,      // a gain in use is NaN or infinite: it would poison every command
  kFaultLatched,   // a fault holds SAS-only until clear_fault()
};

class GainBlender {
 public:
  void configure(double fade_time_s, double dt_s, std::size_t sensors);

  // Starts a fade towards `candidate` if it is acceptable; returns why not otherwise.
  GainRejection offer(const GainSet& candidate);
  void command_sas_only();  // fade out
  void fault_sas_only();    // immediate, latched until clear_fault()
  void clear_fault() { fault_latched_ = false; }

  // out[i] = -(G_eff y)_i with rows in `held` zeroed. y must already have flagged channels at 0.
  // Advances the fade by one step.
  void apply(const double* y, const std::array<bool, kInputs>& held,
             std::array<double, kInputs>& out);

  GainMode mode() const;
  std::uint64_t version() const { return target_active_ ? target_.version : 0; }
  double fade_fraction() const { return alpha_; }
  std::uint32_t rejected() const { return rejected_; }

 private:
  void freeze_blend_into_from();

  GainSet from_{};    // gain in force when the current fade started (zero: SAS only)
  GainSet target_{};  // gain being faded towards
  bool target_active_ = false;
  double alpha_ = 1.0;  // fade position: 0 = from_, 1 = target (or zero when !target_active_)
  double alpha_step_ = 1.0;
  std::size_t sensors_ = 0;
  std::uint64_t last_version_ = 0;
  bool fault_latched_ = false;
  std::uint32_t rejected_ = 0;
};

}  // namespace midaas::fcs
