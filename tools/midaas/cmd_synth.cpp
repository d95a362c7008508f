// `midaas synth --model M.mat [--modes auto | 5.6,8.0,9.8] [--rho R] [--config cfg.json]
//  [--disturbances NOMINAL.mat] [--rigid-outputs NOMINAL.mat] [--check-on NOMINAL.mat ...]
//  [--out G.mat] [--plots DIR]`: MIDAAS gain synthesis (midaas::synthesis) for the best damping
// inside the safety envelope (midaas::envelope), its verdict, and the notch baseline side by side
// (midaas::baseline). Writes G only for a set inside the envelope.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "adapt/baseline/comparison.hpp"
#include "adapt/envelope/candidate_envelope.hpp"
#include "adapt/envelope/nominal_model_file.hpp"
#include "adapt/envelope/safe_design.hpp"
#include "adapt/envelope/validation.hpp"
#include "adapt/lti/discretize.hpp"
#include "adapt/lti/model_file.hpp"
#include "adapt/synthesis/design/synthesis_options.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "adapt/synthesis/model/closed_loop.hpp"
#include "adapt/synthesis/model/frequency_response.hpp"
#include "adapt/synthesis/verdict/gain_set_file.hpp"
#include "tools/midaas/command.hpp"

namespace {

namespace syn = midaas::synthesis;
namespace env = midaas::envelope;
namespace base = midaas::baseline;
namespace lti = midaas::lti;
using cd = std::complex<double>;
using Clock = std::chrono::steady_clock;

// Exit codes: 0 a safe set meeting every damping goal; 5 a safe set that misses some goal (each
// mode says why; written when --out is given); 4 no safe set (nothing written); 3 synthesis
// failed; 2 bad input.
constexpr int kPartialSet = 5;
constexpr int kNoSafeSet = 4;
[[noreturn]] void fail(const std::string& message, int code) {
  std::cerr << "midaas synth: " << message << "\n";
  throw midaas::cli::CommandFailed(code);
}

struct SynthCli {
  std::string model, modes, config, disturbances, rigid_outputs, out, plots, tradeoff;
  std::vector<std::string> check_on;
  double rho = 0.0;
};

double hz(cd p) {
  return std::abs(p) / (2.0 * std::numbers::pi);
}

std::vector<double> parse_modes(const std::string& text) {
  std::vector<double> out;
  if (text == "auto")
    return out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      const double f = std::stod(item, &used);
      if (used != item.size() || !(f > 0.0))
        throw std::invalid_argument(item);
      out.push_back(f);
    } catch (const std::exception&) {
      fail("--modes: '" + item + "' is not a positive frequency in Hz (use auto or e.g. 5.6,8.0)",
           2);
    }
  }
  if (out.empty())
    fail("--modes: empty list", 2);
  return out;
}

// The synthesis plots' script (MIDAAS_PLOT_SCRIPT overrides it) or another tools/ script.
std::filesystem::path plot_script(const std::string& name = "plot_synthesis.py") {
  if (const char* env = std::getenv("MIDAAS_PLOT_SCRIPT"); env && name == "plot_synthesis.py")
    return env;
  return midaas::cli::tools_script(name);
}

