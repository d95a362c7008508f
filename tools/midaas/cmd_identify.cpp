// `midaas identify --data run.mat|run.csv --order 30 [--block-rows s] [--truth m.mat]
//  [--validation-fraction f] --out id.mat`: subspace identification of a discrete model from a
// recorded run (midaas::ssid), with the fit report (singular values, poles in Hz and damping,
// VAF on the validation part, truth-mode errors) printed and the model written in the model
// format.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "adapt/lti/discretize.hpp"
#include "adapt/lti/modal.hpp"
#include "adapt/lti/model_file.hpp"
#include "adapt/ssid/fit_report.hpp"
#include "adapt/ssid/identify.hpp"
#include "adapt/ssid/run_record.hpp"
#include "tools/midaas/command.hpp"

namespace {

namespace ssid = midaas::ssid;
namespace lti = midaas::lti;

struct IdentifyCli {
  std::string data;
  std::string out;
  std::string truth;
  std::string config;
  std::string report;
  std::string inputs;
  std::string method;
  std::string stability;
  long order = -1;
  long block_rows = -1;
  double validation_fraction = 0.2;
};

[[noreturn]] void fail(const std::string& message, int code = 1) {
  std::cerr << "midaas identify: " << message << "\n";
  throw midaas::cli::CommandFailed(code);
}

void print_modes(const std::vector<lti::ModeRow>& rows) {
  std::printf("%5s  %10s  %8s  %-10s\n", "index", "freq [Hz]", "zeta", "class");
  for (const auto& r : rows) {
    std::printf("%5d  %10.4f  %8.4f  %-10s\n", r.index, r.frequency_hz, r.damping,
                lti::to_string(r.mode_class));
  }
}

void run(const IdentifyCli& cli) {
  const auto ends_with = [](const std::string& s, const std::string& e) {
    return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
  };
  ssid::IdentifyOptions o;
  if (!cli.config.empty()) {
    auto c = ssid::read_options(cli.config, o);
    if (!c)
      fail(c.error().message, 2);
    o = *c;
  }
  if (cli.order >= 0)
    o.order = cli.order;
  if (cli.block_rows >= 0)
    o.block_rows = cli.block_rows;
  if (!cli.method.empty())
    o.method = cli.method == "pi-moesp" ? ssid::Method::pi_moesp : ssid::Method::po_moesp;
  if (!cli.stability.empty()) {
    o.stability = cli.stability == "none" ? ssid::StabilityConstraint::none
                                          : ssid::StabilityConstraint::reflect;
  }
  const bool tty = isatty(fileno(stderr)) != 0;
  if (tty) {
    o.progress = [](std::string_view stage, double f) {
      std::fprintf(stderr, "\r  %-14.*s %5.1f %%", static_cast<int>(stage.size()), stage.data(),
                   100.0 * f);
      if (f >= 1.0)
        std::fprintf(stderr, "\n");
    };
  }

  if (!ends_with(cli.data, ".mat") && !ends_with(cli.data, ".csv"))
    fail(cli.data + ": unknown data format (expected .mat or .csv)", 2);
  // What is asked of the result is checked before the identification's work, not after it.
  if (!cli.out.empty() && !ends_with(cli.out, ".mat") && !ends_with(cli.out, ".json"))
    fail("--out " + cli.out + ": unknown model format (expected .mat or .json)", 2);
  for (const std::string& file : {cli.out, cli.report}) {
    const auto folder = std::filesystem::path(file).parent_path();
    if (!file.empty() && !folder.empty() && !std::filesystem::is_directory(folder))
      fail(file + ": folder " + folder.string() + " does not exist", 2);
  }
  std::optional<lti::StateSpace> truth;
  if (!cli.truth.empty()) {
    auto t = lti::read_model(cli.truth);
    if (!t)
      fail(t.error().message, 2);
    truth = std::move(t).value();
  }
  auto read = ssid::read_run_record(cli.data, cli.inputs);
  if (!read)
    fail(read.error().message);
  const ssid::RunRecord& rec = *read;
  const Eigen::Index total = rec.u.rows();
  const auto nval = static_cast<Eigen::Index>(std::floor(cli.validation_fraction * double(total)));
  const Eigen::Index nest = total - nval;
  const ssid::IoData all = ssid::io_of(rec.u, rec.y);
  const ssid::IoData est = ssid::slice(all, 0, nest);
  std::printf(
      "data: %s: N = %ld samples (%ld estimation, %ld validation), m = %ld, p = %ld, "
      "Ts = %g s\n",
      cli.data.c_str(), static_cast<long>(total), static_cast<long>(nest), static_cast<long>(nval),
      static_cast<long>(rec.u.cols()), static_cast<long>(rec.y.cols()), rec.Ts);

  const auto t0 = std::chrono::steady_clock::now();
  auto id = ssid::identify(est, rec.Ts, o);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!id)
    fail(cli.data + ": " + id.error().message);
  id->model.input_names = rec.input_names;  // each list empty or one name per channel
  id->model.output_names = rec.output_names;

