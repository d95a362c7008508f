// The adaptation config: documented defaults, relative library paths, errors that name the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "adapt/adaptation/adaptation_config.hpp"

namespace midaas::adaptation {
namespace {

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "midaas_adaptation_config_test";
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}

TEST(AdaptationConfig, DefaultsAndPathsRelativeToTheFile) {
  const auto p = write("ok.json", R"({"nominal_models": ["a.mat", "/abs/b.mat"]})");
  auto c = load_adaptation_config(p);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_DOUBLE_EQ(c->window_s, 20.0);
  EXPECT_DOUBLE_EQ(c->excitation_rms_rad, 0.01);
  ASSERT_EQ(c->nominal_models.size(), 2u);
  EXPECT_EQ(c->nominal_models[0], p.parent_path() / "a.mat");
  EXPECT_EQ(c->nominal_models[1], std::filesystem::path("/abs/b.mat"));
}

TEST(AdaptationConfig, ShippedFileStatesTheDefaults) {
  auto c = load_adaptation_config(MIDAAS_SOURCE_DIR "/fcs/config/adaptation.json");
  ASSERT_TRUE(c.ok()) << c.error().message;
  const AdaptationConfig d;
  EXPECT_EQ(c->window_s, d.window_s);
  EXPECT_EQ(c->identified_fit_tolerance, d.identified_fit_tolerance);
  EXPECT_EQ(c->excitation_rms_rad, d.excitation_rms_rad);
  EXPECT_EQ(c->excitation_recheck_s, d.excitation_recheck_s);
  EXPECT_EQ(c->min_mean_vaf_percent, d.min_mean_vaf_percent);
  EXPECT_EQ(c->guard.block_s, d.guard.block_s);
  EXPECT_EQ(c->guard.growth, d.guard.growth);
  EXPECT_EQ(c->guard.blocks, d.guard.blocks);
  EXPECT_EQ(c->guard.settle_s, d.guard.settle_s);
  EXPECT_EQ(c->guard.watch_s, d.guard.watch_s);
  EXPECT_EQ(c->nominal_models.size(), 2u);
}

TEST(AdaptationConfig, ErrorsNameTheFileAndKey) {
  struct Case {
    const char* text;
    const char* key;
  };
  for (const Case& k :
       {Case{R"({})", "nominal_models"},
        Case{R"({"nominal_models": ["a"], "window_s": -1})", "window_s"},
        Case{R"({"nominal_models": ["a"], "windows": 3})", "windows"},
        Case{R"({"nominal_models": ["a"], "excitation_recheck_s": -1})", "excitation_recheck_s"},
        Case{R"({"nominal_models": ["a"], "guard": {"growth": 0.5}})", "growth"},
        Case{R"({"nominal_models": ["a"], "guard": {"watch": 5}})", "guard.watch"},
        Case{R"({"nominal_models": ["a"], "identify": {"order": "x"}})", "order"},
        Case{R"({"nominal_models": ["a"], "synthesis": {"rho": "x"}})", "rho"}}) {
    const auto p = write("bad.json", k.text);
    auto c = load_adaptation_config(p);
    ASSERT_FALSE(c.ok()) << k.text;
    EXPECT_NE(c.error().message.find("bad.json"), std::string::npos) << c.error().message;
    EXPECT_NE(c.error().message.find(k.key), std::string::npos) << c.error().message;
  }
}

}  // namespace
}  // namespace midaas::adaptation
