// Sensor and pilot samples over Cyclone DDS on the loopback-only configuration, each test on its
// own domain id (derived from the process id) so parallel runs do not hear each other: values
// and validity bits arrive bit-exact, the newest sample wins, stale sequences are rejected,
// latest() does not allocate, and a second process echoes samples over lo: every one comes back,
// in order and intact, stamped between its publication and its return (one-way latency printed).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "hal/dds/dds_link.hpp"
#include "platform/testing/allocation_counter.hpp"

namespace midaas::hal::dds {
namespace {

std::int64_t mono_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

DdsLinkConfig private_config(const std::string& topic) {
  DdsLinkConfig c;
  c.domain_id = 100 + static_cast<std::uint32_t>(getpid() % 120);
  c.config_xml = loopback_config_xml();
  c.sensor_topic = topic + "_sensors";
  c.pilot_topic = topic + "_pilot";
  c.status_topic = topic + "_status";
  return c;
}

SensorSample make_sample(std::uint64_t seq) {
  SensorSample s;
  s.sequence = seq;
  s.publish_time_ns = mono_ns();
  s.count = 81;
  for (std::size_t i = 0; i < s.count; ++i) {
    s.values[i] = 1e-3 * static_cast<double>(i) - 0.04 + static_cast<double>(seq);
    s.valid[i] = (i % 7) != 3;
  }
  return s;
}

// Publishes `s` every 5 ms until the source shows its sequence (discovery takes a moment).
template <class Sink, class Source, class Sample>
bool deliver(Sink& sink, Source& source, const Sample& s, Sample& got) {
  const std::int64_t end = mono_ns() + 5'000'000'000;
  while (mono_ns() < end) {
    sink.publish(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (source.latest(got) && got.sequence == s.sequence)
      return true;
  }
  return false;
}

TEST(DdsLink, SensorSampleArrivesBitExact) {
  const auto c = private_config("exact");
  auto sub = open_sensor_subscriber(c);
  ASSERT_TRUE(sub) << sub.error().message;
  auto pub = open_sensor_publisher(c);
  ASSERT_TRUE(pub) << pub.error().message;
  SensorSample got;
  EXPECT_FALSE((*sub)->latest(got));  // nothing yet
  const SensorSample s = make_sample(7);
  ASSERT_TRUE(deliver(**pub, **sub, s, got));
  EXPECT_EQ(got.count, 81u);
  EXPECT_EQ(got.publish_time_ns, s.publish_time_ns);
  for (std::size_t i = 0; i < kMaxSensors; ++i) {
    EXPECT_EQ(got.values[i], s.values[i]) << i;
    EXPECT_EQ(got.valid[i], s.valid[i]) << i;
  }
  EXPECT_GE((*sub)->stats().received, 1u);
  EXPECT_GE((*pub)->stats().published, 1u);
}

TEST(DdsLink, NewestWinsAndStaleSequencesAreRejected) {
  const auto c = private_config("stale");
  auto sub = open_sensor_subscriber(c);
  auto pub = open_sensor_publisher(c);
  ASSERT_TRUE(sub && pub);
  SensorSample got;
  ASSERT_TRUE(deliver(**pub, **sub, make_sample(50), got));
  const auto rejected = (*sub)->stats().rejected;
  // Older: a reordered or duplicated datagram. Wait for the reader thread to take it before
  // publishing more (keep-last-1 would otherwise let 51 replace it unseen).
  (*pub)->publish(make_sample(40));
  std::int64_t end = mono_ns() + 2'000'000'000;
  while (mono_ns() < end && (*sub)->stats().rejected == rejected) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ((*sub)->stats().rejected, rejected + 1);
  ASSERT_TRUE((*sub)->latest(got));
  EXPECT_EQ(got.sequence, 50u);  // the stale sample never reached the slot
  (*pub)->publish(make_sample(51));
  end = mono_ns() + 2'000'000'000;
  while (mono_ns() < end && !((*sub)->latest(got) && got.sequence == 51)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(got.sequence, 51u);
  EXPECT_EQ((*sub)->stats().last_sequence, 51u);
}

TEST(DdsLink, LatestDoesNotAllocate) {
  const auto c = private_config("alloc");
  auto sub = open_sensor_subscriber(c);
  auto pub = open_sensor_publisher(c);
  ASSERT_TRUE(sub && pub);
  SensorSample got;
  ASSERT_TRUE(deliver(**pub, **sub, make_sample(1), got));
  platform::ScopedAllocationCheck check;
  for (int i = 0; i < 1000; ++i)
    (*sub)->latest(got);
  EXPECT_EQ(check.allocations(), 0u);
}

TEST(DdsLink, PilotCommandRoundTrip) {
  const auto c = private_config("pilot");
  auto sub = open_pilot_subscriber(c);
  auto pub = open_pilot_publisher(c);
  ASSERT_TRUE(sub && pub);
  PilotCommand p{3, mono_ns(), 0.25, -0.5, 0.125, 0.75};
  PilotCommand got;
  ASSERT_TRUE(deliver(**pub, **sub, p, got));
  EXPECT_EQ(got.stick_pitch, 0.25);
  EXPECT_EQ(got.stick_roll, -0.5);
  EXPECT_EQ(got.pedal, 0.125);
  EXPECT_EQ(got.throttle, 0.75);
}

TEST(DdsLink, AdaptationStatusesReachAStationThatJoinsLateInOrderOnce) {
  const auto c = private_config("status");
  auto pub = open_status_publisher(c);
  ASSERT_TRUE(pub) << pub.error().message;
  AdaptationStatus s;
  s.sequence = 4;
  s.kind = AdaptationStatus::Kind::adopt;
  s.cycle = 2;
  s.gain_version = 9;
  s.mode_count = 3;
  s.mode_hz = {5.58, 8.01, 9.79};
  s.target_count = 1;
  s.target_hz[0] = 8.01;
  s.target_damping[0] = 0.0231;
  s.target_status[0] = AdaptationStatus::TargetStatus::best_safe;
  s.stage_count = 1;
  std::snprintf(s.stage_name[0].data(), s.stage_name[0].size(), "ssid");
  s.stage_seconds[0] = 0.146;
  std::snprintf(s.text.data(), s.text.size(), "no check failed");
  ASSERT_TRUE((*pub)->publish(s));  // before any station listens
  AdaptationStatus rollback;
  rollback.sequence = 5;
  rollback.kind = AdaptationStatus::Kind::rollback;
  ASSERT_TRUE((*pub)->publish(rollback));  // in the same instant: a newest-value slot drops s
  // Transient-local, in order: the station that joins afterwards is handed both, oldest first.
  auto sub = open_status_subscriber(c);
  ASSERT_TRUE(sub) << sub.error().message;
  const auto take = [&](AdaptationStatus& out) {
    const std::int64_t end = mono_ns() + 5'000'000'000;
    while (!(*sub)->next(out)) {
      if (mono_ns() > end)
        return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  };
  AdaptationStatus got;
  ASSERT_TRUE(take(got));
  ASSERT_EQ(got.sequence, 4u);
  EXPECT_EQ(got.kind, AdaptationStatus::Kind::adopt);
  EXPECT_EQ(got.gain_version, 9u);
  EXPECT_EQ(got.mode_count, 3u);
  EXPECT_EQ(got.mode_hz[2], 9.79);
  EXPECT_EQ(got.target_status[0], AdaptationStatus::TargetStatus::best_safe);
  EXPECT_EQ(got.target_damping[0], 0.0231);
  EXPECT_STREQ(got.stage_name[0].data(), "ssid");
  EXPECT_STREQ(got.text.data(), "no check failed");
  ASSERT_TRUE(take(got));
  EXPECT_EQ(got.sequence, 5u);
  EXPECT_EQ(got.kind, AdaptationStatus::Kind::rollback);
  // A restarted flight computer counts from 1 again: still heard.
  AdaptationStatus restarted;
  restarted.sequence = 1;
  ASSERT_TRUE((*pub)->publish(restarted));
  ASSERT_TRUE(take(got));
  EXPECT_EQ(got.sequence, 1u);
  EXPECT_EQ((*sub)->stats().rejected, 0u);
}

TEST(DdsLink, BadConfigurationIsReportedNotFatal) {
  DdsLinkConfig c = private_config("badxml");
  c.domain_id = 233 + static_cast<std::uint32_t>(getpid() % 10);  // outside the port mapping
  c.config_xml = "<CycloneDDS><Domain><General><NoSuchElement/></General></Domain></CycloneDDS>";
  auto sub = open_sensor_subscriber(c);
  ASSERT_FALSE(sub);
  EXPECT_NE(sub.error().message.find("DDS domain"), std::string::npos) << sub.error().message;
}

TEST(DdsLink, SecondProcessOverLoopbackOneWayLatency) {
  const auto c = private_config("echo");
  DdsLinkConfig ping = c;
  ping.sensor_topic = "echo_ping";
  DdsLinkConfig pong = c;
  pong.sensor_topic = "echo_pong";
  const std::string domain = std::to_string(c.domain_id);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    execl(MIDAAS_BINARY_DIR "/tests/midaas_dds_echo", "midaas_dds_echo", domain.c_str(), "echo",
          "20", static_cast<char*>(nullptr));
    _exit(127);
  }
  struct Reap {
    pid_t pid;
    ~Reap() {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
    }
  } reap{child};
  auto pub = open_sensor_publisher(ping);
  auto sub = open_sensor_subscriber(pong);
  ASSERT_TRUE(pub && sub);
  // Warm up with fresh sequences until the echo answers: both directions must be discovered,
  // and the echo answers each sequence once.
  SensorSample got;
  std::uint64_t seq = 0;
  const std::int64_t warm_end = mono_ns() + 10'000'000'000;
  bool echoed = false;
  while (!echoed && mono_ns() < warm_end) {
    (*pub)->publish(make_sample(++seq));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    echoed = (*sub)->latest(got);
  }
  ASSERT_TRUE(echoed) << "no echo within 10 s";
  // What the link controls, not the host's latency (a shared VM stalls): every sample comes back,
  // never one older than the last seen nor one not yet sent, with its content intact, and the
  // echo's receive stamp (the same CLOCK_MONOTONIC) lies between our publication and our read.
  constexpr int kSamples = 200;
  std::vector<double> one_way_us;
  std::vector<double> rtt_us;
  std::uint64_t last_seen = got.sequence;
  for (int i = 0; i < kSamples; ++i) {
    const SensorSample s = make_sample(++seq);
    (*pub)->publish(s);
    // 2 s: a stall of the host delays a sample on lo, it does not lose it.
    const std::int64_t end = mono_ns() + 2'000'000'000;
    bool back = false;
    while (!back && mono_ns() < end) {
      if ((*sub)->latest(got)) {
        ASSERT_GE(got.sequence, last_seen) << "an older sample after a newer one";
        ASSERT_LE(got.sequence, s.sequence) << "the echo of a sample not yet sent";
        last_seen = got.sequence;
        back = got.sequence == s.sequence;
      }
    }
    const std::int64_t read_ns = mono_ns();
    ASSERT_TRUE(back) << "sample " << s.sequence << " did not come back within 2 s";
    ASSERT_EQ(got.count, s.count);
    EXPECT_EQ(got.publish_time_ns, s.publish_time_ns);
    EXPECT_EQ(got.valid, s.valid);
    for (std::size_t j = 0; j < s.count; ++j) {
      ASSERT_EQ(got.values[j], s.values[j]) << "sample " << s.sequence << " channel " << j;
    }
    const double echo_ns = got.values[kMaxSensors - 1];
    EXPECT_GT(echo_ns, static_cast<double>(s.publish_time_ns)) << "sample " << s.sequence;
    EXPECT_LT(echo_ns, static_cast<double>(read_ns)) << "sample " << s.sequence;
    rtt_us.push_back(static_cast<double>(read_ns - s.publish_time_ns) / 1e3);
    one_way_us.push_back((echo_ns - static_cast<double>(s.publish_time_ns)) / 1e3);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::sort(one_way_us.begin(), one_way_us.end());
  std::sort(rtt_us.begin(), rtt_us.end());
  const double p50 = one_way_us[one_way_us.size() / 2];
  const double p99 = one_way_us[one_way_us.size() * 99 / 100];
  std::printf(
      "DDS one-way over lo (1 KB sensor sample, %zu samples): p50 %.0f us, p99 %.0f us, max %.0f "
      "us; round trip p50 %.0f us\n",
      one_way_us.size(), p50, p99, one_way_us.back(), rtt_us[rtt_us.size() / 2]);
  RecordProperty("one_way_p50_us", std::to_string(p50));
}

}  // namespace
}  // namespace midaas::hal::dds
