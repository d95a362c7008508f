#pragma once
// A cheap measure of the flexible response, updated per sample on the feeder's side: the RMS of
// each sensor's second difference (which passes the structural band and rejects the quasi-static
// rigid-body motion), averaged over the sensors, per block of samples. The guard compares blocks
// after a swap with the block before it; a growth with no swap asks for a new cycle.

#include <Eigen/Dense>
#include <cstdint>
#include <span>

namespace midaas::adaptation {

class FlexibleResponseMonitor {
 public:
  FlexibleResponseMonitor(Eigen::Index sensors, Eigen::Index block_samples);

  // Returns true when the sample completed a block (block_level() is then new).
  bool add(std::span<const double> y);
  double block_level() const { return level_; }
  std::uint64_t blocks() const { return blocks_; }

 private:
  Eigen::VectorXd prev1_, prev2_, energy_;
  Eigen::Index block_samples_;
  Eigen::Index in_block_ = 0;
  int primed_ = 0;
  double level_ = 0.0;
  std::uint64_t blocks_ = 0;
};

}  // namespace midaas::adaptation
