// `midaas model export`: writes the assembled aircraft model (A B C D, names, gust inputs Bw Dw,
// rigid-body output directions, the activity model: moderate-turbulence Dryden filter, sensor
// noise, actuator states and authority; mode list) to .mat or .json; `midaas model table`: prints
// the model's pole tables in the markdown form of plant_sim/docs/fa18c_model.md (how that
// document's tables are regenerated).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <string>

#include "adapt/lti/mat_file.hpp"
#include "adapt/lti/model_file.hpp"
#include "plant_sim/aircraft/aircraft_config.hpp"
#include "plant_sim/aircraft/aircraft_model.hpp"
#include "plant_sim/aircraft/model_report.hpp"
#include "tools/midaas/command.hpp"

namespace {

using midaas::plant::AircraftModel;

struct ModelOptions {
  std::string aircraft = "fa18c";
  std::string configuration;
  std::string condition;
  std::string damage = "none";
};

void add_model_options(CLI::App& cmd, ModelOptions& o) {
  cmd.add_option("--aircraft", o.aircraft, "aircraft config name (plant_sim/config/NAME.json)")
      ->capture_default_str();
  cmd.add_option("--config", o.configuration,
                 "stores configuration: full-stores (default), clean, asymmetric-store");
  cmd.add_option("--condition", o.condition,
                 "flight condition: ref (default), low-q, high-q, near-flutter");
  cmd.add_option("--damage", o.damage, "wing damage: none, left:LOSS, right:LOSS (LOSS 0..0.8)")
      ->capture_default_str();
}

AircraftModel build_or_fail(const ModelOptions& o) {
  auto config =
      midaas::plant::load_aircraft_config(midaas::plant::aircraft_config_path(o.aircraft));
  if (!config) {
    std::cerr << "midaas model: " << config.error().message << "\n";
    throw midaas::cli::CommandFailed(2);
  }
  auto damage = midaas::plant::parse_damage(o.damage);
  if (!damage) {
    std::cerr << "midaas model: " << damage.error().message << "\n";
    throw midaas::cli::CommandFailed(2);
  }
  auto model = midaas::plant::build_aircraft(*config, o.configuration, o.condition, *damage);
  if (!model) {
    std::cerr << "midaas model: " << model.error().message << "\n";
    throw midaas::cli::CommandFailed(2);
  }
  return std::move(model).value();
}

void fail_on(const midaas::Status& s) {
  if (!s) {
    std::cerr << "midaas model export: " << s.error().message << "\n";
    throw midaas::cli::CommandFailed(1);
  }
}

void write_mat(const AircraftModel& m, const std::filesystem::path& out) {
  auto w = midaas::lti::MatFileWriter::create(out);
  if (!w)
    fail_on(w.error());
  const auto& ss = m.continuous;
  fail_on(w->matrix("A", ss.A));
  fail_on(w->matrix("B", ss.B));
  fail_on(w->matrix("C", ss.C));
  fail_on(w->matrix("D", ss.D));
  fail_on(midaas::lti::write_disturbances(*w, m.gust_disturbances()));
  fail_on(w->matrix("rigid_outputs", m.rigid_body_outputs()));
  fail_on(midaas::lti::write_activity_model(*w, m.activity_model()));
  fail_on(w->scalar("Ts", 0.0));
  fail_on(w->strings("input_names", ss.input_names));
  fail_on(w->strings("output_names", ss.output_names));
  fail_on(w->strings("state_names", ss.state_names));
  std::vector<std::string> labels, symmetry;
  const auto n = static_cast<Eigen::Index>(m.modes.size());
  Eigen::MatrixXd hz(n, 1), zeta(n, 1), nominal_hz(n, 1), nominal_zeta(n, 1), states(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& mode = m.modes[static_cast<std::size_t>(i)];
    labels.push_back(mode.label);
    symmetry.emplace_back(to_string(mode.symmetry));
    hz(i) = mode.hz;
    zeta(i) = mode.damping;
    nominal_hz(i) = mode.nominal_hz;
    nominal_zeta(i) = mode.nominal_damping;
    states(i, 0) = mode.eta_state + 1;  // 1-based, as MATLAB indexes
    states(i, 1) = mode.eta_dot_state + 1;
    states(i, 2) = mode.lag_state + 1;
  }
  fail_on(w->strings("mode_labels", labels));
  fail_on(w->strings("mode_symmetry", symmetry));
  fail_on(w->matrix("mode_hz", hz));
  fail_on(w->matrix("mode_damping", zeta));
  fail_on(w->matrix("mode_nominal_hz", nominal_hz));
  fail_on(w->matrix("mode_nominal_damping", nominal_zeta));
  fail_on(w->matrix("mode_states", states));
  std::vector<std::string> rigid_names;
  Eigen::MatrixXd rigid(static_cast<Eigen::Index>(m.rigid_poles.size()), 2);
  for (std::size_t i = 0; i < m.rigid_poles.size(); ++i) {
    rigid_names.push_back(m.rigid_poles[i].name);
    rigid(static_cast<Eigen::Index>(i), 0) = m.rigid_poles[i].pole.real();
    rigid(static_cast<Eigen::Index>(i), 1) = m.rigid_poles[i].pole.imag();
  }
  fail_on(w->strings("rigid_pole_names", rigid_names));
  fail_on(w->matrix("rigid_poles", rigid));
  fail_on(w->strings("configuration", {m.configuration}));
  fail_on(w->strings("condition", {m.condition}));
  fail_on(w->close());
}

void write_json(const AircraftModel& m, const std::filesystem::path& out) {
  fail_on(midaas::lti::write_model(m.continuous, out, m.gust_disturbances(), m.rigid_body_outputs(),
                                   m.activity_model()));
  std::ifstream in(out);
  nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) {
    std::cerr << "midaas model export: " << out.string() << ": lti wrote no JSON object\n";
    throw midaas::cli::CommandFailed(1);
  }
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& mode : m.modes) {
    modes.push_back({{"label", mode.label},
                     {"symmetry", to_string(mode.symmetry)},
                     {"frequency_hz", mode.hz},
                     {"damping", mode.damping},
                     {"nominal_frequency_hz", mode.nominal_hz},
                     {"nominal_damping", mode.nominal_damping},
                     {"eta_state", mode.eta_state},
                     {"eta_dot_state", mode.eta_dot_state},
                     {"lag_state", mode.lag_state}});
  }
  doc["modes"] = modes;
  nlohmann::json rigid = nlohmann::json::array();
  for (const auto& r : m.rigid_poles) {
    rigid.push_back({{"name", r.name}, {"real", r.pole.real()}, {"imag", r.pole.imag()}});
  }
  doc["rigid_poles"] = rigid;
  doc["configuration"] = m.configuration;
  doc["condition"] = m.condition;
  std::ofstream o(out);
  o << doc.dump(1) << "\n";
  if (!o) {
    std::cerr << "midaas model export: cannot write " << out.string() << "\n";
    throw midaas::cli::CommandFailed(1);
  }
}

