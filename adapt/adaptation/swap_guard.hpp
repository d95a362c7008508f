#pragma once
// The guard after a swap, as pure logic over the flexible-response blocks: once the new set has
// settled (the fade), `blocks` consecutive blocks above `growth` x the level before the swap ask
// for a roll-back; `watch_s` after settling the set is trusted and the guard watches for growth
// with no swap to blame (the aircraft changing), which asks for a new cycle. Switching the
// identification excitation changes the level by itself: the guard then takes a new reference.

#include "adapt/adaptation/adaptation_config.hpp"

namespace midaas::adaptation {

class SwapGuard {
 public:
  enum class Action { none, roll_back, trusted, new_cycle };

  explicit SwapGuard(const GuardConfig& config) : config_(config) {}

  // A set was handed over; level: the last block before it.
  void swapped(double level);
  // A set was rolled back to: it is not guarded against itself; level becomes the reference.
  void rolled_back(double level);
  // The excitation was switched on or off (only while not guarding): the block under way mixes
  // both levels, the one after it is the new reference.
  void excitation_switched();
  // Each completed block of the flexible response.
  Action block(double level);
  bool guarding() const { return guarding_; }
  double level_before() const { return level_before_; }

 private:
  GuardConfig config_;
  bool guarding_ = false;
  int blocks_since_swap_ = 0;
  int over_ = 0;
  int skip_ = 0;  // blocks not judged after an excitation switch
  double level_before_ = 0.0;
  double reference_ = 0.0;  // no swap to blame: the level growth is measured against
};

}  // namespace midaas::adaptation
