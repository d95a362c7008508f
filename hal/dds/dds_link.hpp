#pragma once
// Sensor (and pilot) samples over Cyclone DDS: best-effort, keep-last-1 topics from the .idl in
// this folder; the adaptation status for a ground station on a reliable one. The subscriber's DDS
// listener thread copies each arriving sample into a wait-free slot; the loop's latest() only reads
// that slot (never calls into DDS).

#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "hal/api/sample_link.hpp"
#include "platform/core/result.hpp"

namespace midaas::hal::dds {

struct DdsLinkConfig {
  std::uint32_t domain_id = 0;
  std::string sensor_topic = "midaas_sensors";
  std::string pilot_topic = "midaas_pilot";
  std::string status_topic = "midaas_adaptation_status";
  // Cyclone DDS XML configuration for the domain; empty: CYCLONEDDS_URI / Cyclone's default.
  // loopback_config_xml() gives the loopback-only configuration tests use.
  std::string config_xml;
};

// A configuration restricted to the loopback interface (no traffic leaves the machine); unicast
// discovery to 127.0.0.1, multicast off.
std::string loopback_config_xml();

// Reads DdsLinkConfig keys present in a JSON section ("dds") over the defaults.
Result<DdsLinkConfig> dds_link_config_from_json(const nlohmann::json& section,
                                                const std::string& where);

// Each open_* creates its own participant on config.domain_id. Errors name the topic and the
// DDS call that failed.

Result<std::unique_ptr<SensorSink>> open_sensor_publisher(const DdsLinkConfig& config);
Result<std::unique_ptr<SensorSource>> open_sensor_subscriber(const DdsLinkConfig& config);
Result<std::unique_ptr<PilotSink>> open_pilot_publisher(const DdsLinkConfig& config);
Result<std::unique_ptr<PilotSource>> open_pilot_subscriber(const DdsLinkConfig& config);
Result<std::unique_ptr<AdaptationStatusSink>> open_status_publisher(const DdsLinkConfig& config);
// In order, every status once (a station that joins late first gets the last ones published);
// no stale-sequence check: a restarted flight computer counts from 1 again.
Result<std::unique_ptr<AdaptationStatusQueue>> open_status_subscriber(const DdsLinkConfig& config);

}  // namespace midaas::hal::dds
