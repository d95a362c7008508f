// When the adaptation thread excites: from the start until a set is trusted, then paused until
// asked or the recheck is due; a window counts only when excited from end to end (an asked-for
// one from the ask on), and the reason a window was asked for is its cycle's trigger.
#include <gtest/gtest.h>

#include "adapt/adaptation/excitation_schedule.hpp"

namespace midaas::adaptation {
namespace {

void feed(ExcitationSchedule& s, int samples, bool excited) {
  for (int k = 0; k < samples; ++k)
    s.sample(excited);
}

TEST(ExcitationSchedule, ExcitesFromTheStartAndCountsOnlyWholeExcitedWindows) {
  ExcitationSchedule s(10, 0);
  EXPECT_TRUE(s.wanted());
  feed(s, 9, true);
  EXPECT_FALSE(s.informative());
  s.sample(false);  // a gap restarts the count
  feed(s, 9, true);
  EXPECT_FALSE(s.informative());
  s.sample(true);
  EXPECT_TRUE(s.informative());
  EXPECT_FALSE(s.asked());
}

TEST(ExcitationSchedule, PausesWhenTrustedAndComesBackWhenAskedWithTheReason) {
  ExcitationSchedule s(10, 0);
  feed(s, 10, true);
  s.trusted();
  EXPECT_FALSE(s.wanted());
  feed(s, 1000, false);  // no recheck: paused until asked
  EXPECT_FALSE(s.wanted());
  EXPECT_FALSE(s.informative());
  s.ask("flexible response grew");
  s.ask("operator request");  // the first reason stands
  EXPECT_TRUE(s.wanted());
  feed(s, 10, true);
  EXPECT_TRUE(s.informative());
  EXPECT_EQ(s.reason(), "flexible response grew");
  s.window_taken();
  EXPECT_FALSE(s.asked());
  EXPECT_TRUE(s.wanted());  // until the next set is trusted
}

TEST(ExcitationSchedule, AnAskedForWindowStartsAtTheAsk) {
  ExcitationSchedule s(10, 0);
  feed(s, 25, true);
  ASSERT_TRUE(s.informative());
  s.ask("operator request");  // a stores release: the window so far is the old aircraft
  EXPECT_FALSE(s.informative());
  feed(s, 9, true);
  s.ask("flexible response grew");  // a second ask does not restart it
  EXPECT_FALSE(s.informative());
  s.sample(true);
  EXPECT_TRUE(s.informative());
  EXPECT_EQ(s.reason(), "operator request");
  s.trusted();  // a set swapped in before the ask passes its watch: the asked window still runs
  EXPECT_TRUE(s.wanted());
  s.window_taken();
  s.trusted();
  EXPECT_FALSE(s.wanted());
}

TEST(ExcitationSchedule, ARecheckIsDueAfterThePause) {
  ExcitationSchedule s(10, 50);
  s.trusted();
  feed(s, 49, false);
  EXPECT_FALSE(s.wanted());
  s.sample(false);
  EXPECT_TRUE(s.wanted());
  EXPECT_EQ(s.reason(), "recheck");
  s.window_taken();  // the recheck cycle ran
  s.trusted();       // and its set is trusted: the pause restarts
  feed(s, 49, false);
  EXPECT_FALSE(s.wanted());
}

}  // namespace
}  // namespace midaas::adaptation
