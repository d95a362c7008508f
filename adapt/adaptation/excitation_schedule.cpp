#include "adapt/adaptation/excitation_schedule.hpp"

namespace midaas::adaptation {

ExcitationSchedule::ExcitationSchedule(std::uint64_t window_samples, std::uint64_t recheck_samples)
    : window_(window_samples), recheck_(recheck_samples) {}

void ExcitationSchedule::sample(bool excited) {
  excited_run_ = excited ? excited_run_ + 1 : 0;
  if (wanted_)
    return;
  if (recheck_ > 0 && ++paused_ >= recheck_)
    ask("recheck");
}

void ExcitationSchedule::trusted() {
  if (!reason_.empty())
    return;  // a window asked for since the swap still wants its data
  wanted_ = false;
  paused_ = 0;
}

void ExcitationSchedule::ask(std::string reason) {
  wanted_ = true;
  if (!reason_.empty())
    return;
  reason_ = std::move(reason);
  excited_run_ = 0;  // what asked (a release, a dive) changed the aircraft: a window after it
}

}  // namespace midaas::adaptation
