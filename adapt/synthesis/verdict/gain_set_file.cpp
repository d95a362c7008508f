#include "adapt/synthesis/verdict/gain_set_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "adapt/lti/mat_file.hpp"

namespace midaas::synthesis {
namespace {

using nlohmann::json;

json finite_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json row(const Eigen::RowVectorXd& r) {
  json a = json::array();
  for (Eigen::Index i = 0; i < r.size(); ++i)
    a.push_back(r(i));
  return a;
}

json checks_json(const std::vector<Check>& checks) {
  json out = json::array();
  for (const Check& c : checks) {
    out.push_back({{"name", c.name},
                   {"passed", c.passed},
                   {"value", finite_or_null(c.value)},
                   {"limit", finite_or_null(c.limit)},
                   {"detail", c.detail}});
  }
  return out;
}

}  // namespace

json gain_set_to_json(const GainSet& gains, const Verdict& verdict) {
  json j;
  j["valid"] = verdict.valid;
  j["goals_met"] = verdict.goals_met() && gains.left_out.empty();
  j["convention"] = "u = -G y";
  j["input_names"] = gains.input_names;
  j["output_names"] = gains.output_names;
  json synth = json::array();
  for (Eigen::Index k : gains.synthesis_inputs)
    synth.push_back(k);
  j["synthesis_inputs"] = synth;
  json G = json::array();
  for (Eigen::Index i = 0; i < gains.G.rows(); ++i)
    G.push_back(row(gains.G.row(i)));
  j["G"] = G;
  json modes = json::array();
  for (const ModeGain& m : gains.modes) {
    json e;
    e["frequency_hz"] = m.target.frequency_hz;
    e["requested_hz"] = m.target.requested_hz;
    e["pole_open"] = {m.target.pole.real(), m.target.pole.imag()};
    e["damping_open"] = m.target.damping;
    e["pole_closed_design"] = {m.design.pole_closed.real(), m.design.pole_closed.imag()};
    e["rho"] = m.design.rho;
    e["rho_automatic"] = m.design.rho_automatic;
    e["kl_iterations"] = m.design.kl_iterations;
    e["sign_cycle"] = m.design.sign_cycle;
    e["kl_converged"] = m.design.kl_converged;  // false: a stalled K/L iteration's design
    e["status"] = goal_status_name(m.status);
    // The damping the verdict found with the whole set (null when it did not track the mode).
    const double closed = verdict.closed_damping(m.target.pole);
    e["damping_closed"] = std::isnan(closed) ? json(nullptr) : json(closed);
    e["binding"] = m.binding;
    e["K"] = row(m.K.transpose());
    e["L"] = row(m.L);
    modes.push_back(e);
  }
  j["modes"] = modes;
  json left_out = json::array();
  for (const LeftOutMode& l : gains.left_out) {
    left_out.push_back({{"frequency_hz", l.target.frequency_hz},
                        {"damping_open", l.target.damping},
                        {"reason", l.reason}});
  }
  j["left_out"] = left_out;
  j["notes"] = gains.notes;
  j["checks"] = checks_json(verdict.checks);
  j["goals"] = checks_json(verdict.goals);  // passed: the goal met
  return j;
}

Status write_gain_set(const std::filesystem::path& file, const GainSet& gains,
                      const Verdict& verdict) {
  if (!verdict.valid) {
    return make_error(file.string(), "refusing to write a gain set outside the safety envelope:\n" +
                                         verdict.failures());
  }
  auto writer = lti::MatFileWriter::create(file);
  if (!writer.ok())
    return writer.error();
  if (auto s = writer->matrix("G", gains.G); !s.ok())
    return s;
  if (!gains.input_names.empty()) {
    if (auto s = writer->strings("input_names", gains.input_names); !s.ok())
      return s;
  }
  if (!gains.output_names.empty()) {
    if (auto s = writer->strings("output_names", gains.output_names); !s.ok())
      return s;
  }
  if (auto s = writer->scalar("valid", 1.0); !s.ok())
    return s;
  if (auto s = writer->close(); !s.ok())
    return s;
  std::filesystem::path json_file = file;
  json_file.replace_extension(".json");
  std::ofstream out(json_file);
  if (!out)
    return make_error(json_file.string(), "cannot open for writing");
  out << gain_set_to_json(gains, verdict).dump(2) << "\n";
  if (!out)
    return make_error(json_file.string(), "write failed");
  return {};
}

}  // namespace midaas::synthesis
