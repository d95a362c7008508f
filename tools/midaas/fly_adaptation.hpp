#pragma once
// `midaas fly --adapt CONFIG`: the flight computer's own adaptation thread in the lockstep
// flight, wired as midaas-fcs wires it (fcs/app AdaptationLink), with a fixed cycle latency in
// flight time so the run stays repeatable; and, after the flight, the adopted set judged on the
// truth the flight flew: every target's reported damping against the truth's, and the whole
// safety envelope on the truth model.

#include <Eigen/Dense>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "adapt/adaptation/adaptation_thread.hpp"
#include "fcs/app/adaptation_link.hpp"
#include "fcs/config/fcs_config.hpp"
#include "plant_sim/aircraft/aircraft_model.hpp"
#include "platform/core/result.hpp"

namespace midaas::cli {

class FlightAdaptation {
 public:
  // latency_s: flight time from a cycle's trigger to its outcome (the compute budget).
  static Result<std::unique_ptr<FlightAdaptation>> create(const std::filesystem::path& config,
                                                          const fcs::FcsConfig& fcs,
                                                          std::size_t sensors, double latency_s,
                                                          const std::filesystem::path& log,
                                                          fcs::GainSlot& slot);
  fcs::ExcitationSource& excitation() { return link_->excitation(); }
  fcs::AdaptationLink& link() { return *link_; }
  Status start() { return link_->thread().start(); }
  void stop() { link_->thread().stop(); }

  // The set the loop was last handed (kInputs x sensors; zero: SAS only) and its targets.
  Eigen::MatrixXd flown_gains() const;
  std::vector<double> flown_targets_hz() const;
  // Prints the table and returns its JSON: counts, and for every set handed over, each target's
  // reported damping against the truth's (the truth's structural poles with SAS only and with
  // SAS + that G, followed through the gain homotopy) and the whole envelope on the truth.
  Result<nlohmann::json> judge_on_truth(const plant::AircraftModel& truth,
                                        const fcs::SasConfig& sas, double period_s) const;

 private:
  FlightAdaptation() = default;
  Eigen::MatrixXd loop_gains(const adaptation::PublishedSet& set) const;
  std::unique_ptr<fcs::AdaptationLink> link_;
  std::size_t sensors_ = 0;
};

}  // namespace midaas::cli
