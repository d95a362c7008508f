// The plant's aircraft config (plant_sim/aircraft): parse_aircraft_config, then the model built
// from it for its default configuration and condition.
#include "adapt/lti/state_space.hpp"
#include "plant_sim/aircraft/aircraft_config.hpp"
#include "plant_sim/aircraft/aircraft_model.hpp"
#include "tests/fuzz/input_targets.hpp"
#include "tests/fuzz/loader_verdict.hpp"

namespace midaas::test {
namespace {

constexpr const char* kSource = "aircraft.json";

std::string check_aircraft(const std::string& text) {
  auto config = plant::parse_aircraft_config(text, kSource);
  if (!config)
    return unclear_error(config.error(), kSource);
  // A config that parses must build or say why; what it builds is a valid model.
  auto model = plant::build_aircraft(*config, "", "");
  if (!model)
    return unclear_error(model.error(), kSource);
  if (Status s = lti::validate(model->continuous, kSource); !s)
    return "the built model fails validate: " + s.error().message;
  return "";
}

}  // namespace

std::string fuzz_aircraft_config(const std::uint8_t* data, std::size_t size) {
  return without_throwing(
      [&] { return check_aircraft(std::string(reinterpret_cast<const char*>(data), size)); });
}

}  // namespace midaas::test
