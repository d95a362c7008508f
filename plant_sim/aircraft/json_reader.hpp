#pragma once
// Small checked access to a parsed JSON document: every failure names the file and the field
// path (e.g. "fa18c.json: modes[3].frequency_hz: must be > 0, got -1") — used by the aircraft
// config and the scenario reader.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "platform/core/result.hpp"

namespace midaas::plant::detail {

// Parses text; a syntax error names file, line and column.
Result<nlohmann::json> parse_json_text(const std::string& text, const std::string& source);

class JsonReader {
 public:
  JsonReader(const nlohmann::json& node, std::string source, std::string path)
      : node_(&node), source_(std::move(source)), path_(std::move(path)) {}

  const nlohmann::json& node() const { return *node_; }
  const std::string& path() const { return path_; }
  bool has(const std::string& key) const;

  Result<JsonReader> object(const std::string& key) const;              // required sub-object
  Result<std::vector<JsonReader>> array(const std::string& key) const;  // required array
  // Numbers are 0 or of magnitude kSmallest..kLargest: no quantity of an aircraft or a scenario
  // comes near either end, and beyond them the model's products and quotients overflow to inf
  // (found by fuzzing: a coordinate of -1e308 passed every range check of its own).
  static constexpr double kSmallest = 1e-12, kLargest = 1e16;
  Result<double> number(const std::string& key) const;
  Result<double> number(const std::string& key, double fallback) const;  // optional
  Result<std::string> text(const std::string& key) const;
  Result<std::string> text(const std::string& key, const std::string& fallback) const;
  Result<std::vector<double>> numbers(const std::string& key, std::size_t count) const;
  Result<std::vector<std::string>> keys() const;            // object keys
  Result<JsonReader> member(const std::string& key) const;  // any type

  Error error(const std::string& key, const std::string& what) const;
  Error error(const std::string& what) const;  // about this node itself
  std::string field(const std::string& key) const;

 private:
  const nlohmann::json* node_;
  std::string source_, path_;
};

// Checks lo <= v <= hi (inclusive) with a message naming the field.
Status check_range(const JsonReader& r, const std::string& key, double v, double lo, double hi);
Status check_positive(const JsonReader& r, const std::string& key, double v);

}  // namespace midaas::plant::detail
