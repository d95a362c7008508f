#include "adapt/synthesis/design/synthesis_options.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

namespace midaas::synthesis {
namespace {

using nlohmann::json;

// Reads j[key] into value when present; records the key as known.
template <class T>
Status read(const json& j, const char* key, T& value, std::set<std::string>& known,
            const std::string& where) {
  known.insert(key);
  if (!j.contains(key))
    return {};
  try {
    value = j.at(key).get<T>();
  } catch (const json::exception& e) {
    return make_error(where, std::string("field '") + key + "': " + e.what());
  }
  return {};
}

Status unknown_keys(const json& j, const std::set<std::string>& known, const std::string& where) {
  for (const auto& [key, _] : j.items()) {
    if (!known.count(key))
      return make_error(where, "unknown field '" + key + "'");
  }
  return {};
}

// The JSON spellings of an option with a fixed set of values.
template <class E>
struct Choice {
  const char* name;
  E value;
};
constexpr Choice<AlphaRule> kAlphaRules[] = {{"zero_at_origin", AlphaRule::zero_at_origin},
                                             {"exact_dc", AlphaRule::exact_dc}};
constexpr Choice<BlendRule> kBlendRules[] = {{"fit", BlendRule::fit},
                                             {"modal_filter", BlendRule::modal_filter},
                                             {"auto", BlendRule::automatic}};
constexpr Choice<StateBasis> kStateBases[] = {{"model", StateBasis::model},
                                              {"modal_inputs", StateBasis::modal_inputs},
                                              {"modal_balanced", StateBasis::modal_balanced}};

template <class E, std::size_t N>
const char* name_of(const Choice<E> (&choices)[N], E value) {
  for (const auto& c : choices) {
    if (c.value == value)
      return c.name;
  }
  return choices[0].name;
}

// Reads j[key] (one of the names of `choices`) into value when present.
template <class E, std::size_t N>
Status read_choice(const json& j, const char* key, E& value, const Choice<E> (&choices)[N],
                   std::set<std::string>& known, const std::string& where) {
  std::string name = name_of(choices, value);
  if (auto s = read(j, key, name, known, where); !s.ok())
    return s;
  std::string expected;
  for (std::size_t i = 0; i < N; ++i) {
    if (name == choices[i].name) {
      value = choices[i].value;
      return {};
    }
    expected += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(choices[i].name);
  }
  return make_error(
      where, std::string("field '") + key + "': expected " + expected + ", got '" + name + "'");
}

#define MIDAAS_READ_CHOICE(obj, key, field, choices)                           \
  do {                                                                         \
    if (auto s = read_choice(obj, key, field, choices, known, where); !s.ok()) \
      return s.error();                                                        \
  } while (0)

#define MIDAAS_READ(obj, key, field)                           \
  do {                                                         \
    if (auto s = read(obj, key, field, known, where); !s.ok()) \
      return s.error();                                        \
  } while (0)

}  // namespace

const char* blend_rule_name(BlendRule rule) {
  return name_of(kBlendRules, rule);
}

Result<SynthesisOptions> options_from_json(const json& j, const std::string& where) {
  SynthesisOptions o;
  if (!j.is_object())
    return make_error(where, "top level must be an object");
  std::set<std::string> known;
  MIDAAS_READ(j, "rigid_max_rad_s", o.rigid_max_rad_s);
  MIDAAS_READ(j, "structural_max_hz", o.structural_max_hz);
  MIDAAS_READ(j, "excluded_input_prefix", o.excluded_input_prefix);
  MIDAAS_READ(j, "target_damping", o.target_damping);
  MIDAAS_READ(j, "damping_margin", o.damping_margin);
  MIDAAS_READ(j, "max_nesting_sweeps", o.max_nesting_sweeps);
  double rho = 0.0;
  if (j.contains("rho") && !j.at("rho").is_null()) {
    MIDAAS_READ(j, "rho", rho);
    o.rho = rho;
  }
  known.insert("rho");
  MIDAAS_READ(j, "rho_min", o.rho_min);
  MIDAAS_READ(j, "rho_max", o.rho_max);
  MIDAAS_READ(j, "rho_initial", o.rho_initial);
  MIDAAS_READ(j, "rho_ratio_tolerance", o.rho_ratio_tolerance);
  MIDAAS_READ(j, "safe_rho_ratio", o.safe_rho_ratio);
  MIDAAS_READ(j, "min_damping_gain", o.min_damping_gain);
  MIDAAS_READ(j, "max_mode_gain", o.max_mode_gain);
  MIDAAS_READ_CHOICE(j, "alpha_rule", o.alpha_rule, kAlphaRules);
  MIDAAS_READ_CHOICE(j, "blend_rule", o.blend_rule, kBlendRules);
  MIDAAS_READ_CHOICE(j, "state_basis", o.state_basis, kStateBases);
  MIDAAS_READ(j, "blend_ridge", o.blend_ridge);
  MIDAAS_READ(j, "rank_tolerance", o.rank_tolerance);
  MIDAAS_READ(j, "blend_fit_tolerance", o.blend_fit_tolerance);
  MIDAAS_READ(j, "reachability_tolerance", o.reachability_tolerance);
  MIDAAS_READ(j, "kl_max_iterations", o.kl_max_iterations);
  MIDAAS_READ(j, "kl_tolerance", o.kl_tolerance);
  MIDAAS_READ(j, "pole_tracking_steps", o.pole_tracking_steps);
  known.insert("targets");
  if (j.contains("targets")) {
    const json& t = j.at("targets");
    const std::string outer = where;
    std::set<std::string> known_outer = known;
    known.clear();
    const std::string where_t = outer + " targets";
    {
      const std::string& where = where_t;
      MIDAAS_READ(t, "band_min_hz", o.targets.band_min_hz);
      MIDAAS_READ(t, "band_max_hz", o.targets.band_max_hz);
      MIDAAS_READ(t, "damping_threshold", o.targets.damping_threshold);
      MIDAAS_READ(t, "min_relative_peak", o.targets.min_relative_peak);
      MIDAAS_READ(t, "frequencies_hz", o.targets.frequencies_hz);
      MIDAAS_READ(t, "explicit_match_tolerance", o.targets.explicit_match_tolerance);
      if (auto s = unknown_keys(t, known, where); !s.ok())
        return s.error();
    }
    known = known_outer;
  }
  known.insert("lqr");
  if (j.contains("lqr")) {
    const json& l = j.at("lqr");
    std::set<std::string> known_outer = known;
    known.clear();
    const std::string where_l = where + " lqr";
    {
      const std::string& where = where_l;
      MIDAAS_READ(l, "max_iterations", o.lqr.descent.max_iterations);
      MIDAAS_READ(l, "max_halvings", o.lqr.descent.max_halvings);
      MIDAAS_READ(l, "armijo", o.lqr.descent.armijo);
      MIDAAS_READ(l, "step_tolerance", o.lqr.descent.step_tolerance);
      MIDAAS_READ(l, "cost_tolerance", o.lqr.descent.cost_tolerance);
      MIDAAS_READ(l, "quadratic_refinement", o.lqr.descent.quadratic_refinement);
      MIDAAS_READ(l, "quasi_newton", o.lqr.descent.quasi_newton);
      MIDAAS_READ(l, "max_eigenvector_condition", o.lqr.max_eigenvector_condition);
      MIDAAS_READ(l, "shift_margin", o.lqr.shift_margin);
      MIDAAS_READ(l, "max_shift_steps", o.lqr.max_shift_steps);
      if (auto s = unknown_keys(l, known, where); !s.ok())
        return s.error();
    }
    known = known_outer;
  }
  known.insert("validation");
  if (j.contains("validation")) {
    const json& v = j.at("validation");
    std::set<std::string> known_outer = known;
    known.clear();
    const std::string where_v = where + " validation";
    {
      const std::string& where = where_v;
      ValidationOptions& x = o.validation;
      MIDAAS_READ(v, "stability_margin", x.stability_margin);
      MIDAAS_READ(v, "rigid_pole_tolerance", x.rigid_pole_tolerance);
      MIDAAS_READ(v, "rigid_pole_floor_rad_s", x.rigid_pole_floor_rad_s);
      MIDAAS_READ(v, "spillover_retained", x.spillover_retained);
      MIDAAS_READ(v, "damping_floor", x.damping_floor);
      MIDAAS_READ(v, "activity_sigmas", x.activity_sigmas);
      MIDAAS_READ(v, "activity_authority_share", x.activity_authority_share);
      MIDAAS_READ(v, "nominal_rigid_pole_tolerance", x.nominal_rigid_pole_tolerance);
      MIDAAS_READ(v, "rigid_outputs_tolerance", x.rigid_outputs_tolerance);
      MIDAAS_READ(v, "max_gain_norm", x.max_gain_norm);
      MIDAAS_READ(v, "gain_margin_db", x.gain_margin_db);
      MIDAAS_READ(v, "phase_margin_deg", x.phase_margin_deg);
      MIDAAS_READ(v, "margin_min_rad_s", x.margin_min_rad_s);
      MIDAAS_READ(v, "margin_max_rad_s", x.margin_max_rad_s);
      MIDAAS_READ(v, "margin_points", x.margin_points);
      MIDAAS_READ(v, "homotopy_steps", x.homotopy_steps);
      if (auto s = unknown_keys(v, known, where); !s.ok())
        return s.error();
    }
    known = known_outer;
  }
  if (auto s = unknown_keys(j, known, where); !s.ok())
    return s.error();
  const ValidationOptions& vo = o.validation;
  if (!(vo.spillover_retained > 0.0 && vo.spillover_retained <= 1.0))
    return make_error(where, "validation.spillover_retained must be in (0, 1]");
  if (!(vo.damping_floor >= 0.0 && vo.damping_floor < 1.0))
    return make_error(where, "validation.damping_floor must be in [0, 1)");
  if (!(vo.activity_sigmas > 0.0 && vo.activity_authority_share > 0.0))
    return make_error(where, "validation.activity_sigmas and activity_authority_share must be > 0");
  if (!(vo.nominal_rigid_pole_tolerance > 0.0))
    return make_error(where, "validation.nominal_rigid_pole_tolerance must be > 0");
  if (!(o.target_damping > 0.0 && o.target_damping < 1.0)) {
    return make_error(where, "target_damping must be in (0, 1)");
  }
  if (!(o.rho_min > 0.0 && o.rho_min < o.rho_max)) {
    return make_error(where, "need 0 < rho_min < rho_max");
  }
  if (o.rho && !(*o.rho > 0.0))
    return make_error(where, "rho must be positive");
  if (!(o.blend_ridge > 0.0))
    return make_error(where, "blend_ridge must be positive");
  if (!(o.blend_fit_tolerance >= 0.0 && o.blend_fit_tolerance < 1.0))
    return make_error(where, "blend_fit_tolerance must be in [0, 1)");
  if (o.max_nesting_sweeps < 1)  // sweep 1 is the design itself
    return make_error(where, "max_nesting_sweeps must be >= 1");
  if (!(o.rho_ratio_tolerance > 1.0))  // the rho search narrows hi/lo below it: must exceed 1
    return make_error(where, "rho_ratio_tolerance must be > 1");
  if (!(o.safe_rho_ratio > 1.0))
    return make_error(where, "safe_rho_ratio must be > 1");
  if (!(o.min_damping_gain >= 0.0))
    return make_error(where, "min_damping_gain must be >= 0");
  if (!(o.kl_tolerance >= kMinKlTolerance)) {
    return make_error(where,
                      "kl_tolerance must be >= 1e-6 (the LQR's cost resolution cannot verify a "
                      "tighter K/L fixed point), got " +
                          json(o.kl_tolerance).dump());
  }
  if (!(o.targets.min_relative_peak >= 0.0 && o.targets.min_relative_peak <= 1.0)) {
    return make_error(where, "targets: min_relative_peak must be in [0, 1]");
  }
  if (!(o.targets.band_min_hz < o.targets.band_max_hz)) {
    return make_error(where, "targets: band_min_hz must be below band_max_hz");
  }
  return o;
}

Result<SynthesisOptions> load_options(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    return make_error(file.string(), "cannot open synthesis config");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    return make_error(file.string(), std::string("invalid JSON: ") + e.what());
  }
  return options_from_json(j, file.string());
}

