// The two actuator buses over the in-process frame bus: command/feedback exchange, every
// malformed-frame kind counted and dropped, the bus-state machine driven by error frames,
// per-node timeout on a fake clock, link-down, and no heap use in send/poll.
#include <gtest/gtest.h>

#include <linux/can/error.h>

#include "hal/can/bus_state_machine.hpp"
#include "hal/can/codec.hpp"
#include "hal/can/frame_profile.hpp"
#include "hal/loopback/loopback_links.hpp"
#include "platform/testing/allocation_counter.hpp"

namespace midaas::hal {
namespace {

using can::CanFrame;
constexpr std::int64_t kMs = 1'000'000;

class CanBusTest : public ::testing::Test {
 protected:
  loopback::LoopbackActuatorLink link;
  ActuatorBus& fcs = link.flight_side();
  ActuatorEcuBus& plant = link.plant_side();
  can::FrameTransport& tap = link.tap();

  // One valid feedback frame as node `s` would send it.
  CanFrame feedback_frame(Surface s, double pos, std::uint8_t counter, std::int64_t t) {
    can::FeedbackPayload p;
    p.surface = s;
    p.position_rad = pos;
    p.counter = counter;
    CanFrame f = can::encode_feedback(p);
    f.timestamp_ns = t;
    return f;
  }
  // Sends through the tap endpoint; the loopback bus delivers the frame's own timestamp.
  void inject(CanFrame f) {
    if (f.timestamp_ns == 0)
      f.timestamp_ns = 1;
    ASSERT_EQ(tap.send(f), can::TxStatus::kOk);
  }
};

TEST_F(CanBusTest, CommandReachesPlantAndFeedbackComesBack) {
  ActuatorCommand cmd;
  cmd.step = 41;
  cmd.time_ns = 4 * kMs;
  cmd.position_rad = {0.05, -0.1, 0.2};
  cmd.throttle = 0.6;
  ASSERT_EQ(fcs.send(cmd), SendResult::kSent);

  ActuatorCommand got;
  ASSERT_TRUE(plant.poll(4 * kMs, got));
  EXPECT_EQ(got.step, 1u);  // the plant counts commands; the wire carries no step
  EXPECT_EQ(got.time_ns, 4 * kMs);
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    EXPECT_DOUBLE_EQ(got.position_rad[i], can::quantize_command_position(cmd.position_rad[i]));
  }
  EXPECT_DOUBLE_EQ(got.throttle, 0.6);
  EXPECT_FALSE(plant.poll(5 * kMs, got));  // nothing new

