#include "adapt/lti/model_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "adapt/lti/mat_file.hpp"

namespace midaas::lti {
namespace {

const char* const kExportHint =
    "export the matrices in MATLAB with: [A,B,C,D] = ssdata(sys); save('m.mat','A','B','C','D')";

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Error unknown_extension(const std::filesystem::path& file, const std::string& ext) {
  return make_error(file.string(),
                    "unknown model file extension '" + ext + "' (expected .mat or .json)");
}

// A MATLAB `ss` (or tf/zpk/idss) object is saved as a class object, an opaque MCOS object or,
// as seen through libmatio, sometimes a struct: none holds A B C D as plain matrices.
std::optional<MatFileReader::Variable> find_object(const MatFileReader& reader) {
  for (const auto& v : reader.variables()) {
    if (v.is_object)
      return v;
  }
  for (const auto& v : reader.variables()) {
    if (v.kind == "a struct")
      return v;
  }
  return std::nullopt;
}

Result<StateSpace> read_mat(const std::filesystem::path& file) {
  Result<MatFileReader> opened = MatFileReader::open(file);
  if (!opened)
    return opened.error();
  const MatFileReader& reader = *opened;
  const std::string where = file.string();

  std::vector<std::string> missing;
  for (const char* name : {"A", "B", "C", "D"}) {
    if (!reader.has(name))
      missing.emplace_back(name);
  }
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing)
      list += (list.empty() ? "" : " ") + m;
    if (auto object = find_object(reader)) {
      return make_error(where, "variable '" + object->name + "' is " + object->kind +
                                   " (a MATLAB ss/tf object cannot be read) and the double "
                                   "matrices " +
                                   list + " are missing; " + kExportHint);
    }
    if (reader.has_matlab_objects()) {
      return make_error(where,
                        "holds MATLAB class objects (a MATLAB ss/tf object cannot be "
                        "read) and the double matrices " +
                            list + " are missing; " + kExportHint);
    }
    std::string present;
    for (const auto& v : reader.variables())
      present += (present.empty() ? "" : ", ") + v.name;
    return make_error(where, "missing variable(s) " + list + " (the file holds: " +
                                 (present.empty() ? "nothing" : present) + "); " + kExportHint);
  }
  StateSpace sys;
  const auto vars = reader.variables();
  for (auto [name, target] : {std::pair{"A", &sys.A}, std::pair{"B", &sys.B},
                              std::pair{"C", &sys.C}, std::pair{"D", &sys.D}}) {
    const auto it =
        std::find_if(vars.begin(), vars.end(), [&](const auto& v) { return v.name == name; });
    if (it != vars.end() && it->is_object) {
      return make_error(where + ": variable '" + name + "' is " + it->kind +
                            " (a MATLAB ss/tf object cannot be read)",
                        kExportHint);
    }
    // MatFileReader converts single/integer classes; a model must be double as MATLAB saves it.
    if (it != vars.end() && it->is_numeric && it->kind != "double") {
      return make_error(where + ": variable '" + name + "'",
                        "is " + it->kind + ", expected a real double matrix");
    }
    Result<Eigen::MatrixXd> m = reader.matrix(name);
    if (!m)
      return m.error();
    *target = std::move(*m);
  }
  if (reader.has("Ts")) {
    Result<double> ts = reader.scalar("Ts");
    if (!ts)
      return ts.error();
    sys.Ts = *ts;
  }
  for (auto [name, target] :
       {std::pair{"input_names", &sys.input_names}, std::pair{"output_names", &sys.output_names},
        std::pair{"state_names", &sys.state_names}}) {
    if (!reader.has(name))
      continue;
    Result<std::vector<std::string>> s = reader.strings(name);
    if (!s)
      return s.error();
    *target = std::move(*s);
  }
  if (Status s = validate(sys, where); !s)
    return s.error();
  return sys;
}

