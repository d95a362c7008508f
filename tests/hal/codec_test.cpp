// Codec: the bit layout against frames packed by an independent script, round trips at the
// signal limits, saturation, and every malformed-frame kind rejected.
#include "hal/can/codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hal/can/frame_profile.hpp"

namespace midaas::hal::can {
namespace {

using Bytes = std::array<std::uint8_t, 8>;

// Expected bytes computed by a separate Python bit packer (Intel layout, CRC8H2F over the data id
// and bytes 0..6): stab 0.1 rad, aileron -0.0001 rad, rudder 0.8191 rad, throttle 0.5, counter 5.
TEST(Codec, CommandFrameLayoutKnownAnswer) {
  CommandPayload c;
  c.position_rad = {0.1, -0.0001, 0.8191};
  c.throttle = 0.5;
  c.counter = 5;
  const CanFrame f = encode_command(c);
  EXPECT_EQ(f.id, 0x100u);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_FALSE(f.error || f.extended || f.remote);
  EXPECT_EQ(f.data, (Bytes{0xE8, 0xC3, 0xFF, 0xFF, 0xFF, 0xD1, 0x57, 0x0F}));
}

// Feedback of node 2 (aileron, 0x182): -0.25 rad, 1.5 rad/s, status 0x05, echo 9, counter 12.
TEST(Codec, FeedbackFrameLayoutKnownAnswer) {
  FeedbackPayload fb;
  fb.surface = Surface::kAileron;
  fb.position_rad = -0.25;
  fb.rate_rad_s = 1.5;
  fb.status = 0x05;
  fb.command_echo = 9;
  fb.counter = 12;
  const CanFrame f = encode_feedback(fb);
  EXPECT_EQ(f.id, 0x182u);
  EXPECT_EQ(f.data, (Bytes{0x3C, 0xF6, 0xDC, 0x05, 0x05, 0x09, 0xC0, 0x95}));
}

TEST(Codec, CommandRoundTripAtLimits) {
  const double max = 8191 * profile::kCmdPositionScale;
  const double min = -8192 * profile::kCmdPositionScale;
  for (double v : {min, -0.5, -1e-4, 0.0, 1e-4, 0.3333, max}) {
    for (std::uint8_t counter : {std::uint8_t{0}, std::uint8_t{7}, std::uint8_t{15}}) {
      CommandPayload c;
      c.position_rad = {v, -v > max ? max : -v, v / 2};
      c.throttle = 0.777;
      c.counter = counter;
      CommandPayload out;
      ASSERT_EQ(decode_command(encode_command(c), out), DecodeError::kNone);
      for (std::size_t i = 0; i < kSurfaces; ++i) {
        EXPECT_DOUBLE_EQ(out.position_rad[i], quantize_command_position(c.position_rad[i]));
        EXPECT_NEAR(out.position_rad[i], c.position_rad[i], 0.5e-4 + 1e-12);
      }
      EXPECT_NEAR(out.throttle, 0.777, 1e-12);
      EXPECT_EQ(out.counter, counter);
    }
  }
}

TEST(Codec, CommandSaturatesAndNeutralisesNaN) {
  CommandPayload c;
  c.position_rad = {5.0, -5.0, std::numeric_limits<double>::quiet_NaN()};
  c.throttle = 3.0;
  CommandPayload out;
  ASSERT_EQ(decode_command(encode_command(c), out), DecodeError::kNone);
  EXPECT_DOUBLE_EQ(out.position_rad[0], 8191 * 1e-4);
  EXPECT_DOUBLE_EQ(out.position_rad[1], -8192 * 1e-4);
  EXPECT_DOUBLE_EQ(out.position_rad[2], 0.0);
  EXPECT_DOUBLE_EQ(out.throttle, 1.0);
  c.throttle = -1.0;
  ASSERT_EQ(decode_command(encode_command(c), out), DecodeError::kNone);
  EXPECT_DOUBLE_EQ(out.throttle, 0.0);
}

TEST(Codec, FeedbackRoundTripAtLimits) {
  for (Surface s : {Surface::kStabilator, Surface::kAileron, Surface::kRudder}) {
    for (double pos : {-3.2768, -1.0, 0.0, 0.0001, 3.2767}) {
      FeedbackPayload fb;
      fb.surface = s;
      fb.position_rad = pos;
      fb.rate_rad_s = -pos * 10;  // spans +-32.767 rad/s
      fb.status = 0x1F;
      fb.command_echo = 15;
      fb.commands_missed = 15;
      fb.counter = 3;
      FeedbackPayload out;
      ASSERT_EQ(decode_feedback(encode_feedback(fb), out), DecodeError::kNone);
      EXPECT_EQ(out.surface, s);
      EXPECT_NEAR(out.position_rad, pos, 0.5e-4 + 1e-12);
      const double rate = std::clamp(-pos * 10, -32.768, 32.767);
      EXPECT_NEAR(out.rate_rad_s, rate, 0.5e-3 + 1e-12);
      EXPECT_EQ(out.status, 0x1F);
      EXPECT_EQ(out.command_echo, 15);
      EXPECT_EQ(out.commands_missed, 15);
      EXPECT_EQ(out.counter, 3);
    }
  }
}

TEST(Codec, HeartbeatRoundTrip) {
  for (std::uint8_t node : {std::uint8_t{1}, std::uint8_t{3}, std::uint8_t{0x10}}) {
    HeartbeatPayload hb{node, NodeState::kFault, 9};
    const CanFrame f = encode_heartbeat(hb);
    EXPECT_EQ(f.id, 0x700u + node);
    HeartbeatPayload out;
    ASSERT_EQ(decode_heartbeat(f, out), DecodeError::kNone);
    EXPECT_EQ(out.node, node);
    EXPECT_EQ(out.state, NodeState::kFault);
    EXPECT_EQ(out.counter, 9);
  }
}

TEST(Codec, ClassifiesByIdentifier) {
  CanFrame f;
  f.id = 0x100;
  EXPECT_EQ(classify(f), FrameKind::kCommand);
  f.id = 0x181;
  EXPECT_EQ(classify(f), FrameKind::kFeedback);
  f.id = 0x183;
  EXPECT_EQ(classify(f), FrameKind::kFeedback);
  f.id = 0x180;
  EXPECT_EQ(classify(f), FrameKind::kUnknown);
  f.id = 0x184;
  EXPECT_EQ(classify(f), FrameKind::kUnknown);
  f.id = 0x702;
  EXPECT_EQ(classify(f), FrameKind::kHeartbeat);
  f.id = 0x710;
  EXPECT_EQ(classify(f), FrameKind::kHeartbeat);
  f.id = 0x100;
  f.extended = true;
  EXPECT_EQ(classify(f), FrameKind::kUnknown);
  f.extended = false;
  f.error = true;
  EXPECT_EQ(classify(f), FrameKind::kError);
}

class Malformed : public ::testing::Test {
 protected:
  CanFrame good() {
    CommandPayload c;
    c.position_rad = {0.1, 0.2, -0.3};
    c.throttle = 0.4;
    c.counter = 2;
    return encode_command(c);
  }
  CommandPayload out;
  void SetUp() override { out.throttle = -42.0; }  // a sentinel decode must leave untouched
};

TEST_F(Malformed, WrongDlcRejected) {
  for (std::uint8_t dlc : {0, 1, 7}) {
    CanFrame f = good();
    f.dlc = dlc;
    EXPECT_EQ(decode_command(f, out), DecodeError::kDlc) << int(dlc);
  }
  EXPECT_EQ(out.throttle, -42.0);
}

TEST_F(Malformed, EverySingleBitFlipFailsTheCrc) {
  for (unsigned bit = 0; bit < 64; ++bit) {
    CanFrame f = good();
    f.data[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    EXPECT_EQ(decode_command(f, out), DecodeError::kCrc) << "bit " << bit;
  }
  EXPECT_EQ(out.throttle, -42.0);
}

TEST_F(Malformed, FrameMovedToAnotherIdentifierFailsTheCrc) {
  FeedbackPayload fb;
  fb.surface = Surface::kStabilator;
  fb.position_rad = 0.2;
  CanFrame f = encode_feedback(fb);
  f.id = profile::feedback_id(Surface::kRudder);  // data id is in the CRC
  FeedbackPayload o;
  EXPECT_EQ(decode_feedback(f, o), DecodeError::kCrc);
}

TEST_F(Malformed, UnknownOrForeignIdentifierRejected) {
  CanFrame f = good();
  FeedbackPayload fb;
  EXPECT_EQ(decode_feedback(f, fb), DecodeError::kUnknownId);  // a command is not feedback
  f.extended = true;
  EXPECT_EQ(decode_command(f, out), DecodeError::kUnknownId);
  f = good();
  f.remote = true;
  EXPECT_EQ(decode_command(f, out), DecodeError::kUnknownId);
  EXPECT_EQ(out.throttle, -42.0);
}

TEST_F(Malformed, HeartbeatWithMismatchedNodeOrBadStateRejected) {
  HeartbeatPayload hb{2, NodeState::kOperational, 0};
  CanFrame f = encode_heartbeat(hb);
  f.id = 0x701;  // node 2's heartbeat presented as node 1's: the data id in the CRC catches it
  HeartbeatPayload o;
  EXPECT_EQ(decode_heartbeat(f, o), DecodeError::kCrc);
  hb.state = static_cast<NodeState>(7);
  EXPECT_EQ(decode_heartbeat(encode_heartbeat(hb), o), DecodeError::kUnknownId);
}

}  // namespace
}  // namespace midaas::hal::can