  SurfaceReport r{0.049, 0.5, actuator_status::kEngaged, 5 * kMs};
  ASSERT_EQ(plant.send_feedback(Surface::kAileron, r), SendResult::kSent);
  fcs.poll(6 * kMs);
  const SurfaceFeedback& fb = fcs.feedback(Surface::kAileron);
  EXPECT_NEAR(fb.position_rad, 0.049, 1e-4);
  EXPECT_NEAR(fb.rate_rad_s, 0.5, 1e-3);
  EXPECT_EQ(fb.status, actuator_status::kEngaged);
  EXPECT_EQ(fb.command_echo, 0);  // first command had counter 0
  EXPECT_EQ(fb.receive_time_ns, 5 * kMs);
  EXPECT_TRUE(fb.alive);
  EXPECT_FALSE(fcs.feedback(Surface::kRudder).alive);
  EXPECT_EQ(fcs.stats().tx_frames, 1u);
  EXPECT_EQ(fcs.stats().rx_frames, 1u);
  EXPECT_EQ(fcs.stats().dropped(), 0u);
}

// The node counts the command frames missing from the alive counter (a jump past the accepted gap
// drops that frame too) and carries the count, modulo 16, in its feedback; the flight computer
// adds up the change, so feedback frames lost in between lose none of it.
TEST_F(CanBusTest, MissingCommandFramesAreCountedByTheNodeAndReachTheFlightComputer) {
  const auto command = [&](std::uint8_t counter, std::int64_t t) {
    can::CommandPayload p;
    p.counter = counter;
    CanFrame f = can::encode_command(p);
    f.timestamp_ns = t;
    inject(f);
    ActuatorCommand got;
    plant.poll(t, got);
  };
  const auto feedback = [&](std::int64_t t) {
    SurfaceReport r{0.0, 0.0, actuator_status::kEngaged, t};
    ASSERT_EQ(plant.send_feedback(Surface::kStabilator, r), SendResult::kSent);
    fcs.poll(t);
  };
  command(0, 1 * kMs);
  command(1, 2 * kMs);
  feedback(2 * kMs);
  EXPECT_EQ(fcs.feedback(Surface::kStabilator).commands_missed, 0u);
  command(3, 3 * kMs);  // 2 never came
  feedback(3 * kMs);
  EXPECT_EQ(fcs.feedback(Surface::kStabilator).commands_missed, 1u);
  command(3, 4 * kMs);  // a repeat is stale, not missing
  command(7, 5 * kMs);  // 4, 5, 6 missing, and 7 dropped as a jump
  command(8, 6 * kMs);
  command(10, 7 * kMs);  // 9 missing; no feedback since (as if those frames were lost)
  feedback(7 * kMs);
  EXPECT_EQ(fcs.feedback(Surface::kStabilator).commands_missed, 6u);
}

TEST_F(CanBusTest, PlantFlagsCommandTimeoutUntilCommandsArrive) {
  ActuatorCommand got;
  EXPECT_FALSE(plant.poll(1 * kMs, got));
  ASSERT_EQ(plant.send_feedback(Surface::kStabilator, {}), SendResult::kSent);
  fcs.poll(1 * kMs);
  EXPECT_TRUE(fcs.feedback(Surface::kStabilator).status & actuator_status::kCommandTimeout);

  ActuatorCommand cmd;
  ASSERT_EQ(fcs.send(cmd), SendResult::kSent);
  ASSERT_TRUE(plant.poll(2 * kMs, got));
  ASSERT_EQ(plant.send_feedback(Surface::kStabilator, {}), SendResult::kSent);
  fcs.poll(2 * kMs);
  EXPECT_FALSE(fcs.feedback(Surface::kStabilator).status & actuator_status::kCommandTimeout);
}

TEST_F(CanBusTest, EachMalformedKindIsCountedAndDropped) {
  inject(feedback_frame(Surface::kStabilator, 0.1, 0, 1));
  fcs.poll(1);
  ASSERT_NEAR(fcs.feedback(Surface::kStabilator).position_rad, 0.1, 1e-9);
  const auto before = fcs.stats();

  CanFrame bad_dlc = feedback_frame(Surface::kStabilator, 0.7, 1, 2);
  bad_dlc.dlc = 6;
  inject(bad_dlc);
  CanFrame bad_crc = feedback_frame(Surface::kStabilator, 0.7, 1, 2);
  bad_crc.data[0] ^= 0x01;
  inject(bad_crc);
  inject(feedback_frame(Surface::kStabilator, 0.7, 0, 2));  // repeats counter 0: stale
  CanFrame unknown = feedback_frame(Surface::kStabilator, 0.7, 1, 2);
  unknown.id = 0x555;
  inject(unknown);
  CanFrame extended = feedback_frame(Surface::kStabilator, 0.7, 1, 2);
  extended.extended = true;
  inject(extended);
  fcs.poll(2);

  const auto& s = fcs.stats();
  EXPECT_EQ(s.drop_dlc, before.drop_dlc + 1);
  EXPECT_EQ(s.drop_crc, before.drop_crc + 1);
  EXPECT_EQ(s.drop_counter_repeated, before.drop_counter_repeated + 1);
  EXPECT_EQ(s.drop_unknown_id, before.drop_unknown_id + 2);
  EXPECT_EQ(s.rx_frames, before.rx_frames);
  EXPECT_NEAR(fcs.feedback(Surface::kStabilator).position_rad, 0.1, 1e-9);  // never applied
  EXPECT_EQ(fcs.feedback(Surface::kStabilator).frames, 1u);

  inject(feedback_frame(Surface::kStabilator, 0.7, 9, 3));  // counter jumped 0 -> 9
  fcs.poll(3);
  EXPECT_EQ(fcs.stats().drop_counter_jump, before.drop_counter_jump + 1);
  EXPECT_NEAR(fcs.feedback(Surface::kStabilator).position_rad, 0.1, 1e-9);
  inject(feedback_frame(Surface::kStabilator, 0.7, 10, 4));  // resynced: next in sequence
  fcs.poll(4);
  EXPECT_NEAR(fcs.feedback(Surface::kStabilator).position_rad, 0.7, 1e-9);
}

TEST_F(CanBusTest, PlantDropsMalformedCommands) {
  can::CommandPayload c;
  c.position_rad = {0.3, 0.3, 0.3};
  CanFrame f = can::encode_command(c);
  f.data[2] ^= 0x80;
  inject(f);
  ActuatorCommand got;
  EXPECT_FALSE(plant.poll(1, got));
  EXPECT_EQ(plant.stats().drop_crc, 1u);
  inject(can::encode_command(c));
  inject(can::encode_command(c));  // replayed
  EXPECT_TRUE(plant.poll(2, got));
  EXPECT_EQ(plant.stats().drop_counter_repeated, 1u);
  EXPECT_EQ(got.step, 1u);
}

TEST_F(CanBusTest, BusStateFollowsControllerErrorFrames) {
  EXPECT_EQ(fcs.stats().state, BusState::kErrorActive);
  inject(can::make_controller_error_frame(BusState::kErrorWarning, 100, 0));
  fcs.poll(1);
  EXPECT_EQ(fcs.stats().state, BusState::kErrorWarning);
  EXPECT_EQ(fcs.stats().tx_error_counter, 100);
  inject(can::make_controller_error_frame(BusState::kErrorPassive, 130, 5));
  fcs.poll(2);
  EXPECT_EQ(fcs.stats().state, BusState::kErrorPassive);
  EXPECT_EQ(fcs.stats().rx_error_counter, 5);
  EXPECT_EQ(fcs.send(ActuatorCommand{}), SendResult::kSent);  // passive still transmits

  inject(can::make_bus_off_frame());
  fcs.poll(3);
  EXPECT_EQ(fcs.stats().state, BusState::kBusOff);
  EXPECT_EQ(fcs.stats().bus_off_events, 1u);
  const auto tx = fcs.stats().tx_frames;
  EXPECT_EQ(fcs.send(ActuatorCommand{}), SendResult::kBusOff);
  EXPECT_EQ(fcs.stats().tx_frames, tx);
  EXPECT_EQ(fcs.stats().tx_suppressed, 1u);
  // Warnings while off do not lift bus-off; only a restart does.
  inject(can::make_controller_error_frame(BusState::kErrorWarning, 100, 100));
  fcs.poll(4);
  EXPECT_EQ(fcs.stats().state, BusState::kBusOff);
  inject(can::make_restarted_frame());
  fcs.poll(5);
  EXPECT_EQ(fcs.stats().state, BusState::kErrorActive);
  EXPECT_EQ(fcs.stats().restarts, 1u);
  EXPECT_EQ(fcs.send(ActuatorCommand{}), SendResult::kSent);
  EXPECT_EQ(fcs.stats().rx_error_frames, 5u);
  EXPECT_EQ(fcs.stats().state_changes, 4u);
}

TEST_F(CanBusTest, CountersOnlyErrorFrameAndActiveNoticeDriveTheState) {
  CanFrame cnt;
  cnt.error = true;
  cnt.dlc = 8;
  cnt.id = CAN_ERR_CNT | CAN_ERR_PROT;
  cnt.data[6] = 140;
  inject(cnt);
  fcs.poll(1);
  EXPECT_EQ(fcs.stats().state, BusState::kErrorPassive);
  inject(can::make_bus_off_frame());
  inject(can::make_controller_error_frame(BusState::kErrorActive, 0, 0));
  fcs.poll(2);
  EXPECT_EQ(fcs.stats().state, BusState::kErrorActive);
  EXPECT_EQ(fcs.stats().restarts, 1u);
}

TEST_F(CanBusTest, BusOffRecoversAutomaticallyAfterTheConfiguredTime) {
  const std::int64_t recovery = can::CanBusConfig{}.bus_off_recovery_ns;
  CanFrame off = can::make_bus_off_frame();
  off.timestamp_ns = 10 * kMs;
  inject(off);
  fcs.poll(10 * kMs);
  ASSERT_EQ(fcs.stats().state, BusState::kBusOff);
  fcs.poll(10 * kMs + recovery - 1);
  EXPECT_EQ(fcs.stats().state, BusState::kBusOff);
  EXPECT_EQ(fcs.send(ActuatorCommand{}), SendResult::kBusOff);
  fcs.poll(10 * kMs + recovery);
  EXPECT_EQ(fcs.stats().state, BusState::kErrorActive);
  EXPECT_EQ(fcs.stats().restarts, 1u);
  EXPECT_EQ(fcs.stats().tx_error_counter, 0);
  EXPECT_EQ(fcs.send(ActuatorCommand{}), SendResult::kSent);
}

TEST(CanBusConfigNoRecovery, ZeroRecoveryWaitsForTheRestartNotice) {
  can::CanBusConfig cfg;
  cfg.bus_off_recovery_ns = 0;
  loopback::LoopbackActuatorLink link(cfg);
  can::FrameTransport& tap = link.tap();
  CanFrame off = can::make_bus_off_frame();
  off.timestamp_ns = 1;
  tap.send(off);
  link.flight_side().poll(1);
  link.flight_side().poll(3'600'000'000'000);
  EXPECT_EQ(link.flight_side().stats().state, BusState::kBusOff);
}

TEST_F(CanBusTest, PlantInBusOffStopsAnswering) {
  inject(can::make_bus_off_frame());
  ActuatorCommand got;
  plant.poll(1, got);
  EXPECT_EQ(plant.stats().state, BusState::kBusOff);
  EXPECT_EQ(plant.send_feedback(Surface::kRudder, {}), SendResult::kBusOff);
}

TEST_F(CanBusTest, NodeTimesOutOnTheFakeClockAndComesBack) {
  const std::int64_t timeout = can::CanBusConfig{}.node_timeout_ns;
  inject(feedback_frame(Surface::kRudder, 0.0, 4, 10 * kMs));
  fcs.poll(10 * kMs);
  EXPECT_TRUE(fcs.feedback(Surface::kRudder).alive);
  fcs.poll(10 * kMs + timeout);
  EXPECT_TRUE(fcs.feedback(Surface::kRudder).alive);  // exactly at the timeout: still alive
  fcs.poll(10 * kMs + timeout + 1);
  EXPECT_FALSE(fcs.feedback(Surface::kRudder).alive);
  EXPECT_EQ(fcs.stats().node_timeouts[index(Surface::kRudder)], 1u);
  fcs.poll(100 * kMs);
  EXPECT_EQ(fcs.stats().node_timeouts[index(Surface::kRudder)], 1u);  // counted once

  // A heartbeat alone keeps a node alive; a rebooted node restarts at counter 4 again.
  ASSERT_EQ(plant.send_heartbeat(Surface::kRudder, NodeState::kOperational, 101 * kMs),
            SendResult::kSent);
  fcs.poll(102 * kMs);
  EXPECT_TRUE(fcs.feedback(Surface::kRudder).alive);
  EXPECT_EQ(fcs.feedback(Surface::kRudder).node_state, NodeState::kOperational);
  inject(feedback_frame(Surface::kRudder, 0.2, 4, 103 * kMs));
  fcs.poll(103 * kMs);
  EXPECT_NEAR(fcs.feedback(Surface::kRudder).position_rad, 0.2, 1e-9);
}

TEST_F(CanBusTest, LinkDownIsReportedAndRecovers) {
  link.frame_bus().set_link_down(true);
  EXPECT_EQ(fcs.send(ActuatorCommand{}), SendResult::kLinkDown);
  fcs.poll(1);
  EXPECT_TRUE(fcs.stats().link_down);
  EXPECT_EQ(fcs.stats().link_down_events, 1u);
  link.frame_bus().set_link_down(false);
  EXPECT_EQ(fcs.send(ActuatorCommand{}), SendResult::kSent);
  EXPECT_FALSE(fcs.stats().link_down);
  EXPECT_EQ(fcs.stats().link_down_events, 1u);
}

TEST_F(CanBusTest, ReceiverOverflowIsCounted) {
  ActuatorCommand cmd;
  for (std::size_t i = 0; i < can::LoopbackFrameBus::kQueueCapacity + 10; ++i)
    fcs.send(cmd);
  ActuatorCommand got;
  plant.poll(1, got);
  EXPECT_EQ(plant.stats().rx_overflow, 10u);
}

TEST_F(CanBusTest, SendAndPollDoNotAllocate) {
  ActuatorCommand cmd;
  ActuatorCommand got;
  fcs.send(cmd);  // first use outside the check
  plant.poll(0, got);
  platform::ScopedAllocationCheck check;
  for (int step = 1; step <= 2000; ++step) {
    const std::int64_t t = step * 4 * kMs;
    cmd.step = static_cast<std::uint64_t>(step);
    cmd.position_rad[0] = 1e-4 * step;
    fcs.send(cmd);
    plant.poll(t, got);
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      plant.send_feedback(surface_at(i), {got.position_rad[i], 0.0, 0, t});
    }
    fcs.poll(t);
  }
  EXPECT_EQ(check.allocations(), 0u);
  EXPECT_EQ(check.deallocations(), 0u);
  EXPECT_EQ(fcs.stats().rx_frames, 2000u * kSurfaces);
  EXPECT_TRUE(fcs.feedback(Surface::kStabilator).alive);
}

}  // namespace
}  // namespace midaas::hal