// Row-major nested arrays; [] is an empty matrix whose missing dimension comes from the others.
Result<Eigen::MatrixXd> json_matrix(const nlohmann::json& j, const std::string& field,
                                    const std::string& where) {
  const std::string w = where + ": field \"" + field + "\"";
  if (!j.is_array())
    return make_error(w, "must be an array of rows (nested arrays of numbers)");
  const auto rows = static_cast<Eigen::Index>(j.size());
  if (rows == 0)
    return Eigen::MatrixXd(0, 0);
  if (!j[0].is_array())
    return make_error(w, "row 1 is not an array (write [[1, 2], [3, 4]])");
  const auto cols = static_cast<Eigen::Index>(j[0].size());
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const auto& row = j[static_cast<size_t>(r)];
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != cols) {
      return make_error(w, "row " + std::to_string(r + 1) + " has " +
                               std::to_string(row.is_array() ? row.size() : 0) +
                               " entries but row 1 has " + std::to_string(cols));
    }
    for (Eigen::Index c = 0; c < cols; ++c) {
      const auto& v = row[static_cast<size_t>(c)];
      if (!v.is_number()) {
        return make_error(w, "entry (" + std::to_string(r + 1) + "," + std::to_string(c + 1) +
                                 ") is " + v.dump() + ", not a number");
      }
      m(r, c) = v.get<double>();
    }
  }
  return m;
}

// JSON has no NaN/Inf literal; an empty [] B, C or D takes the shape n x 0, 0 x n, p x m.
void fill_empty(Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.size() == 0 && (rows == 0 || cols == 0))
    m.resize(rows, cols);
}

Result<std::vector<std::string>> json_strings(const nlohmann::json& arr, const std::string& field,
                                              const std::string& where) {
  if (!arr.is_array())
    return make_error(where, "field \"" + field + "\" must be an array of strings");
  std::vector<std::string> out;
  for (const auto& s : arr) {
    if (!s.is_string())
      return make_error(where, "field \"" + field + "\" has a non-string entry " + s.dump());
    out.push_back(s.get<std::string>());
  }
  return out;
}

Result<nlohmann::json> parse_json_object(const std::filesystem::path& file) {
  const std::string where = file.string();
  std::ifstream in(file);
  if (!in) {
    std::error_code ec;
    return make_error(
        where, std::filesystem::exists(file, ec) ? "cannot be opened for reading" : "no such file");
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    return make_error(where, std::string("is not valid JSON: ") + e.what());
  }
  if (!j.is_object())
    return make_error(where, "must hold a JSON object {\"A\": ..., ...}");
  return j;
}

Result<StateSpace> read_json(const std::filesystem::path& file) {
  const std::string where = file.string();
  auto parsed = parse_json_object(file);
  if (!parsed)
    return parsed.error();
  const nlohmann::json& j = *parsed;
  StateSpace sys;
  for (auto [name, target] : {std::pair{"A", &sys.A}, std::pair{"B", &sys.B},
                              std::pair{"C", &sys.C}, std::pair{"D", &sys.D}}) {
    if (!j.contains(name))
      return make_error(where, std::string("missing field \"") + name + "\"");
    Result<Eigen::MatrixXd> m = json_matrix(j[name], name, where);
    if (!m)
      return m.error();
    *target = std::move(*m);
  }
  const Eigen::Index n = sys.A.rows();
  fill_empty(sys.B, n, sys.B.cols());
  fill_empty(sys.C, sys.C.rows(), n);
  fill_empty(sys.D, sys.C.rows(), sys.B.cols());
  if (j.contains("Ts")) {
    if (!j["Ts"].is_number())
      return make_error(where, "field \"Ts\" must be a number");
    sys.Ts = j["Ts"].get<double>();
  }
  for (auto [name, target] :
       {std::pair{"input_names", &sys.input_names}, std::pair{"output_names", &sys.output_names},
        std::pair{"state_names", &sys.state_names}}) {
    if (!j.contains(name))
      continue;
    auto names = json_strings(j[name], name, where);
    if (!names)
      return names.error();
    *target = std::move(*names);
  }
  if (Status s = validate(sys, where); !s)
    return s.error();
  return sys;
}

