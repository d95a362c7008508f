#include "hal/can/can_actuator_bus.hpp"

#include "hal/can/codec.hpp"
#include "hal/can/frame_profile.hpp"
#include "hal/can/link_accounting.hpp"

namespace midaas::hal::can {

CanActuatorBus::CanActuatorBus(FrameTransport& transport, const CanBusConfig& config)
    : transport_(transport), config_(config) {
  feedback_counter_.fill(AliveCounterCheck(config.max_counter_delta));
  heartbeat_counter_.fill(AliveCounterCheck(config.max_counter_delta));
}

SendResult CanActuatorBus::transmit(const CanFrame& frame) {
  return account_send(transport_, frame, bus_state_.state(), stats_);
}

SendResult CanActuatorBus::send(const ActuatorCommand& command) {
  CommandPayload p;
  p.position_rad = command.position_rad;
  p.throttle = command.throttle;
  p.counter = command_counter_;
  const SendResult r = transmit(encode_command(p));
  // The counter advances only for frames that went out, so the receiver sees no gap for a
  // command we never sent.
  if (r == SendResult::kSent)
    command_counter_ = (command_counter_ + 1) & 0x0F;
  return r;
}

SendResult CanActuatorBus::send_heartbeat(NodeState state) {
  HeartbeatPayload hb{profile::kFlightComputerNode, state, heartbeat_tx_counter_};
  const SendResult r = transmit(encode_heartbeat(hb));
  if (r == SendResult::kSent)
    heartbeat_tx_counter_ = (heartbeat_tx_counter_ + 1) & 0x0F;
  return r;
}

void CanActuatorBus::handle(const CanFrame& frame) {
  switch (classify(frame)) {
    case FrameKind::kError:
      ++stats_.rx_error_frames;
      bus_state_.on_error_frame(frame, stats_);
      return;
    case FrameKind::kFeedback: {
      FeedbackPayload p;
      if (!count_decode(decode_feedback(frame, p), stats_))
        return;
      const std::size_t i = index(p.surface);
      if (!count_counter(feedback_counter_[i].check(p.counter), stats_))
        return;
      SurfaceFeedback& fb = feedback_.surfaces[i];
      fb.position_rad = p.position_rad;
      fb.rate_rad_s = p.rate_rad_s;
      fb.status = p.status;
      fb.command_echo = p.command_echo;
      if (missed_referenced_[i])
        fb.commands_missed += (p.commands_missed - missed_reference_[i]) & 0x0F;
      missed_reference_[i] = p.commands_missed;
      missed_referenced_[i] = true;
      fb.receive_time_ns = frame.timestamp_ns;
      ++fb.frames;
      ++stats_.rx_frames;
      return;
    }
    case FrameKind::kHeartbeat: {
      HeartbeatPayload p;
      if (!count_decode(decode_heartbeat(frame, p), stats_))
        return;
      Surface s;
      if (!surface_of_node(p.node, s))
        return;  // another flight computer's heartbeat
      const std::size_t i = index(s);
      if (!count_counter(heartbeat_counter_[i].check(p.counter), stats_))
        return;
      feedback_.surfaces[i].heartbeat_time_ns = frame.timestamp_ns;
      feedback_.surfaces[i].node_state = p.state;
      ++stats_.rx_frames;
      return;
    }
    case FrameKind::kCommand:
      return;  // another commander on the bus: not ours to apply
    case FrameKind::kUnknown:
      ++stats_.drop_unknown_id;
      return;
  }
}

void CanActuatorBus::poll(std::int64_t now_ns) {
  drain(transport_, now_ns, stats_, [this](const CanFrame& f) { handle(f); });
  bus_state_.recover_if_due(now_ns, config_.bus_off_recovery_ns, stats_);
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    SurfaceFeedback& fb = feedback_.surfaces[i];
    const std::int64_t last =
        fb.receive_time_ns > fb.heartbeat_time_ns ? fb.receive_time_ns : fb.heartbeat_time_ns;
    const bool alive = last != 0 && now_ns - last <= config_.node_timeout_ns;
    if (fb.alive && !alive) {
      ++stats_.node_timeouts[i];
      // A node that comes back (reboot) restarts its counters: accept its first frame.
      feedback_counter_[i].resync();
      heartbeat_counter_[i].resync();
      missed_referenced_[i] = false;
    }
    fb.alive = alive;
  }
}

}  // namespace midaas::hal::can