// --tradeoff DIR: each target's front (tradeoff_fronts) as a table, DIR/tradeoff.json and a PNG.
void write_tradeoff(const std::string& dir, const lti::StateSpace& sys,
                    const syn::SynthesisOptions& options, const lti::Disturbances& disturbances,
                    const Eigen::MatrixXd& rigid_outputs, const syn::CandidateJudge& judge) {
  auto fronts = syn::tradeoff_fronts(sys, options, disturbances, rigid_outputs, judge);
  if (!fronts.ok())
    fail("trade-off fronts: " + fronts.error().message, 3);
  std::filesystem::create_directories(dir);
  nlohmann::json all = nlohmann::json::array();
  for (const auto& f : *fronts) {
    std::printf("\ntrade-off front, %.3f Hz (zeta open %.4f):\n", f.target.frequency_hz,
                f.target.damping);
    std::printf("  %10s %8s %10s %12s %10s  %s\n", "rho", "zeta", "||K||", "spill margin",
                "activity", "envelope");
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : f.points) {
      std::printf("  %10.3g %8.4f %10.4g %12.4f %9.1f%%  %s\n", p.rho, p.zeta, p.gain_norm,
                  p.judgement.spill_margin, 100.0 * p.judgement.activity_share,
                  p.judgement.safe ? "inside" : ("outside: " + p.judgement.binding).c_str());
      pts.push_back({{"rho", p.rho},
                     {"zeta", p.zeta},
                     {"gain_norm", p.gain_norm},
                     {"spill_margin", std::isfinite(p.judgement.spill_margin)
                                          ? nlohmann::json(p.judgement.spill_margin)
                                          : nlohmann::json(nullptr)},
                     {"activity_share", p.judgement.activity_share},
                     {"safe", p.judgement.safe},
                     {"binding", p.judgement.binding}});
    }
    all.push_back({{"frequency_hz", f.target.frequency_hz},
                   {"damping_open", f.target.damping},
                   {"points", pts}});
  }
  const auto file = std::filesystem::path(dir) / "tradeoff.json";
  std::ofstream(file) << nlohmann::json{{"fronts", all},
                                        {"target_damping", options.target_damping},
                                        {"activity_sigmas", options.validation.activity_sigmas},
                                        {"activity_authority_share",
                                         options.validation.activity_authority_share}}
                             .dump(1)
                      << "\n";
  const std::string cmd = "/usr/bin/python3 '" + plot_script("plot_tradeoff.py").string() + "' '" +
                          file.string() + "' '" + dir + "'";
  if (std::system(cmd.c_str()) != 0)
    std::cout << "(front plot skipped: " << cmd << " failed)\n";
}

nlohmann::json bode(const std::vector<double>& w, const std::vector<cd>& h) {
  nlohmann::json mag = nlohmann::json::array(), ph = nlohmann::json::array();
  for (const cd& v : h) {
    mag.push_back(20.0 * std::log10(std::max(std::abs(v), 1e-300)));
    ph.push_back(std::arg(v) * 180.0 / std::numbers::pi);
  }
  return {{"w", w}, {"mag_db", mag}, {"phase_deg", ph}};
}

void write_plots(const std::string& dir, const lti::StateSpace& sys, const syn::GainSet& gains,
                 const base::Comparison* cmp, const base::ComparisonOptions& copt) {
  std::filesystem::create_directories(dir);
  auto closed = syn::close_loop(sys, gains.G);
  if (!closed.ok())
    fail(closed.error().message, 3);
  nlohmann::json data;
  auto poles = [](const Eigen::MatrixXd& A) {
    const Eigen::VectorXcd e = A.eigenvalues();
    nlohmann::json re = nlohmann::json::array(), im = nlohmann::json::array();
    for (Eigen::Index i = 0; i < e.size(); ++i) {
      re.push_back(e(i).real());
      im.push_back(e(i).imag());
    }
    return nlohmann::json{{"re", re}, {"im", im}};
  };
  data["poles_open"] = poles(sys.A);
  data["poles_closed"] = poles(closed->A);
  nlohmann::json targets = nlohmann::json::array();
  for (const auto& m : gains.modes) {
    targets.push_back({{"re", m.target.pole.real()}, {"im", m.target.pole.imag()}});
  }
  data["targets"] = targets;
  const std::vector<double> w = syn::log_grid(0.1, 1000.0, 800);
  auto fr_open = syn::FrequencyResponse::create(sys);
  auto fr_closed = syn::FrequencyResponse::create(closed.value());
  if (!fr_open.ok() || !fr_closed.ok())
    fail("frequency response failed", 3);
  nlohmann::json blended = nlohmann::json::array();
  for (const auto& m : gains.modes) {
    std::vector<cd> h;
    for (double wi : w) {
      cd acc = 0.0;
      for (Eigen::Index k = 0; k < m.K.size(); ++k) {
        if (m.K(k) == 0.0)
          continue;
        acc += m.K(k) * (m.L.cast<cd>() * fr_open->column(k, wi)).value();
      }
      h.push_back(acc);
    }
    nlohmann::json b = bode(w, h);
    b["frequency_hz"] = m.target.frequency_hz;
    blended.push_back(b);
  }
  data["blended_loops"] = blended;
  nlohmann::json rigid = nlohmann::json::array();
  if (cmp) {
    const base::SensorFilter filter(cmp->notch_hz, copt.notch);
    for (const auto& lc : cmp->loops) {
      const int out = static_cast<int>(
          std::find(sys.output_names.begin(), sys.output_names.end(), lc.loop.output) -
          sys.output_names.begin());
      const int in = static_cast<int>(
          std::find(sys.input_names.begin(), sys.input_names.end(), lc.loop.input) -
          sys.input_names.begin());
      std::vector<cd> ho, hc, hn;
      for (double wi : w) {
        ho.push_back(fr_open->entry(out, in, wi));
        hc.push_back(fr_closed->entry(out, in, wi));
        hn.push_back(ho.back() * filter.response(wi));
      }
      rigid.push_back({{"name", lc.loop.name},
                       {"label", lc.loop.output + " / " + lc.loop.input},
                       {"open", bode(w, ho)},
                       {"midaas", bode(w, hc)},
                       {"notch", bode(w, hn)}});
    }
  }
  data["rigid_loops"] = rigid;
  const auto data_file = std::filesystem::path(dir) / "synthesis_plot_data.json";
  std::ofstream(data_file) << data.dump() << "\n";
  const std::string cmd = "/usr/bin/python3 '" + plot_script().string() + "' '" +
                          data_file.string() + "' '" + dir + "'";
  // The gain file is already written: a missing plotting stack costs the plots, not the set.
  if (std::system(cmd.c_str()) != 0) {
    std::cout << "(plots skipped: " << cmd << " failed)\n";
    return;
  }
  std::cout << "plots written to " << dir << "\n";
}

