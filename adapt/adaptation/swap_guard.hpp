#pragma once
// The guard after a swap, as pure logic over the flexible-response blocks: once the new set has
// settled (the fade), `blocks` consecutive blocks above `growth` x the level before the swap ask
// for a roll-back; `watch_s` after settling the set is trusted and the guard watches for growth
// with no swap to blame (the aircraft changing), which asks for a new cycle.

#include "adapt/adaptation/adaptation_config.hpp"

namespace midaas::adaptation {

class SwapGuard {
 public:
  enum class Action { none, roll_back, new_cycle };

  explicit SwapGuard(const GuardConfig& config) : config_(config) {}

  // A set was handed over; level: the last block before it.
  void swapped(double level);
  // A set was rolled back to: it is not guarded against itself; level becomes the reference.
  void rolled_back(double level);
  // Each completed block of the flexible response.
  Action block(double level);
  double level_before() const { return level_before_; }

 private:
  GuardConfig config_;
  bool guarding_ = false;
  int blocks_since_swap_ = 0;
  int over_ = 0;
  double level_before_ = 0.0;
  double reference_ = 0.0;  // no swap to blame: the level growth is measured against
};

}  // namespace midaas::adaptation
