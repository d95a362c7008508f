#include "adapt/envelope/spill_over.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "adapt/synthesis/verdict/report_text.hpp"

namespace midaas::envelope {

double required_damping(double zeta_open, const SpillOverRule& rule) {
  return synthesis::spill_over_least_damping(zeta_open, rule.retained, rule.floor);
}

SpillOver spill_over(const std::vector<synthesis::TrackedMode>& modes, const SpillOverRule& rule,
                     bool judge_targets) {
  SpillOver out{std::numeric_limits<double>::infinity(), "no other structural mode", 0};
  for (const synthesis::TrackedMode& t : modes) {
    if (t.target && !judge_targets)
      continue;
    const double z0 = -t.open.real() / std::abs(t.open);
    const double z = -t.closed.real() / std::abs(t.closed);
    const double need = required_damping(z0, rule);
    ++out.judged;
    const double margin = z - need + synthesis::kDampingRoundoff;
    if (!(margin >= out.worst_margin)) {  // a NaN pole is the worst there is
      out.worst_margin = std::isnan(margin) ? -std::numeric_limits<double>::infinity() : margin;
      out.worst = synthesis::hz_of(t.open) + ": zeta " + synthesis::significant(z0) + " -> " +
                  synthesis::significant(z) + " (needs " + synthesis::significant(need) + ")";
    }
  }
  return out;
}

}  // namespace midaas::envelope
