#include "adapt/adaptation/adaptation_config.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace midaas::adaptation {

namespace {

using json = nlohmann::json;

Status number(const json& j, const char* key, double& out, double lo, double hi,
              const std::string& where) {
  if (!j.contains(key))
    return {};
  const json& v = j.at(key);
  if (!v.is_number())
    return make_error(where + "." + key, "must be a number");
  const double x = v.get<double>();
  if (!(x >= lo && x <= hi)) {
    return make_error(where + "." + key, "is " + std::to_string(x) + ", must be in [" +
                                             std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  out = x;
  return {};
}

}  // namespace

Result<AdaptationConfig> load_adaptation_config(const std::filesystem::path& file) {
  const std::string where = file.string();
  std::ifstream in(file);
  if (!in)
    return make_error(where, "cannot open");
  json j;
  try {
    j = json::parse(in, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {
    return make_error(where, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object())
    return make_error(where, "must be a JSON object");
  static const char* kKeys[] = {"window_s",
                                "nominal_models",
                                "identify",
                                "synthesis",
                                "excitation_rms_rad",
                                "excitation_recheck_s",
                                "min_mean_vaf_percent",
                                "guard",
                                "identified_fit_tolerance"};
  for (const auto& [key, value] : j.items()) {
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys))
      return make_error(where + "." + key, "unknown key");
  }
  AdaptationConfig c;
  for (Status s :
       {number(j, "window_s", c.window_s, 1.0, 600.0, where),
        number(j, "excitation_rms_rad", c.excitation_rms_rad, 0.0, 1.0, where),
        number(j, "excitation_recheck_s", c.excitation_recheck_s, 0.0, 3600.0, where),
        number(j, "min_mean_vaf_percent", c.min_mean_vaf_percent, 0.0, 100.0, where),
        number(j, "identified_fit_tolerance", c.identified_fit_tolerance, 0.0, 0.5, where)}) {
    if (!s)
      return s.error();
  }
  if (!j.contains("nominal_models") || !j["nominal_models"].is_array() ||
      j["nominal_models"].empty()) {
    return make_error(where + ".nominal_models",
                      "must list at least one nominal model file (.mat or .json)");
  }
  for (const json& m : j["nominal_models"]) {
    if (!m.is_string())
      return make_error(where + ".nominal_models", "each entry must be a file name");
    const std::filesystem::path p = m.get<std::string>();
    c.nominal_models.push_back(p.is_absolute() ? p : file.parent_path() / p);
  }
  if (j.contains("identify")) {
    auto o = ssid::options_from_json(j["identify"].dump(), c.identify, where + ".identify");
    if (!o.ok())
      return o.error();
    c.identify = std::move(o).value();
  }
  if (j.contains("synthesis")) {
    auto o = synthesis::options_from_json(j["synthesis"], where + ".synthesis");
    if (!o.ok())
      return o.error();
    c.synthesis = std::move(o).value();
  }
  if (j.contains("guard")) {
    const json& g = j["guard"];
    const std::string gw = where + ".guard";
    if (!g.is_object())
      return make_error(gw, "must be an object");
    static const char* kGuardKeys[] = {"block_s", "growth", "blocks", "settle_s", "watch_s"};
    for (const auto& [key, value] : g.items()) {
      if (std::find(std::begin(kGuardKeys), std::end(kGuardKeys), key) == std::end(kGuardKeys))
        return make_error(gw + "." + key, "unknown key");
    }
    double blocks = c.guard.blocks;
    for (Status s : {number(g, "block_s", c.guard.block_s, 0.05, 60.0, gw),
                     number(g, "growth", c.guard.growth, 1.0, 100.0, gw),
                     number(g, "blocks", blocks, 1.0, 100.0, gw),
                     number(g, "settle_s", c.guard.settle_s, 0.0, 60.0, gw),
                     number(g, "watch_s", c.guard.watch_s, 0.0, 600.0, gw)}) {
      if (!s)
        return s.error();
    }
    c.guard.blocks = static_cast<int>(blocks);
  }
  return c;
}

}  // namespace midaas::adaptation
