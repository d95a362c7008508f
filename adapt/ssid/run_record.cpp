#include "adapt/ssid/run_record.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "adapt/lti/mat_file.hpp"
#include "adapt/lti/state_space.hpp"

namespace midaas::ssid {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) {
    const auto b = item.find_first_not_of(" \t\r");
    const auto e = item.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : item.substr(b, e - b + 1));
  }
  return out;
}

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// What both formats promise (run_record.hpp), checked once after either reader.
Status check_record(const RunRecord& r, const std::string& where) {
  if (r.u.rows() != r.y.rows()) {
    return make_error(where, "mismatched lengths: u has " + std::to_string(r.u.rows()) +
                                 " samples, y has " + std::to_string(r.y.rows()));
  }
  if (r.u.rows() < 2)
    return make_error(where, "fewer than two samples");
  if (r.u.cols() == 0)
    return make_error(where, "no input channels (u has no columns)");
  if (r.y.cols() == 0)
    return make_error(where, "no output channels (y has no columns)");
  if (!std::isfinite(r.Ts) || r.Ts <= 0.0) {
    std::ostringstream s;
    s << "sample time Ts is " << r.Ts << ", must be finite and > 0";
    return make_error(where, s.str());
  }
  for (const auto& [m, name] : {std::pair{&r.u, "u"}, std::pair{&r.y, "y"}}) {
    for (Eigen::Index k = 0; k < m->rows(); ++k) {
      for (Eigen::Index c = 0; c < m->cols(); ++c) {
        if (!std::isfinite((*m)(k, c))) {
          return make_error(where, std::string(name) + " sample " + std::to_string(k + 1) +
                                       ", channel " + std::to_string(c + 1) + " is not finite");
        }
        if (std::abs((*m)(k, c)) > lti::kLargestEntry) {
          std::ostringstream s;
          s << name << " sample " << k + 1 << ", channel " << c + 1 << " is " << (*m)(k, c)
            << " (beyond 1e100: rescale the record's units)";
          return make_error(where, s.str());
        }
      }
    }
  }
  for (const auto& [names, m, what] : {std::tuple{&r.input_names, &r.u, "input_names"},
                                       std::tuple{&r.output_names, &r.y, "output_names"}}) {
    if (!names->empty() && names->size() != static_cast<std::size_t>(m->cols())) {
      return make_error(where, std::string(what) + " has " + std::to_string(names->size()) +
                                   " names for " + std::to_string(m->cols()) + " channels");
    }
  }
  return {};
}

Result<RunRecord> read_mat(const std::filesystem::path& file, const std::string& input_list) {
  const std::string where = file.string();
  auto r = lti::MatFileReader::open(file);
  if (!r)
    return r.error();
  RunRecord rec;
  auto u = r->matrix("u");
  if (!u)
    return u.error();
  auto y = r->matrix("y");
  if (!y)
    return y.error();
  auto ts = r->scalar("Ts");
  if (!ts)
    return ts.error();
  rec.u = *u;
  rec.y = *y;
  rec.Ts = *ts;
  for (auto [name, target] :
       {std::pair{"input_names", &rec.input_names}, std::pair{"output_names", &rec.output_names}}) {
    if (!r->has(name))
      continue;
    auto n = r->strings(name);
    if (!n)
      return n.error();
    *target = *n;
  }
  if (Status s = check_record(rec, where); !s)
    return s.error();
  if (input_list.empty())
    return rec;
  // Keep the named input columns, in the order given (e.g. drop an unexcited throttle).
  if (rec.input_names.empty())
    return make_error(where, "--inputs needs input_names with one name per column of u");
  const auto wanted = split(input_list, ',');
  Eigen::MatrixXd kept(rec.u.rows(), static_cast<Eigen::Index>(wanted.size()));
  for (std::size_t j = 0; j < wanted.size(); ++j) {
    const auto it = std::find(rec.input_names.begin(), rec.input_names.end(), wanted[j]);
    if (it == rec.input_names.end())
      return make_error(where, "input '" + wanted[j] + "' not in input_names");
    kept.col(static_cast<Eigen::Index>(j)) = rec.u.col(it - rec.input_names.begin());
  }
  rec.u = kept;
  rec.input_names = wanted;
  return rec;
}

// One number of a CSV cell: the whole cell, finite (strtod also takes "nan", "inf", 1e999).
bool parse_cell(const std::string& cell, double& out) {
  char* end = nullptr;
  out = std::strtod(cell.c_str(), &end);
  return end != cell.c_str() && *end == '\0' && std::isfinite(out);
}

