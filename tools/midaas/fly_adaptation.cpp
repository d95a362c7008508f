#include "tools/midaas/fly_adaptation.hpp"

#include <cmath>
#include <cstdio>

#include "adapt/envelope/validation.hpp"
#include "fcs/app/closed_loop.hpp"

namespace midaas::cli {

Result<std::unique_ptr<FlightAdaptation>> FlightAdaptation::create(
    const std::filesystem::path& config, const fcs::FcsConfig& fcs, std::size_t sensors,
    double latency_s, const std::filesystem::path& log, fcs::GainSlot& slot) {
  fcs::AdaptationLink::Options o;
  o.config = config;
  o.log = log;
  o.publish_after_samples = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(latency_s / fcs.loop.period_s)));
  auto link = fcs::AdaptationLink::create(o, fcs, sensors, slot);
  if (!link.ok())
    return link.error();
  std::unique_ptr<FlightAdaptation> f(new FlightAdaptation);
  f->sensors_ = sensors;
  f->link_ = std::move(link).value();
  return f;
}

Eigen::MatrixXd FlightAdaptation::loop_gains(const adaptation::PublishedSet& set) const {
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(fcs::kInputs, static_cast<Eigen::Index>(sensors_));
  if (set.G.size() > 0)
    G.topRows(set.G.rows()) = set.G;
  return G;
}

Eigen::MatrixXd FlightAdaptation::flown_gains() const {
  const auto& h = link_->handovers();
  return h.empty() ? loop_gains({}) : loop_gains(h.back().set);
}

std::vector<double> FlightAdaptation::flown_targets_hz() const {
  std::vector<double> hz;
  if (!link_->handovers().empty()) {
    for (const auto& t : link_->handovers().back().set.targets)
      hz.push_back(t.frequency_hz);
  }
  return hz;
}

Result<nlohmann::json> FlightAdaptation::judge_on_truth(const plant::AircraftModel& truth,
                                                        const fcs::SasConfig& sas,
                                                        double period_s) const {
  const adaptation::AdaptationCounts n = link_->thread().counts();
  nlohmann::json j;
  j["cycles"] = n.cycles;
  j["adopted"] = n.adopted;
  j["refused"] = n.refused;
  j["failed"] = n.failed;
  j["rollbacks"] = n.rollbacks;
  j["truth"] = truth.configuration + " " + truth.condition;
  std::printf("\nadaptation: %s; every set handed over, on the truth at the end (%s, %s):\n",
              adaptation::describe(n).c_str(), truth.configuration.c_str(),
              truth.condition.c_str());
  std::vector<std::complex<double>> open;
  for (const auto& m : truth.modes)
    open.push_back(m.pole);
  auto sas_only =
      fcs::track_closed_loop_poles(truth.continuous, sas, loop_gains({}), period_s, open);
  if (!sas_only.ok())
    return sas_only.error();
  const envelope::NominalModel model{truth.continuous, truth.gust_disturbances(),
                                     truth.activity_model(), "truth"};
  std::printf("%4s %8s %-10s %-10s %14s %14s %10s %12s %8s\n", "set", "t [s]", "target Hz",
              "status", "zeta reported", "truth mode Hz", "zeta SAS", "zeta SAS+G", "|diff|");
  nlohmann::json sets = nlohmann::json::array();
  for (const auto& h : link_->handovers()) {
    nlohmann::json one{{"version", h.set.version}, {"time_s", h.time_s}};
    const Eigen::MatrixXd G = loop_gains(h.set);
    auto with_g = fcs::track_closed_loop_poles(truth.continuous, sas, G, period_s, open);
    if (!with_g.ok())
      return with_g.error();
    nlohmann::json targets = nlohmann::json::array();
    for (const auto& t : h.set.targets) {
      if (t.status == synthesis::GoalStatus::left_out)
        continue;
      std::size_t best = 0;
      for (std::size_t i = 1; i < truth.modes.size(); ++i) {
        if (std::fabs(truth.modes[i].hz - t.frequency_hz) <
            std::fabs(truth.modes[best].hz - t.frequency_hz))
          best = i;
      }
      const auto p = with_g.value()[best];
      const auto q = sas_only.value()[best];
      const double zeta = -p.real() / std::abs(p);
      const double zeta_sas = -q.real() / std::abs(q);
      std::printf("%4llu %8.2f %-10.3f %-10s %14.4f %14.3f %10.4f %12.4f %8.4f\n",
                  static_cast<unsigned long long>(h.set.version), h.time_s, t.frequency_hz,
                  synthesis::goal_status_name(t.status), t.reported_damping, truth.modes[best].hz,
                  zeta_sas, zeta, std::fabs(zeta - t.reported_damping));
      targets.push_back({{"hz", t.frequency_hz},
                         {"status", synthesis::goal_status_name(t.status)},
                         {"zeta_reported", t.reported_damping},
                         {"truth_hz", truth.modes[best].hz},
                         {"truth_label", truth.modes[best].label},
                         {"zeta_truth_sas", zeta_sas},
                         {"zeta_truth", zeta}});
    }
    one["targets"] = targets;
    one["sas_only"] = h.set.G.size() == 0 || h.set.G.isZero(0.0);
    // The whole envelope on the truth (the simulator's model of the aircraft flown).
    if (!one["sas_only"].get<bool>()) {
      synthesis::GainSet gains;
      gains.G = h.set.G;
      gains.input_names.assign(truth.continuous.input_names.begin(),
                               truth.continuous.input_names.begin() + h.set.G.rows());
      gains.output_names = truth.continuous.output_names;
      synthesis::Verdict v;
      envelope::envelope_on(v, model, gains, link_->config().synthesis);
      bool holds = !v.checks.empty();
      std::string failures;
      for (const auto& c : v.checks) {
        holds = holds && c.passed;
        if (!c.passed)
          failures += c.name + ": " + c.detail + "\n";
      }
      std::printf("     set %llu: safety envelope on the truth %s (%zu checks)\n%s",
                  static_cast<unsigned long long>(h.set.version), holds ? "holds" : "VIOLATED",
                  v.checks.size(), failures.c_str());
      one["envelope_on_truth"] = holds;
      one["envelope_failures"] = failures;
    }
    sets.push_back(one);
  }
  j["sets"] = sets;
  return j;
}

}  // namespace midaas::cli
