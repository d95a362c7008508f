#include "adapt/adaptation/adaptation_thread.hpp"

#include <cmath>

#include "platform/core/blas_threads.hpp"
#include "platform/rt/rt_thread.hpp"

namespace midaas::adaptation {

namespace {

Eigen::Index samples_of(double seconds, double period) {
  return std::max<Eigen::Index>(1, static_cast<Eigen::Index>(std::llround(seconds / period)));
}

// RMS of the first difference of each column, averaged over the columns.
double difference_rms(const Eigen::MatrixXd& x) {
  if (x.rows() < 2 || x.cols() == 0)
    return 0.0;
  const Eigen::MatrixXd d = x.bottomRows(x.rows() - 1) - x.topRows(x.rows() - 1);
  return std::sqrt(d.squaredNorm() / static_cast<double>(d.size()));
}

}  // namespace

std::string describe(const AdaptationCounts& n) {
  return std::to_string(n.cycles) + " cycles, " + std::to_string(n.adopted) + " adopted, " +
         std::to_string(n.refused) + " refused, " + std::to_string(n.failed) + " failed, " +
         std::to_string(n.rollbacks) + " rollbacks";
}

AdaptationThread::AdaptationThread(AdaptationConfig config, DesignLibrary library,
                                   const ThreadOptions& options, const AdaptationPorts& ports)
    : config_(std::move(config)),
      library_(std::move(library)),
      options_(options),
      ports_(ports),
      window_(samples_of(config_.window_s, options.loop_period_s), options.surfaces,
              options.sensors),
      snapshot_(window_.capacity(), options.surfaces, options.sensors),
      monitor_(options.sensors, samples_of(config_.guard.block_s, options.loop_period_s)),
      guard_(config_.guard) {
  current_.G = Eigen::MatrixXd::Zero(options.surfaces, options.sensors);
  previous_ = current_;
  // Cold start: no window yet to say whether the aircraft's own motion excites enough.
  if (ports_.excitation != nullptr)
    ports_.excitation->set_excitation_rms(config_.excitation_rms_rad);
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
      report = run_cycle(snapshot_, options_.loop_period_s, lost, library_, config_, set, model);
    } else {
      report = redesign(*held, lost, library_, config_, set);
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
    const bool asked = operator_request_.exchange(false, std::memory_order_relaxed);
    if (window_.fresh() >= static_cast<std::uint64_t>(window_.capacity())) {
      trigger_ = "new window";
    } else if (growth_pending_) {
      trigger_ = "flexible response grew";
    } else if (asked) {
      trigger_ = "operator request";
    } else {
      return;
    }
    job = Job::cycle;
    growth_pending_ = false;
    redesign_pending_ = false;  // the cycle leaves the flagged surfaces out
    window_.copy_to(snapshot_);
    decide_excitation();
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

void AdaptationThread::decide_excitation() {
  if (ports_.excitation == nullptr)
    return;
  // The window lacks excitation when the commands' own motion (excitation taken out) moves
  // less, sample to sample, than the excitation would.
  const double own = difference_rms(snapshot_.command - snapshot_.excitation);
  const double rms = std::sqrt(snapshot_.excitation.squaredNorm() /
                               static_cast<double>(snapshot_.excitation.size()));
  if (rms > 0.0)
    excitation_activity_ = difference_rms(snapshot_.excitation) / rms;
  const bool lacking =
      excitation_activity_ <= 0.0 || own < excitation_activity_ * config_.excitation_rms_rad;
  ports_.excitation->set_excitation_rms(lacking ? config_.excitation_rms_rad : 0.0);
}

}  // namespace midaas::adaptation
