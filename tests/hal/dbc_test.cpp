// hal/can/midaas.dbc against the codec: every profile frame is described, the layouts agree bit
// for bit (frames encoded by the codec decode with the .dbc to the same physical values), and
// the .dbc ranges are the codec's saturation limits. The .dbc is read by an independent parser.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "hal/can/codec.hpp"
#include "hal/can/frame_profile.hpp"
#include "tests/hal/support/dbc_reader.hpp"

namespace midaas::hal::can {
namespace {

using test::Dbc;

Dbc load() {
  auto dbc = test::read_dbc(MIDAAS_SOURCE_DIR "/hal/can/midaas.dbc");
  if (!dbc)
    ADD_FAILURE() << dbc.error().message;
  return dbc ? *dbc : Dbc{};
}

TEST(Dbc, DescribesEveryProfileFrame) {
  const Dbc dbc = load();
  std::set<std::uint32_t> ids = {profile::kCommandId,
                                 profile::kHeartbeatIdBase + profile::kFlightComputerNode};
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    ids.insert(profile::feedback_id(surface_at(i)));
    ids.insert(profile::heartbeat_id(surface_at(i)));
  }
  EXPECT_EQ(dbc.messages.size(), ids.size());
  for (std::uint32_t id : ids) {
    const auto* m = dbc.message(id);
    ASSERT_NE(m, nullptr) << std::hex << id;
    EXPECT_EQ(m->dlc, profile::kDlc);
    const auto* crc = m->signal("Crc");
    const auto* counter = m->signal("AliveCounter");
    ASSERT_TRUE(crc && counter) << m->name;
    EXPECT_EQ(crc->start, profile::kCrcBit);
    EXPECT_EQ(crc->length, 8u);
    EXPECT_EQ(counter->start, profile::kCounterBit);
    EXPECT_EQ(counter->length, profile::kCounterBits);
  }
  EXPECT_EQ(dbc.nodes, (std::vector<std::string>{"FCS", "STAB_ECU", "AIL_ECU", "RUD_ECU"}));
}

TEST(Dbc, SignalsDoNotOverlap) {
  for (const auto& m : load().messages) {
    std::uint64_t used = 0;
    for (const auto& s : m.signals) {
      const std::uint64_t mask = (s.length == 64 ? ~0ull : ((1ull << s.length) - 1)) << s.start;
      EXPECT_EQ(used & mask, 0u) << m.name << "." << s.name;
      used |= mask;
    }
  }
}

TEST(Dbc, CodecFramesDecodeToTheSameValues) {
  const Dbc dbc = load();
  std::mt19937_64 rng(20130813);
  std::uniform_real_distribution<double> pos(-0.9, 0.9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> byte(0, 255);
  const char* cmd_names[kSurfaces] = {"StabilatorCmd", "AileronCmd", "RudderCmd"};
  for (int trial = 0; trial < 2000; ++trial) {
    CommandPayload c;
    for (auto& p : c.position_rad)
      p = pos(rng);
    c.throttle = unit(rng) * 1.1;
    c.counter = static_cast<std::uint8_t>(trial & 0xF);
    const CanFrame f = encode_command(c);
    CommandPayload back;
    ASSERT_EQ(decode_command(f, back), DecodeError::kNone);
    const auto v = test::dbc_decode(*dbc.message(f.id), f);
    for (std::size_t i = 0; i < kSurfaces; ++i) {
      EXPECT_NEAR(v.at(cmd_names[i]), back.position_rad[i], 1e-12);
    }
    EXPECT_NEAR(v.at("ThrottleCmd"), back.throttle, 1e-12);
    EXPECT_EQ(v.at("AliveCounter"), c.counter);
    EXPECT_EQ(v.at("Crc"), f.data[7]);

    FeedbackPayload fb;
    fb.surface = surface_at(static_cast<std::size_t>(trial) % kSurfaces);
    fb.position_rad = pos(rng) * 3.5;
    fb.rate_rad_s = pos(rng) * 40;
    fb.status = static_cast<std::uint8_t>(byte(rng) & 0x1F);
    fb.command_echo = static_cast<std::uint8_t>(byte(rng) & 0xF);
    fb.commands_missed = static_cast<std::uint8_t>(byte(rng) & 0xF);
    fb.counter = static_cast<std::uint8_t>(byte(rng) & 0xF);
    const CanFrame g = encode_feedback(fb);
    FeedbackPayload fback;
    ASSERT_EQ(decode_feedback(g, fback), DecodeError::kNone);
    const auto w = test::dbc_decode(*dbc.message(g.id), g);
    EXPECT_NEAR(w.at("Position"), fback.position_rad, 1e-12);
    EXPECT_NEAR(w.at("Rate"), fback.rate_rad_s, 1e-12);
    EXPECT_EQ(w.at("Engaged"), (fb.status & actuator_status::kEngaged) ? 1 : 0);
    EXPECT_EQ(w.at("PositionLimited"), (fb.status & actuator_status::kPositionLimited) ? 1 : 0);
    EXPECT_EQ(w.at("RateLimited"), (fb.status & actuator_status::kRateLimited) ? 1 : 0);
    EXPECT_EQ(w.at("Fault"), (fb.status & actuator_status::kFault) ? 1 : 0);
    EXPECT_EQ(w.at("CommandTimeout"), (fb.status & actuator_status::kCommandTimeout) ? 1 : 0);
    EXPECT_EQ(w.at("CommandEcho"), fb.command_echo);
    EXPECT_EQ(w.at("CommandsMissed"), fb.commands_missed);
    EXPECT_EQ(w.at("AliveCounter"), fb.counter);
  }
  HeartbeatPayload hb{2, NodeState::kOperational, 11};
  const CanFrame h = encode_heartbeat(hb);
  const auto v = test::dbc_decode(*dbc.message(h.id), h);
  EXPECT_EQ(v.at("NodeState"), 1);
  EXPECT_EQ(v.at("NodeId"), 2);
  EXPECT_EQ(v.at("AliveCounter"), 11);
}

TEST(Dbc, RangesAreTheCodecSaturationLimits) {
  const Dbc dbc = load();
  const auto* cmd = dbc.message(profile::kCommandId);
  CommandPayload hi;
  hi.position_rad = {9, 9, 9};
  hi.throttle = 9;
  CommandPayload lo;
  lo.position_rad = {-9, -9, -9};
  lo.throttle = -9;
  const auto vh = test::dbc_decode(*cmd, encode_command(hi));
  const auto vl = test::dbc_decode(*cmd, encode_command(lo));
  for (const char* n : {"StabilatorCmd", "AileronCmd", "RudderCmd", "ThrottleCmd"}) {
    EXPECT_NEAR(vh.at(n), cmd->signal(n)->maximum, 1e-12) << n;
    EXPECT_NEAR(vl.at(n), cmd->signal(n)->minimum, 1e-12) << n;
  }
  const auto* fbm = dbc.message(profile::feedback_id(Surface::kRudder));
  FeedbackPayload fh;
  fh.surface = Surface::kRudder;
  fh.position_rad = 99;
  fh.rate_rad_s = 999;
  const auto vf = test::dbc_decode(*fbm, encode_feedback(fh));
  EXPECT_NEAR(vf.at("Position"), fbm->signal("Position")->maximum, 1e-12);
  EXPECT_NEAR(vf.at("Rate"), fbm->signal("Rate")->maximum, 1e-12);
}

TEST(Dbc, CandumpLogLinesParse) {
  CanFrame f;
  ASSERT_TRUE(test::parse_candump_line("(1700000000.123456) vcan0 100#E8C3FFFFFFD1570F", f));
  EXPECT_EQ(f.id, 0x100u);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data[7], 0x0F);
  EXPECT_EQ(f.timestamp_ns, 1700000000123456000);
  CommandPayload c;
  EXPECT_EQ(decode_command(f, c), DecodeError::kNone);
  ASSERT_TRUE(test::parse_candump_line("(1.000001) vcan0 20000040#0000000000000000", f));
  EXPECT_TRUE(f.error);
  EXPECT_EQ(f.id, 0x40u);
  EXPECT_FALSE(test::parse_candump_line("garbage", f));
}

}  // namespace
}  // namespace midaas::hal::can