Result<RunRecord> read_csv(const std::filesystem::path& file, const std::string& input_list) {
  const std::string where = file.string();
  std::ifstream in(file);
  if (!in)
    return make_error(where, "cannot open");
  std::string line;
  if (!std::getline(in, line))
    return make_error(where, "empty file (expected a header row)");
  auto header = split(line, ',');
  if (header.size() < 3) {
    return make_error(where, "need a time column and at least one input and output" +
                                 std::string(line.find(';') != std::string::npos
                                                 ? " (the header has ';': columns are separated "
                                                   "by ',')"
                                                 : ""));
  }
  for (std::size_t c = 0; c < header.size(); ++c) {
    std::string& h = header[c];
    if (h.size() >= 2 && h.front() == '"' && h.back() == '"')  // R's write.csv quotes names
      h = h.substr(1, h.size() - 2);
    if (h.empty())
      return make_error(where, "header column " + std::to_string(c + 1) + " has no name");
    const auto first = std::find(header.begin(), header.begin() + static_cast<long>(c), h);
    if (first != header.begin() + static_cast<long>(c)) {
      return make_error(where, "header columns " + std::to_string(first - header.begin() + 1) +
                                   " and " + std::to_string(c + 1) + " are both named '" + h + "'");
    }
  }
  std::vector<bool> is_input(header.size(), false);
  const auto wanted = input_list.empty() ? std::vector<std::string>{} : split(input_list, ',');
  for (const auto& w : wanted) {
    const auto it = std::find(header.begin() + 1, header.end(), w);
    if (it == header.end())
      return make_error(where, "input column '" + w + "' not in the header");
    is_input[static_cast<std::size_t>(it - header.begin())] = true;
  }
  if (wanted.empty()) {
    for (std::size_t c = 1; c < header.size(); ++c) {
      const auto& h = header[c];
      is_input[c] = h.size() > 4 && h.compare(h.size() - 4, 4, "_cmd") == 0;
    }
  }
  RunRecord rec;
  std::vector<std::size_t> ucols, ycols;
  for (std::size_t c = 1; c < header.size(); ++c) {
    (is_input[c] ? ucols : ycols).push_back(c);
    (is_input[c] ? rec.input_names : rec.output_names).push_back(header[c]);
  }
  if (ucols.empty())
    return make_error(where, "no input columns (name them with --inputs or end them in _cmd)");
  if (ycols.empty())
    return make_error(where, "no output columns");
  std::vector<std::vector<double>> rows;
  long lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    const auto cells = split(line, ',');
    if (cells.size() != header.size()) {
      return make_error(where, "line " + std::to_string(lineno) + " has " +
                                   std::to_string(cells.size()) + " fields, the header has " +
                                   std::to_string(header.size()));
    }
    std::vector<double> v(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (!parse_cell(cells[c], v[c])) {
        return make_error(where, "line " + std::to_string(lineno) + ", column '" + header[c] +
                                     "': not a finite number ('" + cells[c] + "')");
      }
    }
    rows.push_back(std::move(v));
  }
  if (rows.size() < 2)
    return make_error(where, "fewer than two samples");
  const auto n = static_cast<Eigen::Index>(rows.size());
  rec.u.resize(n, static_cast<Eigen::Index>(ucols.size()));
  rec.y.resize(n, static_cast<Eigen::Index>(ycols.size()));
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& r = rows[static_cast<std::size_t>(k)];
    for (std::size_t j = 0; j < ucols.size(); ++j)
      rec.u(k, static_cast<Eigen::Index>(j)) = r[ucols[j]];
    for (std::size_t j = 0; j < ycols.size(); ++j)
      rec.y(k, static_cast<Eigen::Index>(j)) = r[ycols[j]];
  }
  rec.Ts = (rows.back()[0] - rows.front()[0]) / static_cast<double>(n - 1);
  if (!(rec.Ts > 0.0))
    return make_error(where, "column '" + header[0] + "': time does not increase");
  for (Eigen::Index k = 1; k < n; ++k) {
    const double dt =
        rows[static_cast<std::size_t>(k)][0] - rows[static_cast<std::size_t>(k - 1)][0];
    if (std::abs(dt - rec.Ts) > 1e-3 * rec.Ts) {
      return make_error(where,
                        "time column is not uniformly sampled near line " + std::to_string(k + 2));
    }
  }
  if (Status s = check_record(rec, where); !s)
    return s.error();
  return rec;
}

}  // namespace

Result<RunRecord> read_run_record(const std::filesystem::path& file, const std::string& inputs) {
  const std::string ext = lower_extension(file);
  if (ext == ".mat")
    return read_mat(file, inputs);
  if (ext == ".csv")
    return read_csv(file, inputs);
  return make_error(file.string(), "unknown data format (expected .mat or .csv)");
}

}  // namespace midaas::ssid
