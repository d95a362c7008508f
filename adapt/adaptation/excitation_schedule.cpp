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
  wanted_ = false;
  paused_ = 0;
  reason_.clear();
}

void ExcitationSchedule::ask(std::string reason) {
  wanted_ = true;
  if (reason_.empty())
    reason_ = std::move(reason);
}

}  // namespace midaas::adaptation
