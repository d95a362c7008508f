#pragma once
// What the flight computer's adaptation thread tells a ground station, one sample per cycle
// verdict or guard rollback: fixed capacity (like every HAL sample), texts truncated to their
// arrays and always NUL-terminated.

#include <array>
#include <cstdint>
#include <type_traits>

namespace midaas::hal {

struct AdaptationStatus {
  static constexpr std::size_t kMaxModes = 16;   // identified structural modes carried
  static constexpr std::size_t kMaxTargets = 8;  // design targets carried
  static constexpr std::size_t kMaxStages = 8;   // timed cycle stages carried
  static constexpr std::size_t kNameChars = 16;  // stage names
  static constexpr std::size_t kTriggerChars = 32;
  static constexpr std::size_t kTextChars = 256;  // reason or failed checks

  enum class Kind : std::uint8_t { adopt = 0, refused = 1, failed = 2, rollback = 3 };
  enum class TargetStatus : std::uint8_t { met = 0, best_safe = 1, left_out = 2 };

  std::uint64_t sequence = 0;        // +1 per status sample
  std::int64_t publish_time_ns = 0;  // loop time of the event
  Kind kind = Kind::failed;
  std::uint64_t cycle = 0;         // cycle number (rollback: the last cycle before it)
  std::uint64_t gain_version = 0;  // adopt: the set published; rollback: the set published now
  std::uint64_t rolled_back_version = 0;  // rollback: the set withdrawn
  double window_end_s = 0.0;
  double cycle_seconds = 0.0;
  double excitation_rms_rad = 0.0;
  double mean_vaf_percent = 0.0;
  double flexible_level_before = 0.0;  // rollback: the guard's levels
  double flexible_level_now = 0.0;
  std::uint32_t checks = 0;  // envelope checks judged
  std::uint32_t mode_count = 0;
  std::array<double, kMaxModes> mode_hz{};
  std::array<double, kMaxModes> mode_damping{};
  std::uint32_t target_count = 0;
  std::array<double, kMaxTargets> target_hz{};
  std::array<double, kMaxTargets> target_open_damping{};
  std::array<double, kMaxTargets> target_damping{};  // reported closed loop
  std::array<TargetStatus, kMaxTargets> target_status{};
  std::uint32_t stage_count = 0;
  std::array<std::array<char, kNameChars>, kMaxStages> stage_name{};
  std::array<double, kMaxStages> stage_seconds{};
  std::array<char, kTriggerChars> trigger{};
  // Why refused or failed, and what was not carried (empty for an adopted cycle that fit);
  // rollback: which sets. window_end_s of a rollback is its time.
  std::array<char, kTextChars> text{};
};

static_assert(std::is_trivially_copyable_v<AdaptationStatus>);

// The names a station prints: the adaptation's own words for a cycle's outcome and a target.
constexpr const char* kind_name(AdaptationStatus::Kind k) {
  switch (k) {
    case AdaptationStatus::Kind::adopt:
      return "adopt";
    case AdaptationStatus::Kind::refused:
      return "refused";
    case AdaptationStatus::Kind::failed:
      return "failed";
    case AdaptationStatus::Kind::rollback:
      return "rollback";
  }
  return "?";
}

constexpr const char* target_status_name(AdaptationStatus::TargetStatus s) {
  switch (s) {
    case AdaptationStatus::TargetStatus::met:
      return "goal met";
    case AdaptationStatus::TargetStatus::best_safe:
      return "best safe";
    case AdaptationStatus::TargetStatus::left_out:
      return "left out";
  }
  return "?";
}

}  // namespace midaas::hal
