// The guard after a swap: quiet while the set settles, a roll-back after `blocks` grown blocks
// (not after fewer, nor for growth below the threshold), trust after its watch, and a new cycle
// asked for when the response grows with no swap to blame.
#include <gtest/gtest.h>

#include "adapt/adaptation/swap_guard.hpp"

namespace midaas::adaptation {
namespace {

using Action = SwapGuard::Action;

GuardConfig config(double watch_s = 20.0) {
  GuardConfig c;  // 1 s blocks, growth 1.5, 2 blocks, settle 2 s
  c.watch_s = watch_s;
  return c;
}

TEST(SwapGuard, RollsBackAfterConsecutiveGrownBlocksOnceSettled) {
  SwapGuard g(config());
  g.swapped(1.0);
  EXPECT_EQ(g.block(10.0), Action::none);  // settling: the fade
  EXPECT_EQ(g.block(10.0), Action::none);
  EXPECT_EQ(g.block(1.6), Action::none);  // one grown block is not enough
  EXPECT_EQ(g.block(1.2), Action::none);  // and the count restarts
  EXPECT_EQ(g.block(1.6), Action::none);
  EXPECT_EQ(g.block(1.7), Action::roll_back);
  EXPECT_DOUBLE_EQ(g.level_before(), 1.0);
}

TEST(SwapGuard, GrowthBelowTheThresholdNeverRollsBack) {
  SwapGuard g(config());
  g.swapped(1.0);
  for (int k = 0; k < 10; ++k)
    EXPECT_EQ(g.block(1.49), Action::none);
}

TEST(SwapGuard, TrustsTheSetAfterItsWatchThenAsksForACycleOnGrowth) {
  SwapGuard g(config(5.0));
  g.swapped(1.0);
  for (int k = 0; k < 7; ++k)  // settle 2 s + watch 5 s: trusted at the 8th block
    EXPECT_EQ(g.block(1.0), Action::none);
  EXPECT_EQ(g.block(1.0), Action::trusted);
  EXPECT_FALSE(g.guarding());
  EXPECT_EQ(g.block(1.6), Action::none);
  EXPECT_EQ(g.block(1.6), Action::new_cycle);  // growth with no swap to blame
  EXPECT_EQ(g.block(1.6), Action::none);       // the grown level is the new reference
}

TEST(SwapGuard, GrowthInsideTheWatchStillRollsBack) {
  SwapGuard g(config(5.0));
  g.swapped(1.0);
  for (int k = 0; k < 5; ++k)  // settle 2 s, then 3 s of the 5 s watch
    EXPECT_EQ(g.block(1.0), Action::none);
  EXPECT_EQ(g.block(1.6), Action::none);
  EXPECT_EQ(g.block(1.6), Action::roll_back);  // 7 s after the swap: still the swap's doing
}

TEST(SwapGuard, ASetRolledBackToIsNotGuardedAgainstItself) {
  SwapGuard g(config());
  g.swapped(1.0);
  g.block(1.0);
  g.block(1.0);
  g.block(2.0);
  ASSERT_EQ(g.block(2.0), Action::roll_back);
  g.rolled_back(2.0);
  EXPECT_EQ(g.block(2.0), Action::none);
  EXPECT_EQ(g.block(2.0), Action::none);
}

TEST(SwapGuard, AnExcitationSwitchTakesANewReferenceAfterTheMixedBlock) {
  SwapGuard g(config(0.0));
  g.swapped(1.0);
  for (int k = 0; k < 2; ++k)
    g.block(1.0);
  ASSERT_EQ(g.block(1.0), Action::trusted);
  g.excitation_switched();                // off: the level halves
  EXPECT_EQ(g.block(0.7), Action::none);  // the mixed block is not judged
  EXPECT_EQ(g.block(0.5), Action::none);  // the new reference
  EXPECT_EQ(g.block(0.8), Action::none);  // growth against it, not against the excited 1.0
  EXPECT_EQ(g.block(0.8), Action::new_cycle);
}

}  // namespace
}  // namespace midaas::adaptation
