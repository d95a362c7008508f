#pragma once
// A FrameTransport that passes frames to and from another one and, on command, damages them the
// way a bus does: loses them, flips one data bit (the CRC must catch it), or holds them back and
// delivers them late, in order. Faults are typed commands at the HAL boundary, below the codec
// (PX4's failure injection): the buses above see only frames, exactly as on the wire. Fixed
// storage; send() and receive() never allocate.

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can/frame_transport.hpp"
#include "platform/timing/clock.hpp"

namespace midaas::hal::can {

enum class FrameFaultKind : std::uint8_t { kNone, kDrop, kCorrupt, kDelay };

// Which traffic a fault touches: frames this endpoint sends, or frames it receives.
enum class FrameDirection : std::uint8_t { kSend, kReceive };

struct FrameFault {
  FrameFaultKind kind = FrameFaultKind::kNone;
  FrameDirection direction = FrameDirection::kSend;
  std::uint32_t id = 0;      // identifier affected; 0: every data frame (error frames never)
  std::uint32_t frames = 1;  // matching frames the fault applies to, then it ends by itself
  std::uint8_t byte = 0;     // kCorrupt: data byte whose bit `bit` flips
  std::uint8_t bit = 0;
  // kDelay: held this long on the clock, then sent in order; frames of the same identifier sent
  // meanwhile queue behind (a late stream catches up in a burst). Send direction only: on
  // receive a kDelay passes frames unchanged.
  std::int64_t delay_ns = 0;
};

struct FrameFaultCounts {
  std::uint64_t dropped = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t delayed = 0;
  std::uint64_t released = 0;       // delayed frames delivered
  std::uint64_t hold_overflow = 0;  // delayed frames lost because the hold queue was full
};

class FaultyFrameTransport final : public FrameTransport {
 public:
  static constexpr std::size_t kHoldCapacity = 256;

  // `inner` and `clock` must outlive the transport.
  FaultyFrameTransport(FrameTransport& inner, const platform::Clock& clock)
      : inner_(inner), clock_(clock) {}

  // Replaces the active fault (kNone clears it); held frames stay held until due.
  void inject(const FrameFault& fault);
  bool active() const { return fault_.kind != FrameFaultKind::kNone; }
  const FrameFaultCounts& counts() const { return counts_; }

  TxStatus send(const CanFrame& frame) override;
  RxStatus receive(CanFrame& out) override;
  std::uint64_t receive_overflows() const override { return inner_.receive_overflows(); }

 private:
  struct Held {
    CanFrame frame;
    std::int64_t due_ns = 0;
  };
  // The fault this frame takes (kind kNone: none); spends one frame of the fault's budget.
  FrameFault take(const CanFrame& frame, FrameDirection direction);
  void hold(const CanFrame& frame, std::int64_t due_ns);
  TxStatus pass(const CanFrame& frame);
  void release_due();

  FrameTransport& inner_;
  const platform::Clock& clock_;
  FrameFault fault_{};
  FrameFaultCounts counts_{};
  std::array<Held, kHoldCapacity> held_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint32_t held_id_ = 0;  // identifier the hold queue delays (0: every frame)
};

}  // namespace midaas::hal::can
