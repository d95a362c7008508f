#include "fcs/gains/gain_blender.hpp"

#include <cmath>

namespace midaas::fcs {
namespace {

bool finite_in_use(const GainSet& g, std::size_t sensors) {
  for (std::size_t i = 0; i < kInputs; ++i) {
    for (std::size_t j = 0; j < sensors; ++j) {
      if (!std::isfinite(g.at(i, j)))
        return false;
    }
  }
  return true;
}

}  // namespace

void GainBlender::configure(double fade_time_s, double dt_s, std::size_t sensors) {
  sensors_ = sensors;
  alpha_step_ = fade_time_s > 0.0 ? dt_s / fade_time_s : 1.0;
  from_ = GainSet{};
  target_ = GainSet{};
  target_active_ = false;
  alpha_ = 1.0;
  last_version_ = 0;
  fault_latched_ = false;
  rejected_ = 0;
}

// The gain currently in force becomes the start point of the next fade, so a set offered in the
// middle of a fade continues from where the blend stands (no jump).
void GainBlender::freeze_blend_into_from() {
  const double a = alpha_;
  for (std::size_t i = 0; i < kInputs; ++i) {
    for (std::size_t j = 0; j < sensors_; ++j) {
      const double to = target_active_ ? target_.at(i, j) : 0.0;
      from_.at(i, j) = (1.0 - a) * from_.at(i, j) + a * to;
    }
  }
  alpha_ = alpha_step_ >= 1.0 ? 1.0 : 0.0;  // fade time 0: the new set acts at once
}

GainRejection GainBlender::offer(const GainSet& candidate) {
  GainRejection why = GainRejection::kNone;
  if (candidate.version <= last_version_) {
    return GainRejection::kNotNewer;  // the slot still holds the set already seen: not a rejection
  } else if (fault_latched_) {
    why = GainRejection::kFaultLatched;
  } else if (!candidate.valid) {
    why = GainRejection::kInvalid;
  } else if (candidate.inputs != kInputs || candidate.sensors != sensors_) {
    why = GainRejection::kShapeMismatch;
  } else if (!finite_in_use(candidate, sensors_)) {
    why = GainRejection::kNotFinite;
  }
  last_version_ = candidate.version;
  if (why != GainRejection::kNone) {
    ++rejected_;
    return why;
  }
  freeze_blend_into_from();
  target_ = candidate;
  target_active_ = true;
  return GainRejection::kNone;
}

void GainBlender::command_sas_only() {
  if (!target_active_) {
    return;
  }
  freeze_blend_into_from();
  target_active_ = false;
}

void GainBlender::fault_sas_only() {
  fault_latched_ = true;
  from_ = GainSet{};
  target_active_ = false;
  alpha_ = 1.0;
}

void GainBlender::apply(const double* y, const std::array<bool, kInputs>& held,
                        std::array<double, kInputs>& out) {
  const double a = alpha_;
  for (std::size_t i = 0; i < kInputs; ++i) {
    double acc_from = 0.0;
    double acc_to = 0.0;
    if (!held[i]) {
      const double* gf = &from_.g[i * kMaxSensors];
      const double* gt = &target_.g[i * kMaxSensors];
      for (std::size_t j = 0; j < sensors_; ++j) {
        acc_from += gf[j] * y[j];
        acc_to += gt[j] * y[j];
      }
    }
    // from_ is all zero unless a fade is in progress; skip its term when the fade is done.
    const double to = target_active_ ? acc_to : 0.0;
    out[i] = -((1.0 - a) * acc_from + a * to);
  }
  if (alpha_ < 1.0) {
    alpha_ += alpha_step_;
    if (alpha_ >= 1.0 - 1e-12) {
      alpha_ = 1.0;
      from_.g.fill(0.0);
    }
  }
}

GainMode GainBlender::mode() const {
  if (alpha_ < 1.0) {
    return GainMode::kFading;
  }
  return target_active_ ? GainMode::kMidaas : GainMode::kSasOnly;
}

}  // namespace midaas::fcs
