#include "plant_sim/aircraft/json_reader.hpp"

#include <cmath>
#include <sstream>

namespace midaas::plant::detail {
namespace {

bool plausible(double v) {
  const double a = std::abs(v);
  return a == 0.0 || (a >= JsonReader::kSmallest && a <= JsonReader::kLargest);
}

std::string magnitude_error(double v) {
  std::ostringstream s;
  s << "is " << v << ", not 0 nor of a magnitude in [" << JsonReader::kSmallest << ", "
    << JsonReader::kLargest << "]";
  return s.str();
}

}  // namespace

Result<nlohmann::json> parse_json_text(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based; turn it into line:column for a human.
    std::size_t line = 1, column = 1;
    const std::size_t end = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::ostringstream s;
    s << source << ":" << line << ":" << column;
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    return make_error(s.str(),
                      "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const nlohmann::json::exception& e) {
    // Not a syntax error but still the text's fault: a number beyond a double (1e999).
    return make_error(source, std::string("invalid JSON: ") + e.what());
  }
}

std::string JsonReader::field(const std::string& key) const {
  if (key.empty())
    return path_;
  if (!key.empty() && key.front() == '[')
    return path_ + key;
  return path_.empty() ? key : path_ + "." + key;
}

Error JsonReader::error(const std::string& key, const std::string& what) const {
  return make_error(source_ + ": " + field(key), what);
}

Error JsonReader::error(const std::string& what) const {
  return make_error(source_ + ": " + (path_.empty() ? std::string("(document)") : path_), what);
}

bool JsonReader::has(const std::string& key) const {
  return node_->is_object() && node_->contains(key);
}

Result<JsonReader> JsonReader::member(const std::string& key) const {
  if (!node_->is_object())
    return error("must be an object");
  if (!node_->contains(key))
    return error(key, "missing (required)");
  return JsonReader(node_->at(key), source_, field(key));
}

Result<JsonReader> JsonReader::object(const std::string& key) const {
  auto m = member(key);
  if (!m)
    return m.error();
  if (!m->node().is_object())
    return error(key, "must be an object");
  return m;
}

Result<std::vector<JsonReader>> JsonReader::array(const std::string& key) const {
  auto m = member(key);
  if (!m)
    return m.error();
  if (!m->node().is_array())
    return error(key, "must be an array");
  std::vector<JsonReader> out;
  for (std::size_t i = 0; i < m->node().size(); ++i) {
    out.emplace_back(m->node().at(i), source_, field(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

Result<double> JsonReader::number(const std::string& key) const {
  auto m = member(key);
  if (!m)
    return m.error();
  if (!m->node().is_number())
    return error(key, "must be a number, got " + m->node().dump());
  const double v = m->node().get<double>();
  if (!plausible(v))
    return error(key, magnitude_error(v));
  return v;
}

Result<double> JsonReader::number(const std::string& key, double fallback) const {
  if (!has(key))
    return fallback;
  return number(key);
}

Result<std::string> JsonReader::text(const std::string& key) const {
  auto m = member(key);
  if (!m)
    return m.error();
  if (!m->node().is_string())
    return error(key, "must be a string, got " + m->node().dump());
  return m->node().get<std::string>();
}

Result<std::string> JsonReader::text(const std::string& key, const std::string& fallback) const {
  if (!has(key))
    return fallback;
  return text(key);
}

Result<std::vector<double>> JsonReader::numbers(const std::string& key, std::size_t count) const {
  auto m = member(key);
  if (!m)
    return m.error();
  const auto& n = m->node();
  if (!n.is_array() || n.size() != count) {
    return error(key, "must be an array of " + std::to_string(count) + " numbers");
  }
  std::vector<double> out;
  for (const auto& v : n) {
    if (!v.is_number())
      return error(key, "must be an array of numbers, got " + n.dump());
    if (!plausible(v.get<double>()))
      return error(key, magnitude_error(v.get<double>()));
    out.push_back(v.get<double>());
  }
  return out;
}

Result<std::vector<std::string>> JsonReader::keys() const {
  if (!node_->is_object())
    return error("must be an object");
  std::vector<std::string> out;
  for (auto it = node_->begin(); it != node_->end(); ++it)
    out.push_back(it.key());
  return out;
}

Status check_range(const JsonReader& r, const std::string& key, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    std::ostringstream s;
    s << "must be in [" << lo << ", " << hi << "], got " << v;
    return r.error(key, s.str());
  }
  return {};
}

Status check_positive(const JsonReader& r, const std::string& key, double v) {
  if (!(v > 0.0)) {
    std::ostringstream s;
    s << "must be > 0, got " << v;
    return r.error(key, s.str());
  }
  return {};
}

}  // namespace midaas::plant::detail
