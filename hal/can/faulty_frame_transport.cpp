#include "hal/can/faulty_frame_transport.hpp"

namespace midaas::hal::can {
namespace {

// Frames one receive() may swallow for a drop fault before it answers kEmpty (fixed bound).
constexpr int kMaxDropsPerReceive = 64;

void flip(CanFrame& frame, const FrameFault& f) {
  frame.data[f.byte % frame.data.size()] ^= static_cast<std::uint8_t>(1u << (f.bit % 8));
}

}  // namespace

void FaultyFrameTransport::inject(const FrameFault& fault) {
  fault_ = fault;
  if (fault_.frames == 0)
    fault_.kind = FrameFaultKind::kNone;
  // Frames of the id being held stay in order behind it: a new delay takes over only once they
  // are out.
  if (fault_.kind == FrameFaultKind::kDelay && size_ == 0)
    held_id_ = fault_.id;
}

FrameFault FaultyFrameTransport::take(const CanFrame& frame, FrameDirection direction) {
  if (fault_.kind == FrameFaultKind::kNone || fault_.direction != direction || frame.error ||
      (fault_.id != 0 && frame.id != fault_.id)) {
    return FrameFault{};
  }
  const FrameFault f = fault_;
  if (--fault_.frames == 0)
    fault_.kind = FrameFaultKind::kNone;
  return f;
}

void FaultyFrameTransport::hold(const CanFrame& frame, std::int64_t due_ns) {
  if (size_ == kHoldCapacity) {
    ++counts_.hold_overflow;
    return;
  }
  held_[(head_ + size_) % kHoldCapacity] = {frame, due_ns};
  ++size_;
}

TxStatus FaultyFrameTransport::pass(const CanFrame& frame) {
  if (size_ > 0 && (held_id_ == 0 || frame.id == held_id_)) {
    hold(frame, held_[(head_ + size_ - 1) % kHoldCapacity].due_ns);
    return TxStatus::kOk;
  }
  return inner_.send(frame);
}

void FaultyFrameTransport::release_due() {
  const std::int64_t now = clock_.now().count();
  while (size_ > 0 && held_[head_].due_ns <= now) {
    inner_.send(held_[head_].frame);
    head_ = (head_ + 1) % kHoldCapacity;
    --size_;
    ++counts_.released;
  }
}

TxStatus FaultyFrameTransport::send(const CanFrame& frame) {
  release_due();
  const FrameFault f = take(frame, FrameDirection::kSend);
  switch (f.kind) {
    case FrameFaultKind::kDrop:
      ++counts_.dropped;
      return TxStatus::kOk;  // lost on the wire: the sender cannot tell
    case FrameFaultKind::kCorrupt: {
      CanFrame damaged = frame;
      flip(damaged, f);
      ++counts_.corrupted;
      return pass(damaged);
    }
    case FrameFaultKind::kDelay:
      ++counts_.delayed;
      hold(frame, clock_.now().count() + f.delay_ns);
      return TxStatus::kOk;
    case FrameFaultKind::kNone:
      break;
  }
  return pass(frame);
}

RxStatus FaultyFrameTransport::receive(CanFrame& out) {
  release_due();
  for (int n = 0; n < kMaxDropsPerReceive; ++n) {
    const RxStatus r = inner_.receive(out);
    if (r != RxStatus::kFrame)
      return r;
    const FrameFault f = take(out, FrameDirection::kReceive);
    if (f.kind == FrameFaultKind::kDrop) {
      ++counts_.dropped;
      continue;
    }
    if (f.kind == FrameFaultKind::kCorrupt) {
      flip(out, f);
      ++counts_.corrupted;
    }
    return r;
  }
  return RxStatus::kEmpty;
}

}  // namespace midaas::hal::can