// The declared activity variables by file name (activity_model.hpp), in one list for both formats;
// state indices 1-based as MATLAB counts, 0 for none.
std::vector<std::pair<std::string, Eigen::MatrixXd>> activity_variables(const ActivityModel& a) {
  std::vector<std::pair<std::string, Eigen::MatrixXd>> out;
  const ShapingFilter& f = a.disturbance_filter;
  if (!f.empty()) {
    out.emplace_back("disturbance_filter_A", f.A);
    out.emplace_back("disturbance_filter_B", f.B);
    out.emplace_back("disturbance_filter_C", f.C);
    out.emplace_back("disturbance_filter_D", f.D);
  }
  if (a.sensor_noise.size() > 0) {
    out.emplace_back("sensor_noise", a.sensor_noise);
    out.emplace_back("sensor_noise_rate_hz",
                     Eigen::MatrixXd::Constant(1, 1, a.sensor_noise_rate_hz));
  }
  if (a.has_actuators()) {
    out.emplace_back("actuator_states", (a.actuator_states.array() + 1).cast<double>().matrix());
    out.emplace_back("actuator_limits", a.actuator_limits);
  }
  return out;
}

nlohmann::json json_rows(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

Status write_json(const StateSpace& sys, const Disturbances& w, const Eigen::MatrixXd& rigid,
                  const ActivityModel& activity, const std::filesystem::path& file) {
  nlohmann::json j;
  j["A"] = json_rows(sys.A);
  j["B"] = json_rows(sys.B);
  j["C"] = json_rows(sys.C);
  j["D"] = json_rows(sys.D);
  if (!w.empty()) {
    j["Bw"] = json_rows(w.Bw);
    j["Dw"] = json_rows(w.Dw);
    if (!w.names.empty())
      j["disturbance_names"] = w.names;
  }
  if (rigid.cols() > 0)
    j["rigid_outputs"] = json_rows(rigid);
  for (const auto& [name, m] : activity_variables(activity))
    j[name] = json_rows(m);
  j["Ts"] = sys.Ts;
  if (!sys.input_names.empty())
    j["input_names"] = sys.input_names;
  if (!sys.output_names.empty())
    j["output_names"] = sys.output_names;
  if (!sys.state_names.empty())
    j["state_names"] = sys.state_names;
  std::ofstream out(file);
  if (!out)
    return make_error(file.string(), "cannot be created for writing");
  // 17 significant digits: doubles survive the round trip exactly.
  out << j.dump(2) << "\n";
  if (!out)
    return make_error(file.string(), "write failed");
  return {};
}

Status write_mat(const StateSpace& sys, const Disturbances& dist, const Eigen::MatrixXd& rigid,
                 const ActivityModel& activity, const std::filesystem::path& file) {
  Result<MatFileWriter> created = MatFileWriter::create(file);
  if (!created)
    return created.error();
  MatFileWriter& w = *created;
  for (auto [name, m] : {std::pair{"A", &sys.A}, std::pair{"B", &sys.B}, std::pair{"C", &sys.C},
                         std::pair{"D", &sys.D}}) {
    if (Status s = w.matrix(name, *m); !s)
      return s;
  }
  if (Status s = write_disturbances(w, dist); !s)
    return s;
  if (rigid.cols() > 0) {
    if (Status s = w.matrix("rigid_outputs", rigid); !s)
      return s;
  }
  if (Status s = write_activity_model(w, activity); !s)
    return s;
  if (Status s = w.scalar("Ts", sys.Ts); !s)
    return s;
  for (auto [name, v] :
       {std::pair{"input_names", &sys.input_names}, std::pair{"output_names", &sys.output_names},
        std::pair{"state_names", &sys.state_names}}) {
    if (v->empty())
      continue;
    if (Status s = w.strings(name, *v); !s)
      return s;
  }
  return w.close();
}

// Bw, Dw and disturbance_names through one format's accessors (has, matrix, strings by name).
// Bw and Dw come together or not at all, and names only with them: anything else is a
// half-declared input.
template <class Has, class Matrix, class Strings>
Result<Disturbances> read_declared(const Has& has, const Matrix& matrix, const Strings& strings,
                                   const std::string& where) {
  Disturbances w;
  if (has("Bw") != has("Dw")) {
    return make_error(where, std::string(has("Bw") ? "Bw without Dw" : "Dw without Bw") +
                                 " (disturbance inputs need both, or neither)");
  }
  if (!has("Dw")) {
    if (has("disturbance_names"))
      return make_error(where, "disturbance_names without Bw and Dw");
    return w;
  }
  for (auto [name, target] : {std::pair{"Bw", &w.Bw}, std::pair{"Dw", &w.Dw}}) {
    Result<Eigen::MatrixXd> m = matrix(name);
    if (!m)
      return m.error();
    *target = std::move(*m);
  }
  if (has("disturbance_names")) {
    Result<std::vector<std::string>> names = strings("disturbance_names");
    if (!names)
      return names.error();
    w.names = std::move(*names);
  }
  return w;
}

// Calls read(has, matrix, strings), the by-name accessors of the opened .mat or parsed JSON file,
// and returns its result; an unknown extension, open or parse error instead.
template <class T, class Read>
Result<T> read_variables(const std::filesystem::path& file, const Read& read) {
  const std::string ext = lower_extension(file);
  if (ext != ".mat" && ext != ".json")
    return unknown_extension(file, ext);
  if (ext == ".mat") {
    Result<MatFileReader> opened = MatFileReader::open(file);
    if (!opened)
      return opened.error();
    const MatFileReader& reader = *opened;
    return read([&](const char* name) { return reader.has(name); },
                [&](const char* name) { return reader.matrix(name); },
                [&](const char* name) { return reader.strings(name); });
  }
  const std::string where = file.string();
  auto parsed = parse_json_object(file);
  if (!parsed)
    return parsed.error();
  const nlohmann::json& j = *parsed;
  return read([&](const char* name) { return j.contains(name); },
              [&](const char* name) { return json_matrix(j[name], name, where); },
              [&](const char* name) { return json_strings(j[name], name, where); });
}

}  // namespace

