// The config file: the shipped fcs.json parses; a missing key keeps its default; a wrong type or
// an impossible value is an error naming the file and the key.
#include <gtest/gtest.h>

#include "fcs/config/fcs_config.hpp"

namespace midaas::fcs {
namespace {

TEST(FcsConfig, ShippedFileLoads) {
  const auto c = load_fcs_config(MIDAAS_SOURCE_DIR "/fcs/config/fcs.json");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_DOUBLE_EQ(c->loop.period_s, 0.004);
  EXPECT_EQ(c->loop.sensor_count, 81u);
  EXPECT_LT(c->limits[kStabilator].min, c->limits[kStabilator].max);
}

TEST(FcsConfig, MissingKeysKeepDefaults) {
  const auto c = parse_fcs_config(R"({"loop": {"period_s": 0.001}})", "inline");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_DOUBLE_EQ(c->loop.period_s, 0.001);
  EXPECT_DOUBLE_EQ(c->gains.fade_time_s, GainConfig{}.fade_time_s);
}

TEST(FcsConfig, ErrorsNameFileAndKey) {
  auto c = parse_fcs_config(R"({"loop": {"period_s": "fast"}})", "f.json");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().message, "f.json: loop.period_s must be a number");
  c = parse_fcs_config(R"({"health": {"frozen_window_s": -1}})", "f.json");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("health.frozen_window_s is -1"), std::string::npos);
  c = parse_fcs_config(R"({"limits": {"aileron_cmd": {"min": 1, "max": 0}}})", "f.json");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("limits.aileron_cmd min must be below max"), std::string::npos);
  c = parse_fcs_config("{not json", "f.json");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().message, "f.json: not valid JSON");
  c = parse_fcs_config(R"({"sas": {"roll_rate_channel": 81}})", "f.json");
  ASSERT_FALSE(c.ok());
  EXPECT_FALSE(load_fcs_config("/nonexistent/fcs.json").ok());
  c = parse_fcs_config(R"({"health": {"sensor_consistency_models": "a.mat"}})", "f.json");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("health.sensor_consistency_models must be an array of strings"),
            std::string::npos);
  c = parse_fcs_config(R"({"health": {"sensor_consistency_hz": 200}})", "f.json");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("sensor_consistency_hz must be below the loop's Nyquist"),
            std::string::npos);
  c = parse_fcs_config(R"({"health": {"frozen_feedback_lag_s": 0.04}})", "f.json");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("frozen_feedback_lag_s must be at most 8 loop periods"),
            std::string::npos);
  c = parse_fcs_config(R"({"health": {"sensor_consistency_models": ["a.mat", "b.mat"]}})", "f");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->health.sensor_consistency_models, (std::vector<std::string>{"a.mat", "b.mat"}));
}

}  // namespace
}  // namespace midaas::fcs
