#include "adapt/baseline/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "adapt/synthesis/design/mode_design.hpp"
#include "adapt/synthesis/model/closed_loop.hpp"
#include "adapt/synthesis/model/frequency_response.hpp"

namespace midaas::baseline {
namespace {

using cd = std::complex<double>;

Result<Eigen::Index> find(const std::vector<std::string>& names, const std::string& name,
                          const char* what) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    return make_error("notch comparison", std::string(what) + " '" + name + "' not in the model");
  }
  return static_cast<Eigen::Index>(it - names.begin());
}

cd transfer(const lti::StateSpace& sys, Eigen::Index out, Eigen::Index in, double w) {
  const Eigen::Index n = sys.A.rows();
  const Eigen::MatrixXcd M = cd(0.0, w) * Eigen::MatrixXcd::Identity(n, n) - sys.A.cast<cd>();
  const Eigen::VectorXcd x = M.partialPivLu().solve(sys.B.col(in).cast<cd>());
  return (sys.C.row(out).cast<cd>() * x).value() + sys.D(out, in);
}

}  // namespace

Result<double> midaas_phase_change_deg(const lti::StateSpace& open, const lti::StateSpace& closed,
                                       Eigen::Index output, Eigen::Index input, double w) {
  const cd a = transfer(open, output, input, w);
  const cd b = transfer(closed, output, input, w);
  if (std::abs(a) == 0.0)
    return make_error("notch comparison", "open-loop transfer is zero");
  return std::arg(b / a) * 180.0 / std::numbers::pi;
}

Result<Comparison> compare_with_notch(const lti::StateSpace& sys, const synthesis::GainSet& gains,
                                      const synthesis::Verdict& verdict,
                                      const ComparisonOptions& options) {
  Comparison c;
  for (const synthesis::ModeGain& m : gains.modes)
    c.notch_hz.push_back(m.target.frequency_hz);
  const SensorFilter filter(c.notch_hz, options.notch);
  for (const synthesis::ModeGain& m : gains.modes) {
    ModeComparison mc;
    mc.frequency_hz = m.target.frequency_hz;
    mc.damping_open = m.target.damping;
    mc.damping_notch = m.target.damping;
    mc.damping_midaas = verdict.closed_damping(m.target.pole);
    c.modes.push_back(mc);
  }
  c.rigid_change_midaas = verdict.rigid_max_relative_change;
  auto closed = synthesis::close_loop(sys, gains.G);
  if (!closed.ok())
    return closed.error();
  for (const RigidLoop& loop : options.loops) {
    auto out = find(sys.output_names, loop.output, "output");
    if (!out.ok())
      return out.error();
    auto in = find(sys.input_names, loop.input, "input");
    if (!in.ok())
      return in.error();
    LoopComparison lc;
    lc.loop = loop;
    for (double w : options.frequencies_rad_s) {
      LoopPhase p;
      p.w = w;
      const cd a = transfer(sys, *out, *in, w);
      const cd b = transfer(*closed, *out, *in, w);
      if (std::abs(a) == 0.0) {
        return make_error("notch comparison", loop.name + " loop: open-loop transfer " +
                                                  loop.output + "/" + loop.input + " is zero");
      }
      p.midaas_deg = std::arg(b / a) * 180.0 / std::numbers::pi;
      p.midaas_gain_change_db = 20.0 * std::log10(std::abs(b / a));
      p.notch_deg = filter.phase_deg(w);
      p.midaas_delay_s = -p.midaas_deg * std::numbers::pi / 180.0 / w;
      p.notch_delay_s = -p.notch_deg * std::numbers::pi / 180.0 / w;
      lc.at.push_back(p);
    }
    c.loops.push_back(lc);
  }
  return c;
}

}  // namespace midaas::baseline
