#include "adapt/adaptation/loop_data_window.hpp"

#include <cmath>

namespace midaas::adaptation {

WindowSnapshot::WindowSnapshot(Eigen::Index samples, Eigen::Index surfaces, Eigen::Index sensors)
    : excitation(samples, surfaces),
      command(samples, surfaces),
      y(samples, sensors),
      flagged_samples(sensors) {}

LoopDataWindow::LoopDataWindow(Eigen::Index capacity, Eigen::Index surfaces, Eigen::Index sensors)
    : capacity_(capacity),
      surfaces_(surfaces),
      sensors_(sensors),
      data_(capacity, 2 * surfaces + sensors),
      flags_(capacity, sensors),
      surface_flags_(static_cast<std::size_t>(capacity)),
      time_ns_(static_cast<std::size_t>(capacity)) {}

void LoopDataWindow::push(const LoopSample& s) {
  auto row = data_.row(next_);
  for (Eigen::Index i = 0; i < surfaces_; ++i) {
    row(i) = s.excitation[static_cast<std::size_t>(i)];
    row(surfaces_ + i) = s.command[static_cast<std::size_t>(i)];
  }
  for (Eigen::Index j = 0; j < sensors_; ++j) {
    const double v = s.y[static_cast<std::size_t>(j)];
    row(2 * surfaces_ + j) = v;
    // A non-finite value counts as flagged whatever the loop said of it.
    flags_(next_, j) = std::isfinite(v) ? s.sensor_flags[static_cast<std::size_t>(j)] : 0xff;
  }
  const auto k = static_cast<std::size_t>(next_);
  surface_flags_[k] = s.surface_flags;
  time_ns_[k] = s.time_ns;
  next_ = (next_ + 1) % capacity_;
  filled_ = std::min(filled_ + 1, capacity_);
  ++fresh_;
}

void LoopDataWindow::copy_to(WindowSnapshot& out) {
  out.flagged_samples.setZero();
  out.surface_flags = 0;
  for (Eigen::Index t = 0; t < capacity_; ++t) {
    const Eigen::Index src = (next_ + t) % capacity_;  // the oldest sample first
    auto row = data_.row(src);
    out.excitation.row(t) = row.head(surfaces_);
    out.command.row(t) = row.segment(surfaces_, surfaces_);
    out.y.row(t) = row.tail(sensors_);
    for (Eigen::Index j = 0; j < sensors_; ++j)
      out.flagged_samples(j) += flags_(src, j) != 0 ? 1 : 0;
    out.surface_flags |= surface_flags_[static_cast<std::size_t>(src)];
  }
  const auto last = static_cast<std::size_t>((next_ + capacity_ - 1) % capacity_);
  out.surface_flags_now = surface_flags_[last];
  out.end_time_ns = time_ns_[last];
  fresh_ = 0;
}

}  // namespace midaas::adaptation
