#include "adapt/synthesis/verdict/verdict.hpp"

#include <algorithm>
#include <sstream>

namespace midaas::synthesis {

std::string Verdict::failures() const {
  std::ostringstream s;
  for (const Check& c : checks) {
    if (!c.passed)
      s << c.name << ": " << c.detail << "\n";
  }
  return s.str();
}

bool Verdict::goals_met() const {
  return std::all_of(goals.begin(), goals.end(), [](const Check& g) { return g.passed; });
}

void add_check(Verdict& verdict, Check check) {
  verdict.valid = verdict.valid && check.passed;
  verdict.checks.push_back(std::move(check));
}

double spill_over_least_damping(double zeta_open, double retained, double floor) {
  const double kept = retained * zeta_open;
  return zeta_open >= floor ? std::max(kept, floor) : kept;
}

}  // namespace midaas::synthesis
