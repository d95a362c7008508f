#pragma once
// Where the adaptation thread meets the loop (composition root only: adapt never knows fcs, the
// loop never knows adapt). The telemetry drain hands each record to the thread as a loop sample;
// the thread's sets go into the loop's gain slot (the loop adopts them at a frame boundary and
// fades them in); its excitation level goes to the loop's excitation source; its reports go to
// the run log (JSON lines) and a one-line account on stdout.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include "adapt/adaptation/adaptation_thread.hpp"
#include "fcs/app/telemetry_writer.hpp"
#include "fcs/excitation/excitation_source.hpp"
#include "fcs/loop/flight_loop.hpp"
#include "platform/core/result.hpp"

namespace midaas::fcs {

class AdaptationLink final : public TelemetryConsumer,
                             public adaptation::GainPublisher,
                             public adaptation::ExcitationControl,
                             public adaptation::StatusSink {
 public:
  // slot and excitation must outlive the link; log: JSON-lines run log (empty: none).
  static Result<std::unique_ptr<AdaptationLink>> create(GainSlot& slot,
                                                        ExcitationSource& excitation,
                                                        std::size_t sensors,
                                                        const std::filesystem::path& log);
  ~AdaptationLink() override;

  // The thread fed by this link; owned by the link, set once before the loop starts.
  void attach(std::unique_ptr<adaptation::AdaptationThread> thread) { thread_ = std::move(thread); }
  adaptation::AdaptationThread* thread() { return thread_.get(); }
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
  AdaptationLink(GainSlot& slot, ExcitationSource& excitation, std::size_t sensors, std::FILE* log);
  GainSlot& slot_;
  ExcitationSource& excitation_;
  std::size_t sensors_;
  std::FILE* log_;
  GainSet staged_{};
  std::int64_t now_ns_ = 0;  // time of the record being consumed
  std::vector<Handover> handovers_;
  std::unique_ptr<adaptation::AdaptationThread> thread_;
};

}  // namespace midaas::fcs
