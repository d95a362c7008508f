#include "adapt/adaptation/flexible_response_monitor.hpp"

#include <cmath>

namespace midaas::adaptation {

FlexibleResponseMonitor::FlexibleResponseMonitor(Eigen::Index sensors, Eigen::Index block_samples)
    : prev1_(Eigen::VectorXd::Zero(sensors)),
      prev2_(Eigen::VectorXd::Zero(sensors)),
      energy_(Eigen::VectorXd::Zero(sensors)),
      block_samples_(block_samples) {}

bool FlexibleResponseMonitor::add(std::span<const double> y) {
  const Eigen::Index p = prev1_.size();
  for (Eigen::Index j = 0; j < p; ++j) {
    const double v = y[static_cast<std::size_t>(j)];
    // A non-finite sensor is the validator's business, not a response.
    const double x = std::isfinite(v) ? v : prev1_(j);
    if (primed_ >= 2) {
      const double d2 = x - 2.0 * prev1_(j) + prev2_(j);
      energy_(j) += d2 * d2;
    }
    prev2_(j) = prev1_(j);
    prev1_(j) = x;
  }
  if (primed_ < 2) {
    ++primed_;
    return false;
  }
  if (++in_block_ < block_samples_)
    return false;
  level_ = (energy_ / static_cast<double>(block_samples_)).cwiseSqrt().mean();
  energy_.setZero();
  in_block_ = 0;
  ++blocks_;
  return true;
}

}  // namespace midaas::adaptation