// --rigid-outputs FILE: the rigid-body output directions a model over the same sensors declares
// (the nominal export's, from the sensor positions; the model itself may be FILE).
Eigen::MatrixXd borrowed_rigid_outputs(const std::string& file, const lti::StateSpace& design) {
  auto donor = env::read_sensor_donor("--rigid-outputs", file, design);
  if (!donor.ok())
    fail(donor.error().message, 2);
  auto r = lti::read_rigid_outputs(file, donor.value());
  if (!r.ok())
    fail(r.error().message, 2);
  if (r->cols() == 0)
    fail("--rigid-outputs " + file + ": declares no rigid_outputs", 2);
  return std::move(r).value();
}

// --check-on FILE (and --disturbances FILE): a model over the same sensors on which the set must
// lie inside the envelope too (the nominal export for a set designed on an identified model).
env::NominalModel nominal_model(const std::string& flag, const std::string& file,
                                const lti::StateSpace& design) {
  auto n = env::read_nominal_model(flag, file, design);
  if (!n.ok())
    fail(n.error().message, 2);
  return std::move(n).value();
}

// Per target: goal met, the best safe damping and what binds, or left out and why.
void print_goal_report(const syn::GainSet& gains, const syn::Verdict& verdict) {
  std::cout << "\ndamping goals:\n";
  for (const auto& m : gains.modes) {
    const double z = verdict.closed_damping(m.target.pole);
    std::printf("  %7.3f Hz  %-9s zeta %.4f -> %.4f", m.target.frequency_hz,
                syn::goal_status_name(m.status), m.target.damping, z);
    if (m.status != syn::GoalStatus::met)
      std::printf("  (bound: %s)", m.binding.c_str());
    std::printf("\n");
  }
  for (const auto& l : gains.left_out) {
    std::printf("  %7.3f Hz  %-9s zeta %.4f  (%s)\n", l.target.frequency_hz,
                syn::goal_status_name(syn::GoalStatus::left_out), l.target.damping,
                l.reason.c_str());
  }
}

