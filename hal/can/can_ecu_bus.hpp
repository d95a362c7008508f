#pragma once
// The plant node's ActuatorEcuBus over a FrameTransport: plays the three actuator ECUs.

#include <array>

#include "hal/api/actuator_ecu_bus.hpp"
#include "hal/can/alive_counter.hpp"
#include "hal/can/bus_state_machine.hpp"
#include "hal/can/can_bus_config.hpp"
#include "hal/can/frame_transport.hpp"

namespace midaas::hal::can {

class CanEcuBus final : public ActuatorEcuBus {
 public:
  CanEcuBus(FrameTransport& transport, const CanBusConfig& config);

  // `newest.step` counts accepted commands (1, 2, ...); `newest.time_ns` is the receive time.
  bool poll(std::int64_t now_ns, ActuatorCommand& newest) override;
  SendResult send_feedback(Surface surface, const SurfaceReport& report) override;
  SendResult send_heartbeat(Surface surface, NodeState state, std::int64_t now_ns) override;
  const BusStatistics& stats() const override { return stats_; }

  // True when no valid command arrived within command_timeout_ns before the last poll().
  bool command_timed_out() const { return command_timed_out_; }

 private:
  SendResult transmit(const CanFrame& frame);
  // Command frames missing between this counter and the last one seen (none before a resync).
  void count_missed(std::uint8_t counter, CounterVerdict verdict);

  FrameTransport& transport_;
  CanBusConfig config_;
  BusStatistics stats_{};
  BusStateMachine bus_state_{};
  AliveCounterCheck command_counter_check_;
  std::uint8_t last_command_counter_ = 0;
  std::uint8_t seen_counter_ = 0;     // of the last command frame that passed its CRC
  bool counting_ = false;             // seen_counter_ is a reference (not since a resync)
  std::uint8_t commands_missed_ = 0;  // modulo 16, in every feedback frame
  std::uint64_t commands_accepted_ = 0;
  std::int64_t last_command_time_ns_ = 0;
  bool command_timed_out_ = true;
  std::array<std::uint8_t, kSurfaces> feedback_counter_{};
  std::array<std::uint8_t, kSurfaces> heartbeat_counter_{};
};

}  // namespace midaas::hal::can
