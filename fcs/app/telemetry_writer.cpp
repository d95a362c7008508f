#include "fcs/app/telemetry_writer.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>

#include "fcs/config/dimensions.hpp"

namespace midaas::fcs {

TelemetryWriter::~TelemetryWriter() {
  stop();
}

Status TelemetryWriter::open(const std::filesystem::path& file, std::size_t sensors) {
  file_ = std::fopen(file.c_str(), "w");
  if (file_ == nullptr) {
    return make_error(file.string(),
                      std::string("cannot write telemetry: ") + std::strerror(errno));
  }
  sensors_ = sensors;
  std::fprintf(file_,
               "step,t_s,lateness_ns,compute_ns,missed_periods,sensor_seq,sensor_age_ns,"
               "sensors_flagged,gain_mode,gain_version,gain_fade,bus_state,send_result,"
               "bus_dropped,commands_missed,gains_rejected,stick_roll,stick_pitch,stick_yaw");
  const char* in[kInputs] = {"stab", "ail", "rud", "thr"};
  for (const char* kind : {"pilot", "sas", "midaas", "exc", "cmd"}) {
    for (const char* n : in) {
      std::fprintf(file_, ",%s_%s", kind, n);
    }
  }
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    std::fprintf(file_, ",pos_%s,rate_%s,flags_%s", in[i], in[i], in[i]);
  }
  for (std::size_t j = 0; j < sensors; ++j) {
    std::fprintf(file_, ",y%zu", j);
  }
  std::fprintf(file_, "\n");
  return {};
}

void TelemetryWriter::write(const TelemetryRecord& r) {
  std::FILE* f = file_;
  std::fprintf(
      f, "%llu,%.6f,%lld,%lld,%llu,%llu,%lld,%u,%u,%llu,%.4f,%u,%u,%llu,%llu,%u,%.6g,%.6g,%.6g",
      static_cast<unsigned long long>(r.step), static_cast<double>(r.deadline_ns) * 1e-9,
      static_cast<long long>(r.lateness_ns), static_cast<long long>(r.compute_ns),
      static_cast<unsigned long long>(r.missed_periods),
      static_cast<unsigned long long>(r.sensor_sequence), static_cast<long long>(r.sensor_age_ns),
      r.sensors_flagged, r.gain_mode, static_cast<unsigned long long>(r.gain_version), r.gain_fade,
      r.bus_state, r.send_result, static_cast<unsigned long long>(r.bus_dropped),
      static_cast<unsigned long long>(r.commands_missed), r.gains_rejected, r.stick[0], r.stick[1],
      r.stick[2]);
  for (const auto* arr : {&r.shaped_pilot, &r.sas, &r.midaas, &r.excitation, &r.command}) {
    for (double v : *arr) {
      std::fprintf(f, ",%.9g", v);
    }
  }
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    std::fprintf(f, ",%.9g,%.9g,%u", r.measured_position[i], r.measured_rate[i],
                 r.surface_flags[i]);
  }
  for (std::size_t j = 0; j < sensors_; ++j) {
    std::fprintf(f, ",%.9g", r.y[j]);
  }
  std::fprintf(f, "\n");
  ++written_;
}

std::size_t TelemetryWriter::drain(TelemetryRing& ring) {
  return ring.drain([this](const TelemetryRecord& r) {
    if (file_ != nullptr)
      write(r);
    if (forward_ != nullptr)
      forward_->consume(r);
  });
}

void TelemetryWriter::start(TelemetryRing& ring, int period_ms) {
  ring_ = &ring;
  stop_.store(false);
  thread_ = std::thread([this, period_ms] {
    while (!stop_.load(std::memory_order_relaxed)) {
      drain(*ring_);
      std::this_thread::sleep_for(std::chrono::milliseconds(period_ms));
    }
  });
}

void TelemetryWriter::stop() {
  if (thread_.joinable()) {
    stop_.store(true);
    thread_.join();
  }
  if (ring_ != nullptr) {
    drain(*ring_);
    ring_ = nullptr;
  }
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
}

}  // namespace midaas::fcs
