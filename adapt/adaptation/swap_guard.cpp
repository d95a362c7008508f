#include "adapt/adaptation/swap_guard.hpp"

namespace midaas::adaptation {

void SwapGuard::swapped(double level) {
  guarding_ = true;
  blocks_since_swap_ = 0;
  over_ = 0;
  level_before_ = level;
}

void SwapGuard::rolled_back(double level) {
  guarding_ = false;
  over_ = 0;
  reference_ = level;
}

void SwapGuard::excitation_switched() {
  over_ = 0;
  reference_ = 0.0;
  skip_ = 1;
}

SwapGuard::Action SwapGuard::block(double level) {
  if (guarding_) {
    const double since = ++blocks_since_swap_ * config_.block_s;
    if (since <= config_.settle_s)
      return Action::none;
    over_ = level > config_.growth * level_before_ ? over_ + 1 : 0;
    if (over_ >= config_.blocks)
      return Action::roll_back;
    if (since <= config_.settle_s + config_.watch_s)
      return Action::none;
    guarding_ = false;
    over_ = 0;
    reference_ = level;
    return Action::trusted;
  }
  if (skip_ > 0) {
    --skip_;
    return Action::none;
  }
  if (reference_ <= 0.0) {
    reference_ = level;
    return Action::none;
  }
  over_ = level > config_.growth * reference_ ? over_ + 1 : 0;
  if (over_ < config_.blocks)
    return Action::none;
  over_ = 0;
  reference_ = level;
  return Action::new_cycle;
}

}  // namespace midaas::adaptation