void run(const SynthCli& cli) {
  const auto t_all = Clock::now();
  auto sys = lti::read_model(cli.model);
  if (!sys.ok())
    fail(sys.error().message, 2);
  auto disturbances = lti::read_disturbances(cli.model, sys.value());
  if (!disturbances.ok())
    fail(disturbances.error().message, 2);
  if (sys->Ts > 0.0) {
    // An identified model is discrete; synthesis works in continuous time (ALGORITHM.md 7). The
    // disturbances convert with the inputs (inverse ZOH of [B Bw]).
    auto cont = lti::d2c(lti::with_disturbance_inputs(sys.value(), disturbances.value()));
    if (!cont.ok())
      fail(cli.model + ": discrete model (Ts = " + std::to_string(sys->Ts) +
               " s) has no continuous equivalent: " + cont.error().message,
           2);
    std::cout << cli.model << ": discrete (Ts = " << sys->Ts
              << " s), converted to continuous time (inverse ZOH) for synthesis\n";
    if (auto s = lti::split_disturbance_inputs(cont.value(), sys->inputs(), disturbances.value());
        !s) {
      fail(cli.model + ": " + s.error().message, 2);
    }
    sys = std::move(cont);
  }
  if (!cli.disturbances.empty()) {
    if (!disturbances->empty())
      fail(cli.model + " declares its own disturbance inputs; --disturbances would replace them",
           2);
    // The nominal aircraft's gusts for an identified model, which cannot know them.
    auto donor = env::read_sensor_donor("--disturbances", cli.disturbances, sys.value());
    if (!donor.ok())
      fail(donor.error().message, 2);
    auto declared = lti::read_disturbances(cli.disturbances, donor.value());
    if (!declared.ok())
      fail(declared.error().message, 2);
    auto w = env::borrowed_disturbances("--disturbances " + cli.disturbances, declared.value(),
                                        sys.value());
    if (!w.ok())
      fail(w.error().message, 2);
    disturbances = std::move(w).value();
  }
  if (!disturbances->empty()) {
    std::cout << "disturbance inputs kept out of every blend (L Dw = 0):";
    for (Eigen::Index k = 0; k < disturbances->count(); ++k)
      std::cout << " " << lti::disturbance_name(disturbances.value(), k);
    std::cout << (cli.disturbances.empty() ? "" : " (from " + cli.disturbances + ")") << "\n";
  }
  Eigen::MatrixXd rigid_outputs(sys->outputs(), 0);
  if (!cli.rigid_outputs.empty()) {
    rigid_outputs = borrowed_rigid_outputs(cli.rigid_outputs, sys.value());
    std::cout << "rigid-body output directions kept out of every blend (L R = 0): "
              << lti::rigid_output_basis(rigid_outputs).cols() << " from " << cli.rigid_outputs
              << "\n";
  }
  std::vector<env::NominalModel> nominal;
  for (const std::string& file : cli.check_on)
    nominal.push_back(nominal_model("--check-on", file, sys.value()));
  auto activity = lti::read_activity_model(cli.model, sys.value(), disturbances->count());
  if (!activity.ok())
    fail(activity.error().message, 2);
  syn::SynthesisOptions options;
  if (!cli.config.empty()) {
    auto o = syn::load_options(cli.config);
    if (!o.ok())
      fail(o.error().message, 2);
    options = o.value();
  }
  if (!cli.modes.empty())  // else the config's (automatic by default)
    options.targets.frequencies_hz = parse_modes(cli.modes);
  if (cli.rho != 0.0) {
    if (!(cli.rho > 0.0))
      fail("--rho must be positive", 2);
    options.rho = cli.rho;
  }
  if (auto s = syn::check_model_shapes(sys.value(), cli.model); !s.ok())
    fail(s.error().message, 2);
  if (!cli.tradeoff.empty()) {
    auto e = env::CandidateEnvelope::create(sys.value(), disturbances.value(), activity.value(),
                                            nominal, options);
    if (!e.ok())
      fail(e.error().message, 2);
    write_tradeoff(cli.tradeoff, sys.value(), options, disturbances.value(), rigid_outputs,
                   e->judge());
  }
  auto designed = env::design_inside_envelope(sys.value(), disturbances.value(), rigid_outputs,
                                              activity.value(), nominal, options);
  if (!designed.ok())
    fail(designed.error().message + " (no gain file written)", 3);
  if (!designed->margin_retry_failures.empty()) {
    std::cout << "outside the envelope for loop margins alone: searched again with them judged\n"
              << designed->margin_retry_failures;
  }
  const double t_synth = designed->seconds_synthesis, t_valid = designed->seconds_validation;
  const syn::GainSet* gains = &designed->gains;
  const syn::Verdict& verdict = designed->verdict;
  auto t0 = Clock::now();
  const base::ComparisonOptions copt;
  auto cmp = base::compare_with_notch(sys.value(), *gains, verdict, copt);
  const double t_base = std::chrono::duration<double>(Clock::now() - t0).count();

  const auto& s = sys.value();
  std::cout << std::setprecision(4);
  std::cout << "MIDAAS synthesis: " << cli.model << " (" << s.A.rows() << " states, " << s.B.cols()
            << " inputs, " << s.C.rows() << " outputs; synthesis inputs:";
  for (auto k : gains->synthesis_inputs) {
    std::cout << " " << (s.input_names.empty() ? std::to_string(k) : s.input_names[size_t(k)]);
  }
  std::cout << ")\n\n";
  std::printf("%-8s %9s %11s %11s %11s %10s %6s %6s  %s\n", "mode", "f [Hz]", "zeta open",
              "zeta closed", "zeta notch", "rho", "K/L", "LQR", "notes");
  for (size_t i = 0; i < gains->modes.size(); ++i) {
    const auto& m = gains->modes[i];
    const double z_closed = verdict.closed_damping(m.target.pole);
    std::string notes = m.design.rho_automatic ? "rho auto" : "rho fixed";
    if (m.design.blend == syn::BlendRule::modal_filter)
      notes += ", modal filter";
    if (m.design.sign_cycle)
      notes += ", sign cycle (poorly isolated)";
    if (m.design.lyapunov_path == syn::LyapunovPath::bartels_stewart)
      notes += ", BS fallback";
    if (m.target.requested_hz > 0.0) {
      std::ostringstream r;
      r << std::setprecision(4) << ", asked " << m.target.requested_hz << " Hz";
      notes += r.str();
    }
    std::printf("%-8zu %9.3f %11.4f %11.4f %11.4f %10.3g %6d %6d  %s\n", i + 1,
                m.target.frequency_hz, m.target.damping, z_closed, m.target.damping, m.design.rho,
                m.design.kl_iterations, m.design.lqr_iterations, notes.c_str());
  }
  for (const std::string& note : gains->notes)
    std::cout << "note: " << note << "\n";
  std::cout << "\nrigid-body poles: max relative change " << verdict.rigid_max_relative_change
            << " (notch: 0, filter outside the airframe)\n";
  const syn::TrackedMode* least = nullptr;
  for (const auto& t : verdict.structural) {
    if (t.target)
      continue;
    if (!least || syn::damping_of(t.open) < syn::damping_of(least->open))
      least = &t;
  }
  if (least) {
    std::cout << "least-damped other structural mode: " << hz(least->open) << " Hz, zeta "
              << syn::damping_of(least->open) << " -> " << syn::damping_of(least->closed) << "\n";
  }
  std::cout << "||G||_2 = " << verdict.gain_norm << "\n\n";
  if (cmp.ok()) {
    std::printf("%-6s %-26s %7s %12s %12s %12s %12s\n", "loop", "path", "w", "MIDAAS deg",
                "notch deg", "MIDAAS ms", "notch ms");
    for (const auto& lc : cmp->loops) {
      for (const auto& p : lc.at) {
        std::printf("%-6s %-26s %7.2f %12.4f %12.4f %12.4f %12.4f\n", lc.loop.name.c_str(),
                    (lc.loop.output + "->" + lc.loop.input).c_str(), p.w, p.midaas_deg, p.notch_deg,
                    1e3 * p.midaas_delay_s, 1e3 * p.notch_delay_s);
      }
    }
  } else {
    std::cout << "notch comparison skipped: " << cmp.error().message << "\n";
  }
  std::cout << "\nloop margins at the actuator inputs (one loop broken at a time):\n";
  for (size_t i = 0; i < verdict.input_margins.size(); ++i) {
    const auto k = gains->synthesis_inputs[i];
    const auto& m = verdict.input_margins[i];
    std::cout << "  " << (s.input_names.empty() ? std::to_string(k) : s.input_names[size_t(k)])
              << ": GM " << m.gain_margin_db << " dB, PM " << m.phase_margin_deg
              << " deg, peak |L| " << m.peak_gain << "\n";
  }
  std::cout << "\nstage times [ms]:";
  for (const auto& st : gains->times)
    std::cout << " " << st.stage << " " << 1e3 * st.seconds << ";";
  std::cout << " synthesis total " << 1e3 * t_synth << "; validation " << 1e3 * t_valid
            << "; notch comparison " << 1e3 * t_base << "\n";

  for (const auto& a : verdict.activity) {
    std::cout << "surface activity added by G, " << a.surface << ": RMS " << a.position_rms
              << " rad (authority " << a.position_authority << "), " << a.rate_rms
              << " rad/s (authority " << a.rate_authority << ")\n";
  }
  print_goal_report(*gains, verdict);
  if (gains->modes.empty())
    fail("no target can gain damping inside the envelope (no gain file written)", kNoSafeSet);
  if (!verdict.valid) {
    fail("outside the safety envelope (no gain file written):\n" + verdict.failures(), kNoSafeSet);
  }
  std::cout << "safety envelope: all " << verdict.checks.size() << " checks passed\n";
  if (!cli.out.empty()) {
    if (auto w = syn::write_gain_set(cli.out, *gains, verdict); !w.ok()) {
      fail(w.error().message, 3);
    }
    std::filesystem::path j = cli.out;
    j.replace_extension(".json");
    std::cout << "wrote " << cli.out << " (G " << gains->G.rows() << "x" << gains->G.cols()
              << ") and " << j.string() << "\n";
  }
  if (!cli.plots.empty())
    write_plots(cli.plots, s, *gains, cmp.ok() ? &cmp.value() : nullptr, copt);
  std::cout << "total " << 1e3 * std::chrono::duration<double>(Clock::now() - t_all).count()
            << " ms\n";
  if (!verdict.goals_met() || !gains->left_out.empty()) {
    std::cout << "safe set" << (cli.out.empty() ? "" : " written")
              << "; some damping goals not met\n";
    throw midaas::cli::CommandFailed(kPartialSet);
  }
}

