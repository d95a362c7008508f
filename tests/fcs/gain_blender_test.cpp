// Gain adoption: linear bumpless fade, mid-fade re-targeting without a jump, SAS-only on
// command (fade) and on fault (immediate, latched), rejection of invalid or mis-shaped sets,
// held rows.
#include <gtest/gtest.h>

#include <cmath>

#include "fcs/gains/gain_blender.hpp"

namespace midaas::fcs {
namespace {

constexpr std::size_t kP = 5;

GainSet make_set(std::uint64_t version, double scale) {
  GainSet g;
  g.version = version;
  g.inputs = kInputs;
  g.sensors = kP;
  g.valid = true;
  for (std::size_t i = 0; i < kInputs; ++i) {
    for (std::size_t j = 0; j < kP; ++j) {
      g.at(i, j) = scale * (1.0 + static_cast<double>(i) - 0.5 * static_cast<double>(j));
    }
  }
  return g;
}

double expected_row0(const GainSet& g, const double* y) {
  double acc = 0.0;
  for (std::size_t j = 0; j < kP; ++j) {
    acc += g.at(0, j) * y[j];
  }
  return -acc;
}

const double kY[kMaxSensors] = {1.0, -2.0, 0.5, 3.0, -1.0};

TEST(GainBlender, FadesLinearlyFromZeroToTheNewSet) {
  GainBlender b;
  b.configure(/*fade=*/0.1, /*dt=*/0.01, kP);  // 10 steps
  const GainSet g = make_set(1, 1.0);
  ASSERT_EQ(b.offer(g), GainRejection::kNone);
  std::array<double, kInputs> out{};
  const double full = expected_row0(g, kY);
  for (int k = 0; k <= 10; ++k) {
    b.apply(kY, {}, out);
    EXPECT_NEAR(out[0], full * std::min(1.0, 0.1 * k), 1e-12) << "step " << k;
  }
  EXPECT_EQ(b.mode(), GainMode::kMidaas);
  EXPECT_EQ(b.version(), 1u);
}

TEST(GainBlender, RetargetMidFadeIsContinuous) {
  GainBlender b;
  b.configure(0.1, 0.01, kP);
  const GainSet g1 = make_set(1, 1.0);
  const GainSet g2 = make_set(2, -2.0);
  ASSERT_EQ(b.offer(g1), GainRejection::kNone);
  std::array<double, kInputs> out{};
  for (int k = 0; k < 6; ++k) {
    b.apply(kY, {}, out);
  }
  const double before = out[0];  // alpha was 0.5 here, now 0.6
  ASSERT_EQ(b.offer(g2), GainRejection::kNone);
  b.apply(kY, {}, out);
  // The new fade starts at the blend in force (alpha 0.6 of g1), not at g1 or at zero.
  EXPECT_NEAR(out[0], 0.6 * expected_row0(g1, kY), 1e-12);
  EXPECT_LT(std::fabs(out[0] - before), 0.15 * std::fabs(expected_row0(g1, kY)));
  for (int k = 0; k < 10; ++k) {
    b.apply(kY, {}, out);
  }
  EXPECT_NEAR(out[0], expected_row0(g2, kY), 1e-12);
}

TEST(GainBlender, SasOnlyOnCommandFadesOut) {
  GainBlender b;
  b.configure(0.1, 0.01, kP);
  const GainSet g = make_set(1, 1.0);
  ASSERT_EQ(b.offer(g), GainRejection::kNone);
  std::array<double, kInputs> out{};
  for (int k = 0; k < 20; ++k) {
    b.apply(kY, {}, out);
  }
  b.command_sas_only();
  b.apply(kY, {}, out);
  EXPECT_NEAR(out[0], expected_row0(g, kY), 1e-12);
  b.apply(kY, {}, out);
  EXPECT_NEAR(out[0], 0.9 * expected_row0(g, kY), 1e-12);
  for (int k = 0; k < 10; ++k) {
    b.apply(kY, {}, out);
  }
  EXPECT_EQ(out[0], 0.0);
  EXPECT_EQ(b.mode(), GainMode::kSasOnly);
}

TEST(GainBlender, FaultDropsAtOnceAndLatches) {
  GainBlender b;
  b.configure(0.1, 0.01, kP);
  ASSERT_EQ(b.offer(make_set(1, 1.0)), GainRejection::kNone);
  std::array<double, kInputs> out{};
  for (int k = 0; k < 20; ++k) {
    b.apply(kY, {}, out);
  }
  b.fault_sas_only();
  b.apply(kY, {}, out);
  for (double v : out) {
    EXPECT_EQ(v, 0.0);
  }
  EXPECT_EQ(b.offer(make_set(2, 1.0)), GainRejection::kFaultLatched);
  b.clear_fault();
  EXPECT_EQ(b.offer(make_set(3, 1.0)), GainRejection::kNone);
}

TEST(GainBlender, RejectsInvalidStaleMisShapedAndNonFiniteSets) {
  GainBlender b;
  b.configure(0.0, 0.01, kP);
  GainSet bad = make_set(1, 1.0);
  bad.valid = false;
  EXPECT_EQ(b.offer(bad), GainRejection::kInvalid);
  GainSet shape = make_set(2, 1.0);
  shape.sensors = kP + 1;
  EXPECT_EQ(b.offer(shape), GainRejection::kShapeMismatch);
  EXPECT_EQ(b.rejected(), 2u);
  EXPECT_EQ(b.offer(make_set(2, 1.0)), GainRejection::kNotNewer);
  GainSet nan = make_set(3, 1.0);
  nan.at(kInputs - 1, kP - 1) = std::nan("");
  EXPECT_EQ(b.offer(nan), GainRejection::kNotFinite);
  GainSet inf = make_set(4, 1.0);
  inf.at(0, 0) = HUGE_VAL;
  EXPECT_EQ(b.offer(inf), GainRejection::kNotFinite);
  EXPECT_EQ(b.rejected(), 4u);
  std::array<double, kInputs> out{};
  b.apply(kY, {}, out);
  EXPECT_EQ(out[0], 0.0);
  EXPECT_EQ(b.mode(), GainMode::kSasOnly);
}

TEST(GainBlender, HeldRowsAreZero) {
  GainBlender b;
  b.configure(0.0, 0.01, kP);  // no fade: adopted at once
  const GainSet g = make_set(1, 1.0);
  ASSERT_EQ(b.offer(g), GainRejection::kNone);
  std::array<bool, kInputs> held{};
  held[1] = true;
  std::array<double, kInputs> out{};
  b.apply(kY, held, out);
  EXPECT_NEAR(out[0], expected_row0(g, kY), 1e-12);
  EXPECT_EQ(out[1], 0.0);
  EXPECT_NE(out[2], 0.0);
}

}  // namespace
}  // namespace midaas::fcs