Status write_disturbances(MatFileWriter& out, const Disturbances& w) {
  if (w.empty())
    return {};
  if (Status s = out.matrix("Bw", w.Bw); !s)
    return s;
  if (Status s = out.matrix("Dw", w.Dw); !s)
    return s;
  return w.names.empty() ? Status{} : out.strings("disturbance_names", w.names);
}

Result<StateSpace> read_model(const std::filesystem::path& file) {
  const std::string ext = lower_extension(file);
  if (ext == ".mat")
    return read_mat(file);
  if (ext == ".json")
    return read_json(file);
  return unknown_extension(file, ext);
}

Status write_model(const StateSpace& sys, const std::filesystem::path& file,
                   const Disturbances& disturbances, const Eigen::MatrixXd& rigid_outputs,
                   const ActivityModel& activity) {
  if (Status s = validate(sys, file.string()); !s)
    return s;
  if (!disturbances.empty()) {
    if (Status s = validate(disturbances, sys, file.string()); !s)
      return s;
  }
  if (rigid_outputs.cols() > 0) {
    if (Status s = validate_rigid_outputs(rigid_outputs, sys, file.string()); !s)
      return s;
  }
  if (Status s = validate(activity, sys, disturbances.count(), file.string()); !s)
    return s;
  const std::string ext = lower_extension(file);
  if (ext == ".mat")
    return write_mat(sys, disturbances, rigid_outputs, activity, file);
  if (ext == ".json")
    return write_json(sys, disturbances, rigid_outputs, activity, file);
  return unknown_extension(file, ext);
}

Result<Disturbances> read_disturbances(const std::filesystem::path& file, const StateSpace& sys) {
  Result<Disturbances> w = read_variables<Disturbances>(
      file, [&](const auto& has, const auto& matrix, const auto& strings) {
        return read_declared(has, matrix, strings, file.string());
      });
  if (!w)
    return w;
  if (w->empty()) {  // none declared (or declared with no columns): the model's shapes
    w->Bw.resize(sys.A.rows(), 0);
    w->Dw.resize(sys.C.rows(), 0);
  }
  if (Status s = validate(*w, sys, file.string()); !s)
    return s.error();
  return w;
}

