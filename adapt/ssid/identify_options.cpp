#include "adapt/ssid/identify_options.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace midaas::ssid {

const char* to_string(Method m) {
  return m == Method::po_moesp ? "po-moesp" : "pi-moesp";
}

const char* to_string(OutputWeighting w) {
  return w == OutputWeighting::rms ? "rms" : "innovation";
}

const char* to_string(StabilityConstraint c) {
  return c == StabilityConstraint::none ? "none" : "reflect";
}

Result<IdentifyOptions> options_from_json(const std::string& json_text, const IdentifyOptions& base,
                                          const std::string& where) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    return make_error(where, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object())
    return make_error(where, "expected a JSON object of options");
  IdentifyOptions o = base;
  for (const auto& [key, value] : j.items()) {
    const auto bad = [&](const char* want) {
      return make_error(where, "option '" + key + "' must be " + want);
    };
    const auto as_index = [&](Eigen::Index& dst) -> bool {
      if (!value.is_number_integer() || value.get<long long>() < 0)
        return false;
      dst = static_cast<Eigen::Index>(value.get<long long>());
      return true;
    };
    const auto as_double = [&](double& dst) -> bool {
      if (!value.is_number())
        return false;
      dst = value.get<double>();
      return true;
    };
    const auto as_bool = [&](bool& dst) -> bool {
      if (!value.is_boolean())
        return false;
      dst = value.get<bool>();
      return true;
    };
    bool ok = true;
    const char* want = "a number";
    if (key == "order") {
      ok = as_index(o.order), want = "a non-negative integer";
    } else if (key == "max_order") {
      ok = as_index(o.max_order), want = "a non-negative integer";
    } else if (key == "block_rows") {
      ok = as_index(o.block_rows), want = "a non-negative integer";
    } else if (key == "block_rows_margin") {
      ok = as_index(o.block_rows_margin), want = "a non-negative integer";
    } else if (key == "excitation_channels") {
      ok = as_index(o.excitation_channels), want = "a non-negative integer";
    } else if (key == "identification_order") {
      ok = as_index(o.identification_order), want = "a non-negative integer";
    } else if (key == "reduction_band_hz") {
      ok = as_double(o.reduction_band_hz) && o.reduction_band_hz >= 0, want = "a number >= 0";
    } else if (key == "innovation_floor") {
      ok = as_double(o.innovation_floor) && o.innovation_floor > 0 && o.innovation_floor < 1,
      want = "a number in (0, 1)";
    } else if (key == "output_weighting") {
      want = "\"rms\" or \"innovation\"";
      ok = value.is_string() && (value == "rms" || value == "innovation");
      if (ok)
        o.output_weighting = value == "rms" ? OutputWeighting::rms : OutputWeighting::innovation;
    } else if (key == "chunk") {
      ok = as_index(o.chunk) && o.chunk > 0, want = "a positive integer";
    } else if (key == "rank_tolerance") {
      ok = as_double(o.rank_tolerance) && o.rank_tolerance > 0 && o.rank_tolerance < 1,
      want = "a number in (0, 1)";
    } else if (key == "over_order_factor") {
      ok = as_double(o.over_order_factor) && o.over_order_factor >= 1, want = "a number >= 1";
    } else if (key == "band_power_fraction") {
      ok = as_double(o.band_power_fraction) && o.band_power_fraction > 0 &&
           o.band_power_fraction < 1,
      want = "a number in (0, 1)";
    } else if (key == "order_tolerance") {
      ok = as_double(o.order_tolerance) && o.order_tolerance >= 0, want = "a number >= 0";
    } else if (key == "max_pole_radius") {
      ok = as_double(o.max_pole_radius) && o.max_pole_radius > 0, want = "a number > 0";
    } else if (key == "modal_condition_limit") {
      ok = as_double(o.modal_condition_limit) && o.modal_condition_limit > 1, want = "> 1";
    } else if (key == "normalize_channels") {
      ok = as_bool(o.normalize_channels), want = "true or false";
    } else if (key == "estimate_d") {
      ok = as_bool(o.estimate_d), want = "true or false";
    } else if (key == "estimate_x0") {
      ok = as_bool(o.estimate_x0), want = "true or false";
    } else if (key == "drop_negative_real") {
      ok = as_bool(o.drop_negative_real), want = "true or false";
    } else if (key == "method") {
      want = "\"po-moesp\" or \"pi-moesp\"";
      ok = value.is_string() && (value == "po-moesp" || value == "pi-moesp");
      if (ok)
        o.method = value == "po-moesp" ? Method::po_moesp : Method::pi_moesp;
    } else if (key == "stability") {
      want = "\"none\" or \"reflect\"";
      ok = value.is_string() && (value == "none" || value == "reflect");
      if (ok)
        o.stability = value == "none" ? StabilityConstraint::none : StabilityConstraint::reflect;
    } else {
      return make_error(where, "unknown option '" + key + "'");
    }
    if (!ok)
      return bad(want);
  }
  return o;
}

Result<IdentifyOptions> read_options(const std::filesystem::path& file,
                                     const IdentifyOptions& base) {
  std::ifstream in(file);
  if (!in)
    return make_error(file.string(), "cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return options_from_json(text.str(), base, file.string());
}

}  // namespace midaas::ssid
