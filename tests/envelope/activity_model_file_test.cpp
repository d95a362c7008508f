// The activity declarations in model files (.mat and JSON): a round trip keeps every variable
// (actuator states 1-based in the file, 0-based in memory), and half or wrong declarations are
// errors naming the variable.
#include <gtest/gtest.h>

#include <filesystem>

#include "adapt/lti/model_file.hpp"

namespace midaas::lti {
namespace {

StateSpace small_model() {
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(4, 4);
  s.A.block<2, 2>(0, 0) << 0, 1, -2500, -2;
  s.A.block<2, 2>(2, 2) << 0, 1, -5625, -105;
  s.B = Eigen::MatrixXd::Zero(4, 2);
  s.B(3, 0) = 5625;
  s.C = Eigen::MatrixXd::Identity(2, 4);
  s.D = Eigen::MatrixXd::Zero(2, 2);
  return s;
}

ActivityModel declared() {
  ActivityModel a;
  a.disturbance_filter = {Eigen::MatrixXd::Constant(1, 1, -3.0),
                          Eigen::MatrixXd::Constant(1, 1, 1.5),
                          Eigen::MatrixXd::Constant(1, 1, 2.0), Eigen::MatrixXd::Zero(1, 1)};
  a.sensor_noise = Eigen::Vector2d(0.01, 0.02);
  a.sensor_noise_rate_hz = 250.0;
  a.actuator_states.resize(2, 2);
  a.actuator_states << 2, 3, -1, -1;  // input 2 has no actuator
  a.actuator_limits.resize(2, 2);
  a.actuator_limits << 0.2, 1.5, 0.0, 0.0;
  return a;
}

Disturbances gust() {
  return {Eigen::Vector4d(0, 1, 0, 0), Eigen::Vector2d(0.3, 0.0), {"gust"}};
}

TEST(ActivityModelFile, RoundTripsInBothFormats) {
  for (const char* ext : {".mat", ".json"}) {
    const auto file = std::filesystem::temp_directory_path() / (std::string("midaas_act") + ext);
    ASSERT_TRUE(write_model(small_model(), file, gust(), {}, declared()).ok()) << ext;
    auto a = read_activity_model(file, small_model(), 1);
    ASSERT_TRUE(a.ok()) << a.error().message;
    const ActivityModel want = declared();
    EXPECT_EQ(a->actuator_states, want.actuator_states) << ext;
    EXPECT_EQ(a->actuator_limits, want.actuator_limits) << ext;
    EXPECT_EQ(a->sensor_noise, want.sensor_noise) << ext;
    EXPECT_EQ(a->sensor_noise_rate_hz, 250.0) << ext;
    EXPECT_EQ(a->disturbance_filter.B, want.disturbance_filter.B) << ext;
    std::filesystem::remove(file);
  }
}

TEST(ActivityModelFile, NothingDeclaredIsAnEmptyModel) {
  const auto file = std::filesystem::temp_directory_path() / "midaas_act_none.json";
  ASSERT_TRUE(write_model(small_model(), file).ok());
  auto a = read_activity_model(file, small_model(), 0);
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_FALSE(a->has_actuators());
  EXPECT_TRUE(a->disturbance_filter.empty());
  std::filesystem::remove(file);
}

TEST(ActivityModelFile, WrongDeclarationsNameTheVariable) {
  auto refused = [](const ActivityModel& a, const std::string& why) {
    const auto file = std::filesystem::temp_directory_path() / "midaas_act_bad.json";
    const Status s = write_model(small_model(), file, gust(), {}, a);
    ASSERT_FALSE(s.ok()) << why;
    EXPECT_NE(s.error().message.find(why), std::string::npos) << s.error().message;
  };
  ActivityModel a = declared();
  a.actuator_states(0, 1) = 7;
  refused(a, "actuator_states row 1");
  a = declared();
  a.actuator_limits(0, 1) = 0.0;
  refused(a, "actuator_limits row 1");
  a = declared();
  a.sensor_noise.resize(3);
  refused(a, "sensor_noise has 3 entries");
  a = declared();
  a.disturbance_filter.A(0, 0) = 1.0;
  refused(a, "disturbance_filter_A is not stable");
  a = declared();
  a.disturbance_filter.C.resize(2, 1);
  refused(a, "disturbance_filter_C is 2x1");
}

}  // namespace
}  // namespace midaas::lti
