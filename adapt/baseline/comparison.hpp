#pragma once
// MIDAAS against the notch baseline, side by side (ALGORITHM.md section 9).
//
// Phase penalty at w, in degrees (negative = lag):
// - notch: the phase of the notch + roll-off filter N(jw) R(jw) that sits in the sensor path of
//   the rigid-body loop;
// - MIDAAS: the phase change of the rigid-body loop transfer function (e.g. cg_q / stabilator_cmd)
//   caused by closing the MIDAAS loop: arg(T_closed(jw)) - arg(T_open(jw)).
// Equivalent delay tau = -phase / w (seconds).

#include <string>
#include <vector>

#include "adapt/baseline/notch_filter.hpp"
#include "adapt/lti/state_space.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "adapt/synthesis/verdict/verdict.hpp"
#include "platform/core/result.hpp"

namespace midaas::baseline {

struct RigidLoop {
  std::string name;    // pitch, roll, yaw
  std::string output;  // c.g. sensor
  std::string input;   // surface command
};

struct ComparisonOptions {
  NotchOptions notch;
  std::vector<RigidLoop> loops{{"pitch", "cg_q", "stabilator_cmd"},
                               {"roll", "cg_p", "aileron_cmd"},
                               {"yaw", "cg_r", "rudder_cmd"}};
  std::vector<double> frequencies_rad_s{2.5, 4.5};  // the paper's roll and pitch bandwidths
};

struct LoopPhase {
  double w = 0.0;
  double midaas_deg = 0.0;
  double notch_deg = 0.0;
  double midaas_delay_s = 0.0;
  double notch_delay_s = 0.0;
  double midaas_gain_change_db = 0.0;  // |T_closed / T_open| at w
};

struct LoopComparison {
  RigidLoop loop;
  std::vector<LoopPhase> at;
};

struct ModeComparison {
  double frequency_hz = 0.0;
  double damping_open = 0.0;
  double damping_midaas = 0.0;
  double damping_notch = 0.0;  // a notch removes the mode from the loop; it adds no damping
};

struct Comparison {
  std::vector<double> notch_hz;
  std::vector<ModeComparison> modes;
  std::vector<LoopComparison> loops;
  double rigid_change_midaas = 0.0;
  double rigid_change_notch = 0.0;  // the filter is outside the bare airframe: no change
};

// Loops whose channel names are missing from the model are an error naming them.
Result<Comparison> compare_with_notch(const lti::StateSpace& sys, const synthesis::GainSet& gains,
                                      const synthesis::Verdict& verdict,
                                      const ComparisonOptions& options);

// arg(T_closed / T_open) in degrees for one loop at w.
Result<double> midaas_phase_change_deg(const lti::StateSpace& open, const lti::StateSpace& closed,
                                       Eigen::Index output, Eigen::Index input, double w);

}  // namespace midaas::baseline
