#include <nlohmann/json.hpp>

#include "hal/dds/dds_link.hpp"

namespace midaas::hal::dds {

Result<DdsLinkConfig> dds_link_config_from_json(const nlohmann::json& section,
                                                const std::string& where) {
  DdsLinkConfig c;
  if (!section.is_object())
    return make_error(where, "must be an object");
  for (const auto& [key, v] : section.items()) {
    if (key == "domain_id") {
      // DDSI maps domain ids to UDP ports; 0..232 is the usable range.
      if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 232) {
        return make_error(where, "\"domain_id\" must be an integer in [0, 232]");
      }
      c.domain_id = v.get<std::uint32_t>();
    } else if (key == "sensor_topic" || key == "pilot_topic" || key == "status_topic") {
      if (!v.is_string() || v.get<std::string>().empty()) {
        return make_error(where, "\"" + key + "\" must be a non-empty string");
      }
      (key == "sensor_topic" ? c.sensor_topic
                             : (key == "pilot_topic" ? c.pilot_topic : c.status_topic)) =
          v.get<std::string>();
    } else if (key == "loopback_only") {
      if (!v.is_boolean())
        return make_error(where, "\"loopback_only\" must be true or false");
      if (v.get<bool>())
        c.config_xml = loopback_config_xml();
    } else if (key == "config_xml") {
      if (!v.is_string())
        return make_error(where, "\"config_xml\" must be a string");
      c.config_xml = v.get<std::string>();
    } else {
      return make_error(where, "unknown key \"" + key + "\"");
    }
  }
  return c;
}

}  // namespace midaas::hal::dds
