#pragma once
// The same system with its inputs in another order (B's and D's columns and the names), for
// tests that a gain maps to a model's inputs by name.

#include <Eigen/Dense>

#include <vector>

#include "adapt/lti/state_space.hpp"

namespace midaas::test {

// Input k of the result is input order[k] of sys.
inline lti::StateSpace with_inputs_reordered(const lti::StateSpace& sys,
                                             const std::vector<Eigen::Index>& order) {
  lti::StateSpace out = sys;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto j = static_cast<Eigen::Index>(k);
    out.B.col(j) = sys.B.col(order[k]);
    out.D.col(j) = sys.D.col(order[k]);
    out.input_names[k] = sys.input_names[static_cast<std::size_t>(order[k])];
  }
  return out;
}

}  // namespace midaas::test