Result<Eigen::MatrixXd> read_rigid_outputs(const std::filesystem::path& file,
                                           const StateSpace& sys) {
  using Declared = std::optional<Eigen::MatrixXd>;
  Result<Declared> r = read_variables<Declared>(
      file, [](const auto& has, const auto& matrix, const auto&) -> Result<Declared> {
        if (!has("rigid_outputs"))
          return Declared{};
        Result<Eigen::MatrixXd> m = matrix("rigid_outputs");
        if (!m)
          return m.error();
        return Declared{std::move(*m)};
      });
  if (!r)
    return r.error();
  if (!r->has_value())
    return Eigen::MatrixXd(sys.C.rows(), 0);
  if (Status s = validate_rigid_outputs(**r, sys, file.string()); !s)
    return s.error();
  return std::move(**r);
}

Status write_activity_model(MatFileWriter& out, const ActivityModel& activity) {
  for (const auto& [name, m] : activity_variables(activity)) {
    if (Status s = out.matrix(name, m); !s)
      return s;
  }
  return {};
}

Result<ActivityModel> read_activity_model(const std::filesystem::path& file, const StateSpace& sys,
                                          Eigen::Index disturbances) {
  const std::string where = file.string();
  Result<ActivityModel> a = read_variables<ActivityModel>(
      file, [&](const auto& has, const auto& matrix, const auto&) -> Result<ActivityModel> {
        ActivityModel out;
        auto read = [&](const char* name, Eigen::MatrixXd& into) -> Status {
          Result<Eigen::MatrixXd> m = matrix(name);
          if (!m)
            return m.error();
          into = std::move(*m);
          return {};
        };
        const char* filter[] = {"disturbance_filter_A", "disturbance_filter_B",
                                "disturbance_filter_C", "disturbance_filter_D"};
        Eigen::MatrixXd* parts[] = {&out.disturbance_filter.A, &out.disturbance_filter.B,
                                    &out.disturbance_filter.C, &out.disturbance_filter.D};
        int declared = 0;
        for (const char* name : filter)
          declared += has(name) ? 1 : 0;
        if (declared != 0 && declared != 4)
          return make_error(where, "disturbance_filter needs all of _A, _B, _C and _D");
        for (int k = 0; k < declared; ++k) {
          if (Status s = read(filter[k], *parts[k]); !s)
            return s.error();
        }
        if (has("sensor_noise") != has("sensor_noise_rate_hz"))
          return make_error(where, "sensor_noise and sensor_noise_rate_hz come together");
        if (has("sensor_noise")) {
          Eigen::MatrixXd noise, rate;
          if (Status s = read("sensor_noise", noise); !s)
            return s.error();
          if (Status s = read("sensor_noise_rate_hz", rate); !s)
            return s.error();
          if (noise.cols() != 1 || rate.size() != 1)
            return make_error(where,
                              "sensor_noise must be p x 1 and sensor_noise_rate_hz a scalar");
          out.sensor_noise = noise.col(0);
          out.sensor_noise_rate_hz = rate(0, 0);
        }
        if (has("actuator_states") != has("actuator_limits"))
          return make_error(where, "actuator_states and actuator_limits come together");
        if (has("actuator_states")) {
          Eigen::MatrixXd states;
          if (Status s = read("actuator_states", states); !s)
            return s.error();
          if (Status s = read("actuator_limits", out.actuator_limits); !s)
            return s.error();
          if ((states.array() != states.array().round()).any() || (states.array() < 0.0).any() ||
              (states.array() > 1e9).any())
            return make_error(where, "actuator_states must hold state numbers >= 1 (0: none)");
          out.actuator_states = (states.array() - 1.0).cast<int>().matrix();
        }
        return out;
      });
  if (!a)
    return a.error();
  if (Status s = validate(*a, sys, disturbances, where); !s)
    return s.error();
  return a;
}

}  // namespace midaas::lti
