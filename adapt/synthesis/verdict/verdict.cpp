#include "adapt/synthesis/verdict/verdict.hpp"

#include <algorithm>
#include <cmath>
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

double gain_norm_of(const Eigen::MatrixXd& G) {
  return G.size() == 0 ? 0.0 : G.jacobiSvd().singularValues()(0);
}

double damping_of(std::complex<double> pole) {
  const double mag = std::abs(pole);
  return mag > 0.0 ? -pole.real() / mag : 1.0;
}

double Verdict::closed_damping(std::complex<double> open) const {
  double z = std::nan("");
  for (const TrackedMode& t : structural) {
    if (std::abs(t.open - open) <= 1e-6 * std::abs(t.open))
      z = damping_of(t.closed);
  }
  return z;
}

double spill_over_least_damping(double zeta_open, double retained, double floor) {
  const double kept = retained * zeta_open;
  return zeta_open >= floor ? std::max(kept, floor) : kept;
}

}  // namespace midaas::synthesis
