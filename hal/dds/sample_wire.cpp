#include "hal/dds/sample_wire.hpp"

#include <algorithm>
#include <cmath>

namespace midaas::hal::dds {
namespace {

bool within(double v, double lo, double hi) {
  return v >= lo && v <= hi;  // false for NaN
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

}  // namespace midaas::hal::dds
