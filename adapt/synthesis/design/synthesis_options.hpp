#pragma once
// Every tunable number of the synthesis, with its default (documented in README.md). Loaded from
// an optional JSON file; keys missing from the file keep their defaults, unknown keys are errors.

#include <Eigen/Dense>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "adapt/synthesis/blend/output_blend.hpp"
#include "adapt/synthesis/lqr/output_feedback_lqr.hpp"
#include "adapt/synthesis/model/canonical_basis.hpp"
#include "platform/core/result.hpp"

namespace midaas::synthesis {

struct TargetSelection {
  double band_min_hz = 3.0;  // automatic targets: structural modes in this band ...
  double band_max_hz = 12.0;
  double damping_threshold = 0.025;    // ... with open-loop damping below this ...
  double min_relative_peak = 0.0;      // ... whose modal peak is at least this fraction of the
                                       // largest candidate's (0 keeps every lightly damped mode)
  std::vector<double> frequencies_hz;  // explicit list: nearest structural mode to each (within
                                       // explicit_match_tolerance, relative), whatever its damping
  double explicit_match_tolerance = 0.10;
};

struct ValidationOptions {
  double stability_margin = 1e-3;        // non-rigid closed-loop poles: Re(lambda) <= -margin
  double rigid_pole_tolerance = 1e-6;    // relative change of each rigid-body pole
  double rigid_pole_floor_rad_s = 1e-3;  // denominator floor for poles at the origin
  // Spill-over (ALGORITHM.md 10): a non-target structural mode keeps this share of its open-loop
  // damping, and one that met the floor in open loop (MIL-A-8870C g >= 0.03) still meets it.
  double spillover_retained = 2.0 / 3.0;
  double damping_floor = 0.015;
  // Surface activity in turbulence and sensor noise: activity_sigmas x RMS within this share of
  // each surface's position and rate authority (the rest is left to SAS and pilot).
  double activity_sigmas = 3.0;
  double activity_authority_share = 0.25;
  // Rigid-body poles of a nominal model a set is also judged on (envelope_on): a set designed on
  // an identified model moves them a little (its rigid directions are estimates).
  double nominal_rigid_pole_tolerance = 0.05;
  double rigid_outputs_tolerance = 1e-6;  // ||G Q|| / (||G|| ||Q||), Q a basis of R, if given
  double max_gain_norm = 1e3;             // ||G||_2 bound
  double gain_margin_db = 6.0;            // MIL-F-9490D
  double phase_margin_deg = 45.0;
  double margin_min_rad_s = 1e-2;  // frequency grid for the broken-loop responses
  double margin_max_rad_s = 2e3;
  int margin_points = 4000;
  int homotopy_steps = 20;  // pole tracking, G scaled 0 -> 1
};

// The smallest kl_tolerance the K/L iteration can honour. The LQR descent accepts a step by its
// cost, resolved to 1e-13 |J|; near the optimum that leaves K known to about sqrt(1e-13), and a
// pass that cannot resolve a decrease returns its start, which counts as converged. Measured
// (README "K/L iteration"): below 1e-6 designs claim convergence up to 8.1e-7 from an exact pass.
constexpr double kMinKlTolerance = 1e-6;

struct SynthesisOptions {
  double rigid_max_rad_s = 6.283185307179586;      // |lambda| below: rigid body (2 pi rad/s)
  double structural_max_hz = 50.0;                 // non-rigid pairs above: not structural
  std::string excluded_input_prefix = "throttle";  // inputs not used for synthesis
  TargetSelection targets;
  double target_damping = 0.10;   // goal for every target mode
  double damping_margin = 0.003;  // designed for target + margin (nesting spill-over)
  int max_nesting_sweeps = 3;     // >= 1; a target pulled below the goal: redesign with its
                                  // margin raised by its shortfall plus damping_margin
  std::optional<double> rho;      // fixed LQR weight; unset: chosen per mode
  double rho_min = 1e-8;
  double rho_max = 1e6;
  double rho_initial = 1.0;
  double rho_ratio_tolerance = 1.02;  // the rho search stops at hi/lo below this
  double safe_rho_ratio = 1.2;        // the search for the best safe damping stops at hi/lo below
  double min_damping_gain = 0.005;    // a target gaining less damping safely is left out
  double max_mode_gain = 1e3;         // ||K_i|| bound in the rho search
  AlphaRule alpha_rule = AlphaRule::zero_at_origin;
  BlendRule blend_rule = BlendRule::automatic;  // the fit; the modal filter where it falls short
  StateBasis state_basis = StateBasis::modal_balanced;  // canonical coordinates (README)
  double blend_ridge = 1e-8;      // modal filter: ridge relative to the mean leakage weight
  double rank_tolerance = 1e-10;  // pseudo-inverse / null space (relative)
  // Fit directions of the output blend dropped below this relative singular value (0: the
  // rank_tolerance). A model identified from data knows its C only roughly: fitting it exactly
  // along a weak direction gives blends of enormous norm (the adaptation cycle's default, 1e-2).
  double blend_fit_tolerance = 0.0;
  // Per sensor noise RMS: each output blend is then the fit of least sensor noise (empty: each
  // sensor row scaled by its norm). Model data, not a JSON key: the caller sets it from a
  // model's declared sensor noise (the adaptation cycle, for an identified model).
  Eigen::VectorXd blend_noise_rms;
  double reachability_tolerance = 1e-8;  // |y B| / (||y|| ||B||) below: unreachable mode
  int kl_max_iterations = 60;
  double kl_tolerance = 1e-6;    // relative change of K, L (up to sign); >= kMinKlTolerance
  int pole_tracking_steps = 16;  // secular-equation homotopy per closure
  LqrOptions lqr;
  ValidationOptions validation;
};

const char* blend_rule_name(BlendRule rule);  // JSON spelling: fit, modal_filter, auto
Result<SynthesisOptions> options_from_json(const nlohmann::json& j, const std::string& where);
Result<SynthesisOptions> load_options(const std::filesystem::path& file);
nlohmann::json options_to_json(const SynthesisOptions& options);

}  // namespace midaas::synthesis