json options_to_json(const SynthesisOptions& o) {
  json j;
  j["rigid_max_rad_s"] = o.rigid_max_rad_s;
  j["structural_max_hz"] = o.structural_max_hz;
  j["excluded_input_prefix"] = o.excluded_input_prefix;
  j["target_damping"] = o.target_damping;
  j["damping_margin"] = o.damping_margin;
  j["max_nesting_sweeps"] = o.max_nesting_sweeps;
  j["rho"] = o.rho ? json(*o.rho) : json(nullptr);
  j["rho_min"] = o.rho_min;
  j["rho_max"] = o.rho_max;
  j["rho_initial"] = o.rho_initial;
  j["rho_ratio_tolerance"] = o.rho_ratio_tolerance;
  j["safe_rho_ratio"] = o.safe_rho_ratio;
  j["min_damping_gain"] = o.min_damping_gain;
  j["max_mode_gain"] = o.max_mode_gain;
  j["alpha_rule"] = name_of(kAlphaRules, o.alpha_rule);
  j["blend_rule"] = blend_rule_name(o.blend_rule);
  j["state_basis"] = name_of(kStateBases, o.state_basis);
  j["blend_ridge"] = o.blend_ridge;
  j["rank_tolerance"] = o.rank_tolerance;
  j["blend_fit_tolerance"] = o.blend_fit_tolerance;
  j["reachability_tolerance"] = o.reachability_tolerance;
  j["kl_max_iterations"] = o.kl_max_iterations;
  j["kl_tolerance"] = o.kl_tolerance;
  j["pole_tracking_steps"] = o.pole_tracking_steps;
  j["targets"] = {{"band_min_hz", o.targets.band_min_hz},
                  {"band_max_hz", o.targets.band_max_hz},
                  {"damping_threshold", o.targets.damping_threshold},
                  {"min_relative_peak", o.targets.min_relative_peak},
                  {"frequencies_hz", o.targets.frequencies_hz},
                  {"explicit_match_tolerance", o.targets.explicit_match_tolerance}};
  j["lqr"] = {{"max_iterations", o.lqr.descent.max_iterations},
              {"max_halvings", o.lqr.descent.max_halvings},
              {"armijo", o.lqr.descent.armijo},
              {"step_tolerance", o.lqr.descent.step_tolerance},
              {"cost_tolerance", o.lqr.descent.cost_tolerance},
              {"quadratic_refinement", o.lqr.descent.quadratic_refinement},
              {"quasi_newton", o.lqr.descent.quasi_newton},
              {"max_eigenvector_condition", o.lqr.max_eigenvector_condition},
              {"shift_margin", o.lqr.shift_margin},
              {"max_shift_steps", o.lqr.max_shift_steps}};
  const ValidationOptions& v = o.validation;
  j["validation"] = {{"stability_margin", v.stability_margin},
                     {"rigid_pole_tolerance", v.rigid_pole_tolerance},
                     {"rigid_pole_floor_rad_s", v.rigid_pole_floor_rad_s},
                     {"spillover_retained", v.spillover_retained},
                     {"damping_floor", v.damping_floor},
                     {"activity_sigmas", v.activity_sigmas},
                     {"activity_authority_share", v.activity_authority_share},
                     {"nominal_rigid_pole_tolerance", v.nominal_rigid_pole_tolerance},
                     {"rigid_outputs_tolerance", v.rigid_outputs_tolerance},
                     {"max_gain_norm", v.max_gain_norm},
                     {"gain_margin_db", v.gain_margin_db},
                     {"phase_margin_deg", v.phase_margin_deg},
                     {"margin_min_rad_s", v.margin_min_rad_s},
                     {"margin_max_rad_s", v.margin_max_rad_s},
                     {"margin_points", v.margin_points},
                     {"homotopy_steps", v.homotopy_steps}};
  return j;
}

}  // namespace midaas::synthesis