void setup(CLI::App& root) {
  CLI::App& model = midaas::cli::command_group(root, "model", "linear model tools");
  {
    auto* cmd = model.add_subcommand("export", "write the aircraft's linear model (.mat or .json)");
    auto o = std::make_shared<ModelOptions>();
    auto out = std::make_shared<std::string>();
    add_model_options(*cmd, *o);
    cmd->add_option("--out", *out, "output file (.mat or .json)")->required();
    cmd->callback([o, out] {
      const AircraftModel m = build_or_fail(*o);
      const std::filesystem::path path(*out);
      if (path.extension() == ".mat") {
        write_mat(m, path);
      } else if (path.extension() == ".json") {
        write_json(m, path);
      } else {
        std::cerr << "midaas model export: --out " << *out << ": extension must be .mat or .json\n";
        throw midaas::cli::CommandFailed(2);
      }
      std::fprintf(stderr, "wrote %s: %ld states, %ld inputs, %ld outputs, %zu structural modes\n",
                   out->c_str(), static_cast<long>(m.continuous.states()),
                   static_cast<long>(m.continuous.inputs()),
                   static_cast<long>(m.continuous.outputs()), m.modes.size());
    });
  }
  {
    auto* cmd = model.add_subcommand(
        "table", "print the aircraft's mode and rigid-body pole tables (markdown, for the doc)");
    auto o = std::make_shared<ModelOptions>();
    add_model_options(*cmd, *o);
    cmd->callback([o] {
      std::fputs(midaas::plant::pole_tables_markdown(build_or_fail(*o)).c_str(), stdout);
    });
  }
}

const midaas::cli::Registration reg{&setup};

}  // namespace
