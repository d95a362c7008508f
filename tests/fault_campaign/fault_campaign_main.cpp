// `fault_campaign [--seed N] [--seconds S]`: a long lockstep flight under a seeded random fault
// schedule (campaign_flight.hpp). Prints the seed, the schedule's outcome per fault kind (injected,
// detected, time to detect against its bound) and every broken promise; exits 1 if any promise
// broke or a fault the product detects went unseen or was seen late.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "tests/fault_campaign/campaign_flight.hpp"

namespace {

using midaas::campaign::CampaignResult;
using midaas::campaign::Detection;
using midaas::campaign::FaultKind;

// Seen after its bound, counted from when it became observable.
bool late(const Detection& d, const midaas::campaign::Expectation& e) {
  return d.detected_step >= 0 && d.observable_step >= 0 &&
         d.detected_step - d.observable_step > e.bound_steps;
}

// A fault the product should see that it did not: observable, and never seen or seen late.
bool is_missed(const Detection& d, const midaas::campaign::Expectation& e) {
  return e.detectable && (late(d, e) || (d.detected_step < 0 && d.observable_step >= 0));
}

struct Row {
  int injected = 0, detected = 0, missed = 0, unobservable = 0;
  double max_ms = 0.0, sum_ms = 0.0;
};

// The table; returns the number of detectable faults not seen within their bound.
int report(const CampaignResult& r) {
  Row rows[midaas::campaign::kFaultKinds] = {};
  for (const Detection& d : r.detections) {
    Row& row = rows[static_cast<std::size_t>(d.fault.kind)];
    const auto& e = r.expectations[static_cast<std::size_t>(d.fault.kind)];
    ++row.injected;
    row.missed += is_missed(d, e) ? 1 : 0;
    row.unobservable += d.detected_step < 0 && d.observable_step < 0 ? 1 : 0;
    if (d.detected_step < 0)
      continue;
    // From the injection (a frozen surface's bound counts from its command's motion instead).
    const double ms = 1e3 * r.period_s * static_cast<double>(d.detected_step - d.fault.step);
    ++row.detected;
    row.max_ms = std::max(row.max_ms, ms);
    row.sum_ms += ms;
  }
  std::printf("%-21s %8s %8s %6s %6s %8s %8s %8s  %s\n", "fault", "injected", "detected", "missed",
              "unobs.", "max ms", "mean ms", "bound ms", "evidence");
  int missed = 0, injected = 0, detected = 0;
  for (std::size_t k = 0; k < midaas::campaign::kFaultKinds; ++k) {
    const Row& row = rows[k];
    const auto& e = r.expectations[k];
    injected += row.injected;
    detected += row.detected;
    missed += row.missed;
    std::printf("%-21s %8d %8d %6d %6d %8.1f %8.1f %8.1f  %s\n",
                std::string(midaas::campaign::fault_name(static_cast<FaultKind>(k))).c_str(),
                row.injected, row.detected, row.missed, row.unobservable, row.max_ms,
                row.detected > 0 ? row.sum_ms / row.detected : 0.0,
                1e3 * r.period_s * static_cast<double>(e.bound_steps), e.evidence.c_str());
  }
  std::printf("%-21s %8d %8d %6d\n", "total", injected, detected, missed);
  return missed;
}

}  // namespace

int main(int argc, char** argv) {
  midaas::campaign::CampaignOptions o;
  o.seed = 20;  // one whose bus-offs come while surfaces move fast (see README.md)
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--seed") == 0) {
      o.seed = std::strtoull(argv[i + 1], nullptr, 10);
    } else if (std::strcmp(argv[i], "--seconds") == 0) {
      o.seconds = std::strtod(argv[i + 1], nullptr);
    } else {
      std::fprintf(stderr, "usage: fault_campaign [--seed N] [--seconds S]\n");
      return 2;
    }
  }
  std::printf("fault campaign: seed %llu, %.1f s of lockstep flight\n",
              static_cast<unsigned long long>(o.seed), o.seconds);
  const CampaignResult r = midaas::campaign::fly_campaign(o);
  std::printf(
      "%lld steps, %llu commands applied, %llu steps without a new command, %llu good "
      "and %llu bad gain sets offered, flight %s\n",
      static_cast<long long>(r.steps), static_cast<unsigned long long>(r.commands_applied),
      static_cast<unsigned long long>(r.commands_withheld),
      static_cast<unsigned long long>(r.good_sets), static_cast<unsigned long long>(r.bad_sets),
      r.flight_stable ? "stable" : "NOT stable");
  std::printf("%s\n", r.consistency.c_str());
  const int missed = report(r);
  for (const Detection& d : r.detections) {
    const auto& e = r.expectations[static_cast<std::size_t>(d.fault.kind)];
    if (is_missed(d, e)) {
      std::printf("MISSED: %s at step %lld (target %zu): observable at step %lld, seen at %lld\n",
                  std::string(midaas::campaign::fault_name(d.fault.kind)).c_str(),
                  static_cast<long long>(d.fault.step), d.fault.target,
                  static_cast<long long>(d.observable_step),
                  static_cast<long long>(d.detected_step));
    }
  }
  for (const std::string& f : r.failures)
    std::printf("FAILED: %s\n", f.c_str());
  const bool ok = r.failures.empty() && missed == 0;
  std::printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
