// The fault-injecting transport between an ECU bus and the in-process frame bus: lost frames are
// never seen, a flipped bit is refused by the CRC and counted, delayed frames arrive after the
// delay and in order, receive-side faults touch only the frames they name, the fault ends by
// itself after its frames, and nothing allocates.
#include <gtest/gtest.h>

#include "hal/can/can_actuator_bus.hpp"
#include "hal/can/can_ecu_bus.hpp"
#include "hal/can/faulty_frame_transport.hpp"
#include "hal/can/frame_profile.hpp"
#include "hal/can/loopback_frame_bus.hpp"
#include "platform/testing/allocation_counter.hpp"
#include "platform/timing/stepped_clock.hpp"

namespace midaas::hal::can {
namespace {

constexpr std::int64_t kMs = 1'000'000;

class FaultyFrameTransportTest : public ::testing::Test {
 protected:
  platform::SteppedClock clock{platform::Nanoseconds{kMs}};
  LoopbackFrameBus bus;
  CanActuatorBus fcs{bus.endpoint(0), CanBusConfig{}};
  FaultyFrameTransport faulty{bus.endpoint(1), clock};
  CanEcuBus ecu{faulty, CanBusConfig{}};

  // One feedback frame per surface at the clock's time, then the flight side polls.
  void answer(double position) {
    const std::int64_t now = clock.now().count();
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      ecu.send_feedback(surface_at(i), {position, 0.0, actuator_status::kEngaged, now});
    }
    fcs.poll(now);
  }
  void tick() { clock.advance(platform::Nanoseconds{4 * kMs}); }
};

TEST_F(FaultyFrameTransportTest, DroppedFramesAreNeverSeenAndTheFaultEnds) {
  faulty.inject(
      {.kind = FrameFaultKind::kDrop, .id = profile::feedback_id(Surface::kAileron), .frames = 2});
  answer(0.01);
  answer(0.02);
  EXPECT_EQ(fcs.feedback(Surface::kAileron).frames, 0u);
  EXPECT_EQ(fcs.feedback(Surface::kStabilator).frames, 2u);
  EXPECT_FALSE(faulty.active());
  answer(0.03);
  EXPECT_EQ(fcs.feedback(Surface::kAileron).frames, 1u);
  EXPECT_DOUBLE_EQ(fcs.feedback(Surface::kAileron).position_rad, 0.03);
  EXPECT_EQ(faulty.counts().dropped, 2u);
}

TEST_F(FaultyFrameTransportTest, AFlippedBitIsRefusedByTheCrcAndCounted) {
  faulty.inject({.kind = FrameFaultKind::kCorrupt,
                 .id = profile::feedback_id(Surface::kRudder),
                 .frames = 1,
                 .byte = 3,
                 .bit = 6});
  answer(0.05);
  EXPECT_EQ(fcs.feedback(Surface::kRudder).frames, 0u);
  EXPECT_EQ(fcs.stats().drop_crc, 1u);
  EXPECT_EQ(faulty.counts().corrupted, 1u);
}

TEST_F(FaultyFrameTransportTest, DelayedFramesArriveLateAndInOrder) {
  const std::uint32_t id = profile::feedback_id(Surface::kStabilator);
  faulty.inject({.kind = FrameFaultKind::kDelay, .id = id, .frames = 1, .delay_ns = 8 * kMs});
  answer(0.01);  // held until 9 ms
  tick();
  answer(0.02);  // behind the held one
  EXPECT_EQ(fcs.feedback(Surface::kStabilator).frames, 0u);
  EXPECT_EQ(fcs.feedback(Surface::kAileron).frames, 2u);  // other nodes are not delayed
  tick();
  answer(0.03);  // 9 ms: the two held frames go out first, then this one
  EXPECT_EQ(fcs.feedback(Surface::kStabilator).frames, 3u);
  EXPECT_DOUBLE_EQ(fcs.feedback(Surface::kStabilator).position_rad, 0.03);
  EXPECT_EQ(fcs.stats().dropped(), 0u);  // in order: every alive counter accepted
  EXPECT_EQ(faulty.counts().delayed, 1u);
  EXPECT_EQ(faulty.counts().released, 2u);
}

TEST_F(FaultyFrameTransportTest, ReceiveFaultsDamageCommandsBeforeTheEcuDecodesThem) {
  faulty.inject({.kind = FrameFaultKind::kCorrupt,
                 .direction = FrameDirection::kReceive,
                 .id = profile::kCommandId,
                 .frames = 1,
                 .byte = 0,
                 .bit = 0});
  ActuatorCommand cmd;
  cmd.position_rad = {0.1, 0.0, 0.0};
  ASSERT_EQ(fcs.send(cmd), SendResult::kSent);
  ActuatorCommand got;
  EXPECT_FALSE(ecu.poll(clock.now().count(), got));
  EXPECT_EQ(ecu.stats().drop_crc, 1u);
  faulty.inject({.kind = FrameFaultKind::kDrop,
                 .direction = FrameDirection::kReceive,
                 .id = profile::kCommandId,
                 .frames = 1});
  ASSERT_EQ(fcs.send(cmd), SendResult::kSent);
  EXPECT_FALSE(ecu.poll(clock.now().count(), got));
  ASSERT_EQ(fcs.send(cmd), SendResult::kSent);
  EXPECT_TRUE(ecu.poll(clock.now().count(), got));
  EXPECT_DOUBLE_EQ(got.position_rad[0], 0.1);
}

TEST_F(FaultyFrameTransportTest, InjectingAndPassingFramesDoesNotAllocate) {
  platform::ScopedAllocationCheck check;
  for (int k = 0; k < 500; ++k) {
    if (k % 50 == 0) {
      faulty.inject({.kind = FrameFaultKind::kDelay, .frames = 3, .delay_ns = 12 * kMs});
    }
    answer(0.001 * (k % 7));
    tick();
  }
  EXPECT_TRUE(check.clean());
}

}  // namespace
}  // namespace midaas::hal::can