void setup(CLI::App& root) {
  auto cli = std::make_shared<SynthCli>();
  CLI::App* cmd = root.add_subcommand("synth", "MIDAAS gain synthesis, validation, notch baseline");
  cmd->add_option("--model", cli->model, "model file (.mat or .json)")->required();
  cmd->add_option("--modes", cli->modes,
                  "auto, or target frequencies in Hz: 5.6,8.0,9.8 (default: the config's "
                  "targets, automatic unless it lists frequencies)");
  cmd->add_option("--rho", cli->rho, "fixed LQR weight (default: chosen per mode)");
  cmd->add_option("--config", cli->config, "synthesis config JSON (defaults in README)");
  cmd->add_option(
      "--disturbances", cli->disturbances,
      "model file whose disturbance feed-through Dw (same sensors) the blends keep out, "
      "e.g. the nominal aircraft's gusts for an identified model");
  cmd->add_option(
      "--check-on", cli->check_on,
      "model file (same sensors) on which the set must lie inside the envelope too, "
      "e.g. the nominal exports for a set designed on an identified model (repeatable)");
  cmd->add_option("--rigid-outputs", cli->rigid_outputs,
                  "model file whose rigid-body output directions rigid_outputs (same sensors) the "
                  "blends keep out, e.g. the nominal export for an identified model");
  cmd->add_option("--out", cli->out, "gain file (.mat; a .json is written beside it)");
  cmd->add_option("--plots", cli->plots, "directory for PNG pole maps and Bode plots");
  cmd->add_option("--tradeoff", cli->tradeoff,
                  "directory for each target's trade-off front (damping against spill-over "
                  "margin, surface activity and ||K||): table, tradeoff.json, tradeoff.png");
  cmd->callback([cli] { run(*cli); });
}

const midaas::cli::Registration reg{&setup};

}  // namespace
