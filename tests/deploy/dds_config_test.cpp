// The packaged Cyclone DDS configuration (platform/deploy/etc/cyclonedds.xml, installed as
// /etc/midaas/cyclonedds.xml): Cyclone accepts it and a sensor sample goes from a publisher to a
// subscriber in a domain created with it; the same file with one misspelt element is refused,
// so the acceptance is Cyclone's validation, not a configuration it ignored.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "hal/dds/dds_link.hpp"

namespace midaas::hal::dds {
namespace {

std::string packaged_config() {
  std::ifstream file(MIDAAS_SOURCE_DIR "/platform/deploy/etc/cyclonedds.xml");
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

DdsLinkConfig config_with(std::string xml, std::uint32_t domain_offset) {
  DdsLinkConfig c;
  // A domain of this process's own, so parallel runs do not hear each other.
  c.domain_id = 10 + domain_offset + 2 * static_cast<std::uint32_t>(getpid() % 40);
  c.config_xml = std::move(xml);
  c.sensor_topic = "deploy_config_sensors";
  c.pilot_topic = "deploy_config_pilot";
  return c;
}

TEST(PackagedDdsConfig, CycloneAcceptsItAndASampleArrives) {
  const std::string xml = packaged_config();
  ASSERT_NE(xml.find("<CycloneDDS"), std::string::npos) << "cannot read the packaged config";
  const DdsLinkConfig c = config_with(xml, 0);
  auto sub = open_sensor_subscriber(c);
  ASSERT_TRUE(sub) << sub.error().message;
  auto pub = open_sensor_publisher(c);
  ASSERT_TRUE(pub) << pub.error().message;
  SensorSample s;
  s.sequence = 42;
  s.count = 3;
  SensorSample got;
  bool arrived = false;
  // Discovery takes a moment: publish every 5 ms for up to 5 s.
  for (int i = 0; i < 1000 && !arrived; ++i) {
    (*pub)->publish(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    arrived = (*sub)->latest(got) && got.sequence == 42;
  }
  EXPECT_TRUE(arrived);
}

TEST(PackagedDdsConfig, AMisspeltElementIsRefused) {
  std::string xml = packaged_config();
  const std::string element = "AllowMulticast>";
  for (auto at = xml.find(element); at != std::string::npos; at = xml.find(element, at + 2))
    xml.replace(at, element.size(), "AllowMultycast>");
  auto sub = open_sensor_subscriber(config_with(xml, 1));
  ASSERT_FALSE(sub);
  EXPECT_NE(sub.error().message.find("DDS domain"), std::string::npos) << sub.error().message;
}

}  // namespace
}  // namespace midaas::hal::dds
