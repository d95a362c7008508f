#include "hal/dds/sample_wire.hpp"

#include <algorithm>
#include <cmath>

namespace midaas::hal::dds {
namespace {

bool within(double v, double lo, double hi) {
  return v >= lo && v <= hi;  // false for NaN
}

// One field, either way between a HAL type and its wire type: scalars and enums by value,
// std::array and C arrays (of arrays) element by element.
template <class A, class B>
void assign(const A& a, B& b) {
  b = static_cast<B>(a);
}
template <class A, class B, std::size_t N>
void assign(const std::array<A, N>& a, B (&b)[N]) {
  for (std::size_t i = 0; i < N; ++i)
    assign(a[i], b[i]);
}
template <class A, class B, std::size_t N>
void assign(const A (&a)[N], std::array<B, N>& b) {
  for (std::size_t i = 0; i < N; ++i)
    assign(a[i], b[i]);
}

// The status fields the HAL and wire types share by name (all but the sequence number).
template <class From, class To>
void copy_status(const From& f, To& t) {
  assign(f.publish_time_ns, t.publish_time_ns);
  assign(f.kind, t.kind);
  assign(f.cycle, t.cycle);
  assign(f.gain_version, t.gain_version);
  assign(f.rolled_back_version, t.rolled_back_version);
  assign(f.window_end_s, t.window_end_s);
  assign(f.cycle_seconds, t.cycle_seconds);
  assign(f.excitation_rms_rad, t.excitation_rms_rad);
  assign(f.mean_vaf_percent, t.mean_vaf_percent);
  assign(f.flexible_level_before, t.flexible_level_before);
  assign(f.flexible_level_now, t.flexible_level_now);
  assign(f.checks, t.checks);
  assign(f.mode_count, t.mode_count);
  assign(f.mode_hz, t.mode_hz);
  assign(f.mode_damping, t.mode_damping);
  assign(f.target_count, t.target_count);
  assign(f.target_hz, t.target_hz);
  assign(f.target_open_damping, t.target_open_damping);
  assign(f.target_damping, t.target_damping);
  assign(f.target_status, t.target_status);
  assign(f.stage_count, t.stage_count);
  assign(f.stage_name, t.stage_name);
  assign(f.stage_seconds, t.stage_seconds);
  assign(f.trigger, t.trigger);
  assign(f.text, t.text);
}

template <std::size_t N>
bool terminated(const char (&text)[N]) {
  return std::find(text, text + N, '\0') != text + N;
}

}  // namespace

void to_wire(const SensorSample& s, MidaasDds_SensorSample& w) {
  w.sequence_number = s.sequence;
  w.publish_time_ns = s.publish_time_ns;
  w.count = std::min<std::uint32_t>(s.count, kMaxSensors);
  std::copy(s.values.begin(), s.values.end(), w.values);
  w.valid[0] = 0;
  w.valid[1] = 0;
  for (std::size_t i = 0; i < kMaxSensors; ++i) {
    if (s.valid[i])
      w.valid[i / 64] |= std::uint64_t{1} << (i % 64);
  }
}

bool from_wire(const MidaasDds_SensorSample& w, SensorSample& s) {
  if (w.count > kMaxSensors)
    return false;
  s.sequence = w.sequence_number;
  s.publish_time_ns = w.publish_time_ns;
  s.count = w.count;
  std::copy(w.values, w.values + kMaxSensors, s.values.begin());
  for (std::size_t i = 0; i < kMaxSensors; ++i) {
    s.valid[i] = i < w.count && ((w.valid[i / 64] >> (i % 64)) & 1u);
  }
  return true;
}

void to_wire(const PilotCommand& p, MidaasDds_PilotCommand& w) {
  w.sequence_number = p.sequence;
  w.publish_time_ns = p.publish_time_ns;
  w.stick_pitch = p.stick_pitch;
  w.stick_roll = p.stick_roll;
  w.pedal = p.pedal;
  w.throttle = p.throttle;
}

bool from_wire(const MidaasDds_PilotCommand& w, PilotCommand& p) {
  if (!within(w.stick_pitch, -1.0, 1.0) || !within(w.stick_roll, -1.0, 1.0) ||
      !within(w.pedal, -1.0, 1.0) || !within(w.throttle, 0.0, 1.0)) {
    return false;
  }
  p.sequence = w.sequence_number;
  p.publish_time_ns = w.publish_time_ns;
  p.stick_pitch = w.stick_pitch;
  p.stick_roll = w.stick_roll;
  p.pedal = w.pedal;
  p.throttle = w.throttle;
  return true;
}

void to_wire(const AdaptationStatus& a, MidaasDds_AdaptationStatus& w) {
  w.sequence_number = a.sequence;
  copy_status(a, w);
}

bool from_wire(const MidaasDds_AdaptationStatus& w, AdaptationStatus& a) {
  using S = AdaptationStatus;
  if (w.kind > static_cast<std::uint8_t>(S::Kind::rollback) || w.mode_count > S::kMaxModes ||
      w.target_count > S::kMaxTargets || w.stage_count > S::kMaxStages || !terminated(w.trigger) ||
      !terminated(w.text)) {
    return false;
  }
  for (std::size_t i = 0; i < S::kMaxStages; ++i) {
    if (!terminated(w.stage_name[i]))
      return false;
  }
  for (std::size_t i = 0; i < S::kMaxTargets; ++i) {
    if (w.target_status[i] > static_cast<std::uint8_t>(S::TargetStatus::left_out))
      return false;
  }
  a.sequence = w.sequence_number;
  copy_status(w, a);
  return true;
}

}  // namespace midaas::hal::dds
