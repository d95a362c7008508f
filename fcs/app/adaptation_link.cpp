#include "fcs/app/adaptation_link.hpp"

#include <cerrno>
#include <cstring>
#include <span>

#include "adapt/adaptation/adaptation_cycle.hpp"
#include "adapt/adaptation/report_json.hpp"
#include "fcs/app/adaptation_status_sample.hpp"

namespace midaas::fcs {

Result<std::unique_ptr<AdaptationLink>> AdaptationLink::create(const Options& options,
                                                               const FcsConfig& fcs,
                                                               std::size_t sensors,
                                                               GainSlot& slot) {
  auto config = adaptation::load_adaptation_config(options.config);
  if (!config.ok())
    return config.error();
  auto library = adaptation::DesignLibrary::load(config.value(), kSurfaces,
                                                 static_cast<Eigen::Index>(sensors));
  if (!library.ok())
    return library.error();
  std::FILE* f = nullptr;
  if (!options.log.empty()) {
    f = std::fopen(options.log.c_str(), "w");
    if (f == nullptr) {
      return make_error(options.log.string(),
                        std::string("cannot write the run log: ") + std::strerror(errno));
    }
  }
  std::unique_ptr<AdaptationLink> link(new AdaptationLink(slot, sensors, f, options.station));
  link->config_ = config.value();
  link->excitation_ = std::make_unique<ExcitationSource>(fcs.excitation, fcs.loop.period_s);
  adaptation::ThreadOptions o;
  o.loop_period_s = fcs.loop.period_s;
  o.surfaces = kSurfaces;
  o.sensors = static_cast<Eigen::Index>(sensors);
  o.cpu = options.cpu;
  o.publish_after_samples = options.publish_after_samples;
  adaptation::AdaptationPorts ports;
  ports.gains = link.get();
  // A zero budget: the loop never excites, the windows are the aircraft's own motion.
  ports.excitation = fcs.excitation.max_rms_rad > 0.0 ? link.get() : nullptr;
  ports.status = link.get();
  auto runner =
      std::make_unique<adaptation::LibraryCycleRunner>(std::move(library).value(), config.value());
  link->thread_ = std::make_unique<adaptation::AdaptationThread>(std::move(config).value(),
                                                                 std::move(runner), o, ports);
  return link;
}

AdaptationLink::AdaptationLink(GainSlot& slot, std::size_t sensors, std::FILE* log,
                               hal::AdaptationStatusSink* station)
    : slot_(slot), sensors_(sensors), log_(log), station_(station) {}

AdaptationLink::~AdaptationLink() {
  thread_.reset();  // joins before the log closes
  if (log_ != nullptr)
    std::fclose(log_);
}

void AdaptationLink::consume(const TelemetryRecord& r) {
  std::uint32_t flags = 0;
  for (std::size_t i = 0; i < kSurfaces; ++i)
    flags |= (r.surface_flags[i] != 0 ? 1u : 0u) << i;
  adaptation::LoopSample s;
  s.time_ns = r.deadline_ns;
  now_ns_ = r.deadline_ns;
  s.excitation = std::span<const double>(r.excitation.data(), kSurfaces);
  s.command = std::span<const double>(r.command.data(), kSurfaces);
  s.y = std::span<const double>(r.y.data(), sensors_);
  s.sensor_flags = std::span<const std::uint8_t>(r.sensor_flags.data(), sensors_);
  s.surface_flags = flags;
  thread_->feed(s);
}

void AdaptationLink::publish(const adaptation::PublishedSet& set) {
  staged_ = GainSet{};
  staged_.version = set.version;
  staged_.inputs = static_cast<std::uint16_t>(kInputs);
  staged_.sensors = static_cast<std::uint16_t>(sensors_);
  staged_.valid = true;
  for (Eigen::Index i = 0; i < set.G.rows() && i < static_cast<Eigen::Index>(kSurfaces); ++i) {
    for (Eigen::Index j = 0; j < set.G.cols(); ++j)
      staged_.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j)) = set.G(i, j);
  }
  slot_.publish(staged_);
  handovers_.push_back({static_cast<double>(now_ns_) * 1e-9, set});
}

void AdaptationLink::set_excitation_rms(double rms_rad) {
  excitation_->set_rms(rms_rad);
}

void AdaptationLink::cycle(const adaptation::CycleReport& r) {
  std::printf("adaptation cycle %llu (%s, window to %.2f s): %s",
              static_cast<unsigned long long>(r.cycle), r.trigger.c_str(), r.window_end_s,
              adaptation::outcome_name(r.outcome));
  if (r.outcome == adaptation::CycleOutcome::adopt) {
    std::printf(" set %llu:", static_cast<unsigned long long>(r.version));
    for (const auto& t : r.targets)
      std::printf(" %.2f Hz %s zeta %.3f", t.frequency_hz, synthesis::goal_status_name(t.status),
                  t.reported_damping);
  } else {
    std::printf(" -- %s", r.reason.c_str());
  }
  std::printf(" (%.0f ms)\n", 1e3 * r.seconds);
  if (log_ != nullptr) {
    std::fprintf(log_, "%s\n", adaptation::to_json(r).dump().c_str());
    std::fflush(log_);
  }
  last_cycle_ = r.cycle;
  send(status_sample(r, now_ns_));
}

void AdaptationLink::rollback(const adaptation::GuardEvent& e) {
  std::printf(
      "adaptation guard at %.2f s: flexible response %.3g -> %.3g, set %llu rolled back "
      "to %llu (published as %llu)\n",
      e.time_s, e.level_before, e.level_now, static_cast<unsigned long long>(e.from_version),
      static_cast<unsigned long long>(e.to_version),
      static_cast<unsigned long long>(e.published_version));
  if (log_ != nullptr) {
    std::fprintf(log_, "%s\n", adaptation::to_json(e).dump().c_str());
    std::fflush(log_);
  }
  send(status_sample(e, last_cycle_, now_ns_));
}

void AdaptationLink::send(hal::AdaptationStatus status) {
  if (station_ == nullptr)
    return;
  status.sequence = ++status_sequence_;
  station_->publish(status);  // a refusal is counted by the sink; the flight goes on
}

}  // namespace midaas::fcs