  std::printf("method %s, output weighting %s, block rows s = %ld\nsingular values:",
              ssid::to_string(o.method), ssid::to_string(o.output_weighting),
              static_cast<long>(id->block_rows));
  const Eigen::Index shown =
      std::min<Eigen::Index>(id->singular_values.size(), 2 * id->svd_order + 6);
  for (Eigen::Index k = 0; k < shown; ++k) {
    std::printf("%s%.4g", k % 10 == 0 ? "\n  " : " ", id->singular_values(k));
  }
  std::printf(
      "\nsubspace step at order %ld, reduced by modal dominance (modes below %.2f Hz first) to "
      "%ld states (order %s)\n",
      static_cast<long>(id->svd_order), id->reduction_band_hz, static_cast<long>(id->order),
      o.order > 0 ? "given" : "from the largest gap");
  for (const auto& is : id->pole_issues) {
    std::printf("pole z = %.6f%+.6fi: %s -> %s\n", is.original.real(), is.original.imag(),
                is.reason.c_str(), is.action.c_str());
  }
  std::printf("\nidentified poles (continuous equivalents):\n");
  const auto modes = lti::modal_table(id->model);
  print_modes(modes);
  auto cont = lti::d2c(id->model);
  std::printf("continuous-time conversion (d2c): %s\n", cont ? "ok" : cont.error().message.c_str());

  nlohmann::json rep;
  auto fit_est = ssid::output_fit(id->model, est, id->x0);
  if (fit_est) {
    std::printf("\nVAF on the estimation data: mean %.2f %%, worst %.2f %%\n", fit_est->mean_vaf,
                fit_est->min_vaf);
    rep["vaf_estimation"] =
        std::vector<double>(fit_est->vaf.data(), fit_est->vaf.data() + fit_est->vaf.size());
  }
  if (nval > 2 * id->order) {
    auto fit_val = ssid::output_fit(id->model, ssid::slice(all, nest, nval));
    if (!fit_val)
      fail(fit_val.error().message);
    std::printf("VAF on the validation data (x0 estimated): mean %.2f %%, worst %.2f %%\n",
                fit_val->mean_vaf, fit_val->min_vaf);
    std::vector<std::pair<double, Eigen::Index>> worst;
    for (Eigen::Index c = 0; c < fit_val->vaf.size(); ++c)
      worst.push_back({fit_val->vaf(c), c});
    std::sort(worst.begin(), worst.end());
    std::printf("  worst outputs:");
    for (std::size_t k = 0; k < std::min<std::size_t>(5, worst.size()); ++k) {
      const auto c = static_cast<std::size_t>(worst[k].second);
      std::printf("  %s %.2f %%",
                  c < rec.output_names.size() ? rec.output_names[c].c_str()
                                              : ("y" + std::to_string(c)).c_str(),
                  worst[k].first);
    }
    std::printf("\n");
    rep["vaf_validation"] =
        std::vector<double>(fit_val->vaf.data(), fit_val->vaf.data() + fit_val->vaf.size());
  }

