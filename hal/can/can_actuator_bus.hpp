#pragma once
// The flight computer's ActuatorBus over a FrameTransport: one command frame per step out,
// feedback/heartbeat/error frames in. No allocation, no blocking in send()/poll().

#include <array>

#include "hal/api/actuator_bus.hpp"
#include "hal/can/alive_counter.hpp"
#include "hal/can/bus_state_machine.hpp"
#include "hal/can/can_bus_config.hpp"
#include "hal/can/frame_transport.hpp"

namespace midaas::hal::can {

class CanActuatorBus final : public ActuatorBus {
 public:
  // `transport` must outlive the bus.
  CanActuatorBus(FrameTransport& transport, const CanBusConfig& config);

  SendResult send(const ActuatorCommand& command) override;
  void poll(std::int64_t now_ns) override;
  const SurfaceFeedback& feedback(Surface surface) const override {
    return feedback_.surfaces[index(surface)];
  }
  const ActuatorFeedback& feedback() const override { return feedback_; }
  const BusStatistics& stats() const override { return stats_; }

  // Heartbeat of the flight computer node (0x710); the composition root may send it at ~10 Hz.
  SendResult send_heartbeat(NodeState state);

 private:
  void handle(const CanFrame& frame);
  SendResult transmit(const CanFrame& frame);

  FrameTransport& transport_;
  CanBusConfig config_;
  ActuatorFeedback feedback_{};
  BusStatistics stats_{};
  BusStateMachine bus_state_{};
  std::array<AliveCounterCheck, kSurfaces> feedback_counter_;
  std::array<AliveCounterCheck, kSurfaces> heartbeat_counter_;
  // Each node's missed-command count (modulo 16) in its last feedback; the change is counted.
  std::array<std::uint8_t, kSurfaces> missed_reference_{};
  std::array<bool, kSurfaces> missed_referenced_{};
  std::uint8_t command_counter_ = 0;
  std::uint8_t heartbeat_tx_counter_ = 0;
};

}  // namespace midaas::hal::can
