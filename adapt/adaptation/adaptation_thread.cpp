#include "adapt/adaptation/adaptation_thread.hpp"

#include <algorithm>
#include <cmath>

#include "platform/core/blas_threads.hpp"
#include "platform/rt/rt_thread.hpp"

namespace midaas::adaptation {

namespace {

Eigen::Index samples_of(double seconds, double period) {
  return std::max<Eigen::Index>(1, static_cast<Eigen::Index>(std::llround(seconds / period)));
}

}  // namespace

std::string describe(const AdaptationCounts& n) {
  return std::to_string(n.cycles) + " cycles, " + std::to_string(n.adopted) + " adopted, " +
         std::to_string(n.refused) + " refused, " + std::to_string(n.failed) + " failed, " +
         std::to_string(n.rollbacks) + " rollbacks";
}

AdaptationThread::AdaptationThread(AdaptationConfig config, std::unique_ptr<CycleRunner> runner,
                                   const ThreadOptions& options, const AdaptationPorts& ports)
    : config_(std::move(config)),
      runner_(std::move(runner)),
      options_(options),
      ports_(ports),
      window_(samples_of(config_.window_s, options.loop_period_s), options.surfaces,
              options.sensors),
      snapshot_(window_.capacity(), options.surfaces, options.sensors),
      monitor_(options.sensors, samples_of(config_.guard.block_s, options.loop_period_s)),
      guard_(config_.guard),
      excites_(ports.excitation != nullptr && config_.excitation_rms_rad > 0.0),
      schedule_(static_cast<std::uint64_t>(window_.capacity()),
                config_.excitation_recheck_s > 0.0
                    ? static_cast<std::uint64_t>(
                          samples_of(config_.excitation_recheck_s, options.loop_period_s))
                    : 0) {
  current_.G = Eigen::MatrixXd::Zero(options.surfaces, options.sensors);
  previous_ = current_;
  if (excites_) {  // cold start: a window is wanted
    ports_.excitation->set_excitation_rms(config_.excitation_rms_rad);
    excitation_on_ = true;
  }
}

AdaptationThread::~AdaptationThread() {
  stop();
}

Status AdaptationThread::start() {
  platform::RtConfig rt;
  rt.fifo_priority = std::nullopt;  // SCHED_OTHER: below the loop and the HAL
  if (options_.cpu >= 0)
    rt.cpu = options_.cpu;
  rt.lock_memory = false;
  rt.prefault_stack_kib = 0;
  auto t = platform::start_rt_thread(rt, [this] {
    platform::set_blas_threads(1);
    body();
  });
  if (!t.ok())
    return make_error("adaptation thread", t.error().message);
  thread_ = std::move(t->thread);
  return {};
}

void AdaptationThread::stop() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable())
    thread_.join();
}

AdaptationCounts AdaptationThread::counts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

void AdaptationThread::body() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || job_ != Job::none; });
    if (stop_)
      return;
    const Job job = job_;
    const std::uint32_t lost = job_lost_;
    std::optional<IdentifiedModel> held = held_model_;
    lock.unlock();
    PublishedSet set;
    std::optional<IdentifiedModel> model;
    CycleReport report;
    if (job == Job::cycle) {
      report = runner_->cycle(snapshot_, options_.loop_period_s, lost, set, model);
    } else {
      report = runner_->redesign(*held, lost, set);
    }
    lock.lock();
    result_ = std::move(report);
    result_set_ = std::move(set);
    result_model_ = std::move(model);
    job_ = Job::none;
    finished_ = true;
    done_.notify_all();
  }
}

void AdaptationThread::feed(const LoopSample& s) {
  std::unique_lock lock(mutex_);
  ++samples_;
  last_time_ns_ = s.time_ns;
  window_.push(s);
  const double t = static_cast<double>(s.time_ns) * 1e-9;
  if (monitor_.add(s.y))
    guard(t);
  schedule_excitation(
      std::any_of(s.excitation.begin(), s.excitation.end(), [](double e) { return e != 0.0; }));
  if ((s.surface_flags & ~lost_) != 0) {
    lost_ |= s.surface_flags;
    redesign_pending_ = true;
  }
  if (running_ && options_.publish_after_samples > 0 &&
      samples_ >= job_sample_ + options_.publish_after_samples) {
    done_.wait(lock, [this] { return finished_; });  // lockstep: the outcome is due now
  }
  if (running_ && finished_ && samples_ >= job_sample_ + options_.publish_after_samples)
    hand_over();
  if (!running_)
    start_jobs();
}

