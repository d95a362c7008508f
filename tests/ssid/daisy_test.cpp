// DaISy benchmark records (as shipped with the SLICOT identification toolbox): simulation VAF
// with the estimated initial state against SLICOT's figures.
#include <gtest/gtest.h>

#include <cstdio>

#include "adapt/lti/mat_file.hpp"
#include "adapt/ssid/fit_report.hpp"
#include "adapt/ssid/identify.hpp"
#include "tests/support/shared_data.hpp"

namespace midaas::ssid {
namespace {

Eigen::MatrixXd load(const std::string& rel, const std::string& var) {
  auto r = lti::MatFileReader::open(test::shared_file(rel));
  EXPECT_TRUE(r.ok()) << r.error().message;
  auto mtx = r->matrix(var);
  EXPECT_TRUE(mtx.ok()) << mtx.error().message;
  return *mtx;
}

IdentifyOptions daisy_options(Eigen::Index s, Eigen::Index n) {
  IdentifyOptions o;
  o.block_rows = s;
  o.order = n;
  return o;
}

TEST(DaisyRobotArm, SimulationVafWithEstimatedX0AtLeast99Point5) {
  MIDAAS_REQUIRE_SHARED_DATA("data/daisy/robot_arm_dat.mat");
  const Eigen::MatrixXd d = load("data/daisy/robot_arm_dat.mat", "robot_arm_dat");
  ASSERT_EQ(d.cols(), 2);
  const Eigen::MatrixXd u = d.col(0), y = d.col(1);
  auto id = identify(io_of(u, y), 1.0, daisy_options(20, 4));
  ASSERT_TRUE(id.ok()) << id.error().message;
  auto fit = output_fit(id->model, io_of(u, y), id->x0);
  ASSERT_TRUE(fit.ok());
  std::printf("robot arm: subspace order %ld -> %ld, VAF %.2f %%\n",
              static_cast<long>(id->svd_order), static_cast<long>(id->order), fit->min_vaf);
  EXPECT_GE(fit->min_vaf, 99.5);  // SLICOT: 99.80 %
  // Re-estimating x0 alone with the model fixed cannot do worse than the joint estimate.
  auto refit = output_fit(id->model, io_of(u, y));
  ASSERT_TRUE(refit.ok());
  EXPECT_GE(refit->min_vaf, fit->min_vaf - 1e-6);
}

TEST(DaisyCdPlayerArm, SimulationVafAtLeastSlicots) {
  MIDAAS_REQUIRE_SHARED_DATA("data/daisy/CD_player_arm_dat.mat");
  const Eigen::MatrixXd d = load("data/daisy/CD_player_arm_dat.mat", "CD_player_arm_dat");
  ASSERT_EQ(d.cols(), 4);
  const Eigen::MatrixXd u = d.leftCols(2), y = d.rightCols(2);
  auto id = identify(io_of(u, y), 1.0, daisy_options(15, 8));
  ASSERT_TRUE(id.ok()) << id.error().message;
  auto fit = output_fit(id->model, io_of(u, y), id->x0);
  ASSERT_TRUE(fit.ok());
  std::printf("CD player arm: subspace order %ld -> %ld, VAF worst %.2f %% mean %.2f %%\n",
              static_cast<long>(id->svd_order), static_cast<long>(id->order), fit->min_vaf,
              fit->mean_vaf);
  EXPECT_GE(fit->min_vaf, 65.3);   // SLICOT: 65.3 % worst output
  EXPECT_GE(fit->mean_vaf, 71.1);  // SLICOT: 71.1 % mean
}

}  // namespace
}  // namespace midaas::ssid
