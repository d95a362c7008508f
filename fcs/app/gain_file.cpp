#include "fcs/app/gain_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "adapt/lti/mat_file.hpp"
#include "fcs/config/dimensions.hpp"

namespace midaas::fcs {

namespace {

// An array of strings, or an error naming the file and the key.
Result<std::vector<std::string>> string_array(const nlohmann::json& j, const char* key,
                                              const std::string& where) {
  const nlohmann::json& a = j.at(key);
  if (!a.is_array())
    return make_error(where, std::string(key) + " must be an array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_string())
      return make_error(where, std::string(key) + "[" + std::to_string(i) + "] is not a string");
    out.push_back(a[i].get<std::string>());
  }
  return out;
}

// G.json beside G.mat: the validation verdict, the channel order, the design frequencies.
Status read_side_file(const std::filesystem::path& side, std::size_t sensors, GainFile& out) {
  const std::string where = side.string();
  std::ifstream in(side);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return make_error(where, "not valid JSON");
  if (!j.contains("valid") || !j["valid"].is_boolean() || !j["valid"].get<bool>())
    return make_error(where, "valid is not true: this gain set did not pass validation");
  if (j.contains("input_names")) {
    auto names = string_array(j, "input_names", where);
    if (!names)
      return names.error();
    for (std::size_t i = 0; i < names->size() && i < kInputs; ++i) {
      if ((*names)[i] != kInputNames[i]) {
        return make_error(where, "input_names[" + std::to_string(i) + "] is \"" + (*names)[i] +
                                     "\", expected \"" + kInputNames[i] + "\"");
      }
    }
  }
  if (j.contains("output_names")) {
    auto names = string_array(j, "output_names", where);
    if (!names)
      return names.error();
    if (names->size() != sensors) {
      return make_error(where, "output_names has " + std::to_string(names->size()) +
                                   " entries, the loop has " + std::to_string(sensors));
    }
    out.output_names = std::move(*names);
  }
  if (j.contains("modes") && j["modes"].is_array()) {
    for (const auto& m : j["modes"]) {
      if (m.is_object() && m.contains("frequency_hz") && m["frequency_hz"].is_number()) {
        const double hz = m["frequency_hz"].get<double>();
        if (!std::isfinite(hz))
          return make_error(where, "modes[].frequency_hz is not finite");
        out.mode_hz.push_back(hz);
      }
    }
  }
  return {};
}

}  // namespace

Result<GainFile> read_gain_file(const std::filesystem::path& mat, std::size_t sensors,
                                std::uint64_t version) {
  const std::string where = mat.string();
  auto reader = lti::MatFileReader::open(mat);
  if (!reader.ok()) {
    return reader.error();
  }
  auto g = reader->matrix("G");
  if (!g.ok()) {
    return g.error();
  }
  Eigen::MatrixXd G = g.value();
  if (G.rows() == static_cast<Eigen::Index>(kSurfaces)) {
    G.conservativeResize(kInputs, Eigen::NoChange);
    G.row(kThrottle).setZero();
  }
  if (G.rows() != static_cast<Eigen::Index>(kInputs) ||
      G.cols() != static_cast<Eigen::Index>(sensors)) {
    return make_error(where, "G is " + std::to_string(G.rows()) + " x " + std::to_string(G.cols()) +
                                 ", the loop needs " + std::to_string(kInputs) + " x " +
                                 std::to_string(sensors));
  }
  if (!G.allFinite()) {
    return make_error(where, "G has a non-finite entry");
  }
  GainFile out;
  std::filesystem::path side = mat;
  side.replace_extension(".json");
  if (std::filesystem::exists(side)) {
    if (Status st = read_side_file(side, sensors, out); !st)
      return st.error();
  }
  out.G = G;
  out.set.version = version;
  out.set.inputs = static_cast<std::uint16_t>(kInputs);
  out.set.sensors = static_cast<std::uint16_t>(sensors);
  out.set.valid = true;
  for (std::size_t i = 0; i < kInputs; ++i) {
    for (std::size_t j = 0; j < sensors; ++j) {
      out.set.at(i, j) = G(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    }
  }
  return out;
}

}  // namespace midaas::fcs
