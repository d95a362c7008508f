#pragma once
// Operator requests for a new identification at given flight times (a repeatable stand-in for
// SIGUSR1 or the stores-management system's release discrete): midaas fly and a lockstep
// midaas-fcs ask the adaptation thread once per time, at the first step at or after it.

#include <algorithm>
#include <functional>
#include <utility>
#include <vector>

namespace midaas::fcs {

class TimedRequests {
 public:
  explicit TimedRequests(std::vector<double> at_s) : pending_(std::move(at_s)) {
    std::sort(pending_.begin(), pending_.end(), std::greater<>());  // the next one at the back
  }
  // True once for each request time that `t_s` has reached.
  bool due(double t_s) {
    if (pending_.empty() || t_s < pending_.back())
      return false;
    pending_.pop_back();
    return true;
  }

 private:
  std::vector<double> pending_;
};

}  // namespace midaas::fcs
