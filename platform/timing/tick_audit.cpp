#include "platform/timing/tick_audit.hpp"

namespace midaas::platform {

void TickAudit::observe(const PeriodicTimer::Tick& tick) {
  if (tick.deadline != timer_->deadline(tick.step))
    ++off_grid_;
  if (tick.woke < tick.deadline)
    ++early_;
  // Steps are numbered from 0 at start(): the first tick follows an imaginary step -1.
  const std::uint64_t expected =
      ticks_ == 0 ? tick.missed_periods : last_step_ + 1 + tick.missed_periods;
  if (tick.step != expected)
    ++miscounted_;
  if (tick.woke >= timer_->deadline(tick.step + 1))
    ++catch_up_;
  if (ticks_ == 0)
    first_step_ = tick.step;
  last_step_ = tick.step;
  missed_ += tick.missed_periods;
  if (tick.missed_periods > 0)
    ++overruns_;
  ++ticks_;
}

bool TickAudit::agrees_with_timer() const {
  const bool totals = ticks_ == timer_->ticks() && missed_ == timer_->missed_periods() &&
                      overruns_ == timer_->overruns();
  const bool grid = ticks_ == 0 || last_step_ + 1 == ticks_ + missed_;
  return totals && grid;
}

}  // namespace midaas::platform
