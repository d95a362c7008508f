#pragma once
// The last `capacity` loop samples, preallocated at start-up: a ring the feeder fills one sample
// at a time (no allocation) and a cycle copies out in time order (its own buffers, also
// preallocated). Not thread safe: the adaptation thread guards it.

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "adapt/adaptation/loop_sample.hpp"

namespace midaas::adaptation {

// One window in time order, as a cycle reads it (N x channels, column-major).
struct WindowSnapshot {
  Eigen::MatrixXd excitation;           // N x surfaces
  Eigen::MatrixXd command;              // N x surfaces
  Eigen::MatrixXd y;                    // N x sensors
  Eigen::VectorXi flagged_samples;      // per sensor: samples flagged or non-finite
  std::uint32_t surface_flags = 0;      // surfaces flagged at any time in the window
  std::uint32_t surface_flags_now = 0;  // at its last sample
  std::int64_t end_time_ns = 0;

  WindowSnapshot(Eigen::Index samples, Eigen::Index surfaces, Eigen::Index sensors);
  Eigen::Index samples() const { return y.rows(); }
};

class LoopDataWindow {
 public:
  LoopDataWindow(Eigen::Index capacity, Eigen::Index surfaces, Eigen::Index sensors);

  // The sample's spans must have the window's sizes (checked by the feeder's owner).
  void push(const LoopSample& s);
  Eigen::Index size() const { return filled_; }
  Eigen::Index capacity() const { return capacity_; }
  // Samples pushed since the last copy_to (a full new window when >= capacity).
  std::uint64_t fresh() const { return fresh_; }
  // The whole window in time order; requires size() == capacity(). Resets fresh().
  void copy_to(WindowSnapshot& out);

 private:
  Eigen::Index capacity_, surfaces_, sensors_;
  // Sample-major rows: [excitation | command | y], and the flags.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> data_;
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> flags_;
  std::vector<std::uint32_t> surface_flags_;
  std::vector<std::int64_t> time_ns_;
  Eigen::Index next_ = 0, filled_ = 0;
  std::uint64_t fresh_ = 0;
};

}  // namespace midaas::adaptation
