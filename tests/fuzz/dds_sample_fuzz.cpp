// Received DDS samples (hal/dds/sample_wire): the input's bytes are the wire struct a peer sent
// (the @final IDL types are fixed-size, so any bit pattern of their fields can arrive).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "hal/dds/sample_wire.hpp"
#include "tests/fuzz/input_targets.hpp"

namespace midaas::test {
namespace {

template <class Wire>
Wire wire_from(const std::uint8_t* data, std::size_t size) {
  Wire w{};
  std::memcpy(&w, data, std::min(size, sizeof w));
  return w;
}

std::string check_sensor(const MidaasDds_SensorSample& w) {
  hal::SensorSample s;
  if (!hal::dds::from_wire(w, s))
    return w.count > hal::kMaxSensors ? "" : "a sample within capacity was rejected";
  if (s.count != w.count || s.sequence != w.sequence_number)
    return "accepted sample differs from the wire";
  for (std::size_t i = s.count; i < hal::kMaxSensors; ++i) {
    if (s.valid[i])
      return "channel " + std::to_string(i) + " beyond count marked valid";
  }
  return "";
}

std::string check_pilot(const MidaasDds_PilotCommand& w) {
  hal::PilotCommand p;
  if (!hal::dds::from_wire(w, p))
    return "";
  const auto in = [](double v, double lo) { return std::isfinite(v) && v >= lo && v <= 1.0; };
  if (!in(p.stick_pitch, -1.0) || !in(p.stick_roll, -1.0) || !in(p.pedal, -1.0) ||
      !in(p.throttle, 0.0))
    return "accepted a pilot command outside its ranges or not finite";
  return "";
}

template <std::size_t N>
bool terminated(const std::array<char, N>& text) {
  return std::find(text.begin(), text.end(), '\0') != text.end();
}

std::string check_status(const MidaasDds_AdaptationStatus& w) {
  using S = hal::AdaptationStatus;
  S a;
  if (!hal::dds::from_wire(w, a))
    return "";
  if (a.mode_count > S::kMaxModes || a.target_count > S::kMaxTargets ||
      a.stage_count > S::kMaxStages || a.kind > S::Kind::rollback)
    return "accepted a status whose counts exceed their capacity or whose kind is unknown";
  if (!terminated(a.text) || !terminated(a.trigger) ||
      !std::all_of(a.stage_name.begin(), a.stage_name.end(),
                   [](const auto& n) { return terminated(n); }))
    return "accepted a status with a text not NUL-terminated";
  return "";
}

}  // namespace

std::string fuzz_dds_sample(const std::uint8_t* data, std::size_t size) {
  std::string verdict = check_sensor(wire_from<MidaasDds_SensorSample>(data, size));
  if (verdict.empty())
    verdict = check_pilot(wire_from<MidaasDds_PilotCommand>(data, size));
  return verdict.empty() ? check_status(wire_from<MidaasDds_AdaptationStatus>(data, size))
                         : verdict;
}

}  // namespace midaas::test
