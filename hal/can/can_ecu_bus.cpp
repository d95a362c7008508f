#include "hal/can/can_ecu_bus.hpp"

#include "hal/can/codec.hpp"
#include "hal/can/frame_profile.hpp"
#include "hal/can/link_accounting.hpp"

namespace midaas::hal::can {

CanEcuBus::CanEcuBus(FrameTransport& transport, const CanBusConfig& config)
    : transport_(transport), config_(config), command_counter_check_(config.max_counter_delta) {}

SendResult CanEcuBus::transmit(const CanFrame& frame) {
  return account_send(transport_, frame, bus_state_.state(), stats_);
}

bool CanEcuBus::poll(std::int64_t now_ns, ActuatorCommand& newest) {
  bool got = false;
  drain(transport_, now_ns, stats_, [&](const CanFrame& frame) {
    switch (classify(frame)) {
      case FrameKind::kError:
        ++stats_.rx_error_frames;
        bus_state_.on_error_frame(frame, stats_);
        return;
      case FrameKind::kCommand: {
        CommandPayload p;
        if (!count_decode(decode_command(frame, p), stats_))
          return;
        const CounterVerdict verdict = command_counter_check_.check(p.counter);
        count_missed(p.counter, verdict);
        if (!count_counter(verdict, stats_))
          return;
        ++stats_.rx_frames;
        ++commands_accepted_;
        last_command_counter_ = p.counter;
        last_command_time_ns_ = frame.timestamp_ns;
        newest.step = commands_accepted_;
        newest.time_ns = frame.timestamp_ns;
        newest.position_rad = p.position_rad;
        newest.throttle = p.throttle;
        got = true;
        return;
      }
      case FrameKind::kFeedback:
      case FrameKind::kHeartbeat:
        return;  // other nodes' traffic
      case FrameKind::kUnknown:
        ++stats_.drop_unknown_id;
        return;
    }
  });
  bus_state_.recover_if_due(now_ns, config_.bus_off_recovery_ns, stats_);
  const bool timed_out =
      last_command_time_ns_ == 0 || now_ns - last_command_time_ns_ > config_.command_timeout_ns;
  // After a silence the commander may have restarted its counter: accept its next frame.
  if (timed_out && !command_timed_out_) {
    command_counter_check_.resync();
    counting_ = false;
  }
  command_timed_out_ = timed_out;
  return got;
}

void CanEcuBus::count_missed(std::uint8_t counter, CounterVerdict verdict) {
  if (counting_ && verdict != CounterVerdict::kRepeated) {
    const auto gap = static_cast<std::uint8_t>((counter - seen_counter_) & 0x0F);
    // Accepted: the frames in between are missing; a jump drops this frame as well.
    const auto missed =
        static_cast<std::uint8_t>(verdict == CounterVerdict::kAccept ? gap - 1 : gap);
    commands_missed_ = static_cast<std::uint8_t>((commands_missed_ + missed) & 0x0F);
  }
  seen_counter_ = counter;
  counting_ = true;
}

SendResult CanEcuBus::send_feedback(Surface surface, const SurfaceReport& report) {
  const std::size_t i = index(surface);
  FeedbackPayload p;
  p.surface = surface;
  p.position_rad = report.position_rad;
  p.rate_rad_s = report.rate_rad_s;
  p.status = static_cast<std::uint8_t>(report.status |
                                       (command_timed_out_ ? actuator_status::kCommandTimeout : 0));
  p.command_echo = last_command_counter_;
  p.commands_missed = commands_missed_;
  p.counter = feedback_counter_[i];
  CanFrame frame = encode_feedback(p);
  frame.timestamp_ns = report.time_ns;
  const SendResult r = transmit(frame);
  if (r == SendResult::kSent)
    feedback_counter_[i] = (feedback_counter_[i] + 1) & 0x0F;
  return r;
}

SendResult CanEcuBus::send_heartbeat(Surface surface, NodeState state, std::int64_t now_ns) {
  const std::size_t i = index(surface);
  HeartbeatPayload hb{static_cast<std::uint8_t>(profile::node_of(surface)), state,
                      heartbeat_counter_[i]};
  CanFrame frame = encode_heartbeat(hb);
  frame.timestamp_ns = now_ns;
  const SendResult r = transmit(frame);
  if (r == SendResult::kSent)
    heartbeat_counter_[i] = (heartbeat_counter_[i] + 1) & 0x0F;
  return r;
}

}  // namespace midaas::hal::can