  if (truth) {
    std::printf("\ntruth %s: each truth mode and the nearest identified one\n", cli.truth.c_str());
    std::printf("%10s %8s %-10s | %10s %8s | %9s %9s\n", "f [Hz]", "zeta", "class", "f_id [Hz]",
                "zeta_id", "df [%]", "dzeta");
    for (const auto& mm : ssid::match_modes(lti::modal_table(*truth), modes)) {
      std::printf("%10.4f %8.4f %-10s | %10.4f %8.4f | %9.3f %9.4f\n", mm.truth.frequency_hz,
                  mm.truth.damping, lti::to_string(mm.truth.mode_class), mm.identified.frequency_hz,
                  mm.identified.damping, mm.frequency_error_percent, mm.damping_error);
    }
  }
  std::printf("\ntiming: %.3f s total (correlation %.3f, subspace %.3f, least squares %.3f)\n",
              secs, id->seconds_correlation, id->seconds_subspace, id->seconds_least_squares);

  if (!cli.out.empty()) {
    if (auto st = lti::write_model(id->model, cli.out); !st)
      fail(st.error().message);
    std::printf("wrote %s (discrete, Ts = %g s, %ld states)\n", cli.out.c_str(), id->model.Ts,
                static_cast<long>(id->order));
  }
  if (!cli.report.empty()) {
    rep["singular_values"] = std::vector<double>(
        id->singular_values.data(), id->singular_values.data() + id->singular_values.size());
    rep["order"] = id->order;
    rep["block_rows"] = id->block_rows;
    nlohmann::json poles = nlohmann::json::array();
    for (const auto& r : modes) {
      poles.push_back({{"frequency_hz", r.frequency_hz},
                       {"damping", r.damping},
                       {"class", lti::to_string(r.mode_class)}});
    }
    rep["modes"] = poles;
    rep["seconds"] = secs;
    std::ofstream f(cli.report);
    f << rep.dump(2) << "\n";
    if (!f)
      fail(cli.report + ": cannot write");
  }
}

void setup(CLI::App& root) {
  auto cli = std::make_shared<IdentifyCli>();
  CLI::App* cmd = root.add_subcommand(
      "identify", "Identify a discrete state-space model from a recorded run (subspace, PO-MOESP)");
  cmd->add_option("--data", cli->data, "Run record: .mat (u N x m, y N x p, Ts) or .csv")
      ->required();
  cmd->add_option("--order", cli->order, "Model order n (0: from the singular-value gap)")
      ->check(CLI::Range(0L, 100000L));
  cmd->add_option("--block-rows", cli->block_rows,
                  "Block rows s (default: see adapt/ssid/README.md)")
      ->check(CLI::Range(0L, 100000L));
  cmd->add_option("--truth", cli->truth, "Truth model: match each of its modes");
  cmd->add_option("--validation-fraction", cli->validation_fraction,
                  "Final fraction of the record held out for validation")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.9));
  cmd->add_option("--inputs", cli->inputs,
                  "Comma-separated input channels (CSV columns, default *_cmd; .mat: names in "
                  "input_names, default all columns of u)");
  cmd->add_option("--method", cli->method, "po-moesp (default) or pi-moesp")
      ->check(CLI::IsMember({"po-moesp", "pi-moesp"}));
  cmd->add_option("--stability", cli->stability, "reflect (default) or none")
      ->check(CLI::IsMember({"reflect", "none"}));
  cmd->add_option("--config", cli->config, "JSON file of identification options");
  cmd->add_option("--report", cli->report, "Also write the fit report as JSON");
  cmd->add_option("--out", cli->out, "Identified model (.mat or .json model format)");
  cmd->callback([cli] { run(*cli); });
}

const midaas::cli::Registration reg{&setup};

}  // namespace
