#pragma once
// Where the adaptation thread meets the loop (composition root only: adapt never knows fcs, the
// loop never knows adapt). The link reads the adaptation config and its nominal library, owns
// the loop's excitation source and the thread. The telemetry drain hands each record to the
// thread as a loop sample; the thread's sets go into the loop's gain slot (the loop adopts them
// at a frame boundary and fades them in); its excitation level goes to the excitation source;
// its reports go to the run log (JSON lines), a one-line account on stdout and, when given, a
// ground station's status topic.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include "adapt/adaptation/adaptation_thread.hpp"
#include "fcs/app/telemetry_writer.hpp"
#include "fcs/excitation/excitation_source.hpp"
#include "fcs/loop/flight_loop.hpp"
#include "hal/api/sample_link.hpp"
#include "platform/core/result.hpp"

namespace midaas::fcs {

class AdaptationLink final : public TelemetryConsumer,
                             public adaptation::GainPublisher,
                             public adaptation::ExcitationControl,
                             public adaptation::StatusSink {
 public:
  struct Options {
    std::filesystem::path config;  // the adaptation config (fcs/config/adaptation.json form)
    std::filesystem::path log;     // JSON-lines run log (empty: none)
    int cpu = -1;                  // core of the adaptation thread (-1: not pinned)
    std::uint64_t publish_after_samples = 0;       // lockstep cycle latency (ThreadOptions)
    hal::AdaptationStatusSink* station = nullptr;  // status for a ground station (may be null)
  };
  // slot must outlive the link. Errors name the file and field.
  static Result<std::unique_ptr<AdaptationLink>> create(const Options& options,
                                                        const FcsConfig& fcs, std::size_t sensors,
                                                        GainSlot& slot);
  ~AdaptationLink() override;

  ExcitationSource& excitation() { return *excitation_; }  // for LoopPorts::excitation
  adaptation::AdaptationThread& thread() { return *thread_; }
  const adaptation::AdaptationThread& thread() const { return *thread_; }
  const adaptation::AdaptationConfig& config() const { return config_; }

  // Every set handed to the loop, in order, with the loop time it was handed over at.
  struct Handover {
    double time_s = 0.0;
    adaptation::PublishedSet set;
  };
  const std::vector<Handover>& handovers() const { return handovers_; }

  void consume(const TelemetryRecord& record) override;
  void publish(const adaptation::PublishedSet& set) override;
  void set_excitation_rms(double rms_rad) override;
  void cycle(const adaptation::CycleReport& report) override;
  void rollback(const adaptation::GuardEvent& event) override;

 private:
  AdaptationLink(GainSlot& slot, std::size_t sensors, std::FILE* log,
                 hal::AdaptationStatusSink* station);
  void send(hal::AdaptationStatus status);
  GainSlot& slot_;
  std::size_t sensors_;
  std::FILE* log_;
  hal::AdaptationStatusSink* station_;
  std::uint64_t status_sequence_ = 0;
  std::uint64_t last_cycle_ = 0;
  adaptation::AdaptationConfig config_;
  std::unique_ptr<ExcitationSource> excitation_;
  GainSet staged_{};
  std::int64_t now_ns_ = 0;  // time of the record being consumed
  std::vector<Handover> handovers_;
  std::unique_ptr<adaptation::AdaptationThread> thread_;
};

}  // namespace midaas::fcs