void AdaptationThread::start_jobs() {
  Job job = Job::none;
  if (redesign_pending_ && held_model_) {
    job = Job::redesign;
    trigger_ = "surface flagged";
    redesign_pending_ = false;
  } else if (window_.size() == window_.capacity()) {
    if (operator_request_.exchange(false, std::memory_order_relaxed))
      schedule_.ask("operator request");
    if (growth_pending_)
      schedule_.ask("flexible response grew");
    growth_pending_ = false;
    // Only a window excited from end to end identifies the closed loop (the excitation is the
    // instrument); an ask while paused waits for one.
    if (excites_ && !schedule_.informative())
      return;
    if (schedule_.asked()) {
      trigger_ = schedule_.reason();
    } else if (window_.fresh() >= static_cast<std::uint64_t>(window_.capacity())) {
      trigger_ = "new window";
    } else {
      return;
    }
    job = Job::cycle;
    schedule_.window_taken();
    redesign_pending_ = false;  // the cycle leaves the flagged surfaces out
    window_.copy_to(snapshot_);
  }
  if (job == Job::none)
    return;
  job_ = job;
  job_lost_ = lost_;
  job_sample_ = samples_;
  job_time_ns_ = last_time_ns_;
  running_ = true;
  finished_ = false;
  wake_.notify_all();
}

void AdaptationThread::hand_over() {
  running_ = false;
  CycleReport& r = result_;
  r.cycle = ++counts_.cycles;
  r.trigger = trigger_;
  if (r.window_end_s == 0.0)  // a redesign: no new window, the time it was asked for
    r.window_end_s = static_cast<double>(job_time_ns_) * 1e-9;
  if (result_model_)
    held_model_ = std::move(result_model_);
  result_model_.reset();
  switch (r.outcome) {
    case CycleOutcome::adopt:
      ++counts_.adopted;
      publish(std::move(result_set_));
      r.version = current_.version;
      break;
    case CycleOutcome::refused:
      ++counts_.refused;
      break;
    case CycleOutcome::failed:
      ++counts_.failed;
      break;
  }
  if (ports_.status != nullptr)
    ports_.status->cycle(r);
}

void AdaptationThread::publish(PublishedSet set) {
  set.version = next_version_++;
  previous_ = current_;
  current_ = std::move(set);
  ports_.gains->publish(current_);
  guard_.swapped(monitor_.block_level());
}

void AdaptationThread::guard(double time_s) {
  switch (guard_.block(monitor_.block_level())) {
    case SwapGuard::Action::none:
      return;
    case SwapGuard::Action::trusted:
      schedule_.trusted();
      return;
    case SwapGuard::Action::new_cycle:
      growth_pending_ = true;
      return;
    case SwapGuard::Action::roll_back:
      break;
  }
  GuardEvent e;
  e.time_s = time_s;
  e.from_version = current_.version;
  e.to_version = previous_.version;
  e.level_before = guard_.level_before();
  e.level_now = monitor_.block_level();
  // The previous set again, under a new version; the refused one is forgotten.
  current_ = previous_;
  current_.version = next_version_++;
  ports_.gains->publish(current_);
  guard_.rolled_back(e.level_now);
  e.published_version = current_.version;
  ++counts_.rollbacks;
  if (ports_.status != nullptr)
    ports_.status->rollback(e);
}

void AdaptationThread::schedule_excitation(bool excited) {
  if (!excites_)
    return;
  schedule_.sample(excited);
  // Never switched while the guard compares blocks with the level before a swap.
  if (schedule_.wanted() == excitation_on_ || guard_.guarding())
    return;
  excitation_on_ = schedule_.wanted();
  ports_.excitation->set_excitation_rms(excitation_on_ ? config_.excitation_rms_rad : 0.0);
  guard_.excitation_switched();
}

}  // namespace midaas::adaptation
