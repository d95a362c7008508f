// Scenario files: the shipped examples parse and run; bad files give clear errors; timed events
// happen at their time; a condition event flies a named condition or one of its own (q-bar).
#include <gtest/gtest.h>

#include "plant_sim/aircraft/reference_aircraft.hpp"
#include "plant_sim/sim/scenario.hpp"

namespace midaas::plant {
namespace {

std::string scenario_file(const std::string& name) {
  return std::string(MIDAAS_SOURCE_DIR) + "/plant_sim/scenarios/" + name;
}

std::string error_of(const std::string& text) {
  auto s = parse_scenario(text, "run.json");
  EXPECT_FALSE(s.ok()) << text;
  return s.ok() ? std::string() : s.error().message;
}

TEST(PlantScenario, ShippedScenariosParse) {
  for (const char* f : {"identification.json", "faults_and_stores_release.json"}) {
    auto s = load_scenario(scenario_file(f));
    ASSERT_TRUE(s.ok()) << s.error().message;
  }
}

TEST(PlantScenario, BadScenariosGiveClearErrors) {
  EXPECT_NE(error_of("{\n \"seed\": 1,\n \"pilot\": [\n}").find("run.json:4:"), std::string::npos);
  EXPECT_EQ(error_of("{\"sed\": 1}"), "run.json: sed: unknown field");
  EXPECT_EQ(error_of("{\"events\": [{\"time_s\": 1, \"type\": \"freeze_surface\", \"surface\": "
                     "\"flap\"}]}"),
            "run.json: events[0].surface: unknown surface \"flap\" (stabilator, aileron, rudder)");
  EXPECT_NE(error_of("{\"events\": [{\"time_s\": 1, \"type\": \"explode\"}]}")
                .find("events[0].type: unknown event \"explode\""),
            std::string::npos);
  EXPECT_NE(error_of("{\"pilot\": [{\"type\": \"doublet\", \"axis\": \"pitch\"}]}")
                .find("pilot[0].amplitude_rad: missing"),
            std::string::npos);
  EXPECT_NE(error_of("{\"rate_hz\": 5}").find("rate_hz: must be in [10, 10000], got 5"),
            std::string::npos);
  EXPECT_NE(error_of("{\"damage\": \"left:2\"}").find("damage: expected none, left:LOSS"),
            std::string::npos);
  EXPECT_NE(error_of("{\"events\": [{\"time_s\": 1, \"type\": \"sensor_bias\", \"channel\": "
                     "\"cg_q\"}]}")
                .find("events[0].value: missing"),
            std::string::npos);
  // Channel names are checked against the aircraft when the run is set up.
  auto s = parse_scenario(
      "{\"events\": [{\"time_s\": 1, \"type\": \"sensor_nan\", \"channel\": \"cg_zz\"}]}",
      "run.json");
  ASSERT_TRUE(s.ok());
  auto r = ScenarioRunner::create(reference_aircraft_config(), *s);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("run.json: events[0].channel: no sensor channel \"cg_zz\""),
            std::string::npos)
      << r.error().message;
}

TEST(PlantScenario, EventsHappenAtTheirTime) {
  auto s = load_scenario(scenario_file("faults_and_stores_release.json"));
  ASSERT_TRUE(s.ok()) << s.error().message;
  auto r = ScenarioRunner::create(reference_aircraft_config(), *s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const int az = r->simulator().model().output_index("wingtip_l_az");
  double stuck = 0;
  for (int k = 0; k < 2250; ++k) {  // 9 s
    const double t = r->simulator().time();
    const SensorFrame& f = r->step({});
    const auto& sim = r->simulator();
    EXPECT_EQ(sim.surface(Surface::aileron).frozen, t >= 4.0 - 1e-9);
    if (t >= 5.0 - 1e-9 && stuck == 0) {
      stuck = f.values(az);
    }
    if (t >= 5.0) {
      EXPECT_EQ(f.values(az), stuck);
    }
    const std::string expected = t < 6.0 - 1e-9 ? "full-stores" : "asymmetric-store";
    EXPECT_EQ(sim.model().configuration, expected);
    EXPECT_EQ(sim.model().damage.wing, t < 8.0 - 1e-9 ? DamagedWing::none : DamagedWing::left);
  }
}

TEST(PlantScenario, ABiasEventOffsetsItsChannelUntilRestored) {
  const std::string text =
      "{\"events\": [{\"time_s\": 0.4, \"type\": \"sensor_bias\", \"channel\": \"cg_q\", "
      "\"value\": 0.03}, {\"time_s\": 0.8, \"type\": \"sensor_restore\", \"channel\": "
      "\"cg_q\"}]}";
  auto biased = parse_scenario(text, "run.json");
  ASSERT_TRUE(biased.ok()) << biased.error().message;
  auto a = ScenarioRunner::create(reference_aircraft_config(), *biased);
  auto b = ScenarioRunner::create(reference_aircraft_config(), *parse_scenario("{}", "none"));
  ASSERT_TRUE(a.ok() && b.ok());
  const int q = a->simulator().model().output_index("cg_q");
  for (int k = 0; k < 300; ++k) {  // 1.2 s
    const double t = a->simulator().time();
    const double offset = a->step({}).values(q) - b->step({}).values(q);
    EXPECT_NEAR(offset, t >= 0.4 - 1e-9 && t < 0.8 - 1e-9 ? 0.03 : 0.0, 1e-12) << t;
  }
}

TEST(PlantScenario, ConditionEventsSwitchToNamedOrOwnFlightConditions) {
  auto s = parse_scenario(
      "{\"events\": [{\"time_s\": 0.1, \"type\": \"condition\", \"condition\": \"high-q\"},"
      " {\"time_s\": 0.2, \"type\": \"condition\", \"altitude_m\": 0, \"mach\": 0.97}]}",
      "run.json");
  ASSERT_TRUE(s.ok()) << s.error().message;
  auto r = ScenarioRunner::create(reference_aircraft_config(), *s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  // The own condition is the aircraft's model at that altitude and Mach: the same poles as a
  // config that names it.
  AircraftConfig with = reference_aircraft_config();
  with.conditions.push_back({"sea level M 0.97", "", 0.0, 0.97});
  auto expected = build_aircraft(with, "", "sea level M 0.97");
  ASSERT_TRUE(expected.ok()) << expected.error().message;
  for (int k = 0; k < 75; ++k) {  // 0.3 s at 250 Hz
    const double t = r->simulator().time();
    r->step({});
    const AircraftModel& m = r->simulator().model();
    if (t < 0.1 - 1e-9) {
      EXPECT_EQ(m.condition, "ref");
    } else if (t < 0.2 - 1e-9) {
      EXPECT_EQ(m.condition, "high-q");
    } else {
      EXPECT_EQ(m.condition, "0 m M 0.970 (events[1])");
      ASSERT_EQ(m.modes.size(), expected->modes.size());
      for (std::size_t i = 0; i < m.modes.size(); ++i)
        EXPECT_NEAR(std::abs(m.modes[i].pole - expected->modes[i].pole), 0.0, 1e-9) << i;
    }
  }
  // Beyond flutter: the store-pitch mode of the own condition is unstable (plant_sim docs).
  bool unstable = false;
  for (const auto& mode : expected->modes)
    unstable = unstable || mode.pole.real() > 0.0;
  EXPECT_TRUE(unstable);
  EXPECT_NE(error_of("{\"events\": [{\"time_s\": 1, \"type\": \"condition\", \"mach\": 0.9}]}")
                .find("events[0].altitude_m: missing"),
            std::string::npos);
  EXPECT_NE(error_of("{\"events\": [{\"time_s\": 1, \"type\": \"condition\", "
                     "\"altitude_m\": 0, \"mach\": 3}]}")
                .find("events[0].mach: must be in [0.05, 2]"),
            std::string::npos);
  auto unknown = parse_scenario(
      "{\"events\": [{\"time_s\": 1, \"type\": \"condition\", \"condition\": \"orbit\"}]}",
      "run.json");
  ASSERT_TRUE(unknown.ok());
  auto bad = ScenarioRunner::create(reference_aircraft_config(), *unknown);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("events[0]"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace midaas::plant
