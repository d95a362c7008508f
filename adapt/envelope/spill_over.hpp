#pragma once
// Bounded spill-over (ALGORITHM.md section 10): every structural mode that is not a target keeps
// at least `retained` of its open-loop damping (2/3: its resonance peak, ~ 1/zeta, grows by at
// most half), and a mode that met the airworthiness floor in open loop (MIL-A-8870C: g = 2 zeta
// >= 0.03, zeta 0.015) still meets it.

#include <string>
#include <vector>

#include "adapt/synthesis/verdict/verdict.hpp"

namespace midaas::envelope {

struct SpillOverRule {
  double retained = 2.0 / 3.0;
  double floor = 0.015;
};

// The least closed-loop damping a mode of open-loop damping zeta_open may keep.
double required_damping(double zeta_open, const SpillOverRule& rule);

struct SpillOver {
  double worst_margin;  // min over the judged modes of zeta_closed - required (>= 0: inside)
  std::string worst;    // that mode, "12.6 Hz: zeta 0.031 -> 0.018 (needs 0.0207)"
  int judged = 0;
};

// Over the modes not flagged as targets (all of them when judge_targets).
SpillOver spill_over(const std::vector<synthesis::TrackedMode>& modes, const SpillOverRule& rule,
                     bool judge_targets = false);

}  // namespace midaas::envelope
