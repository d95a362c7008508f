#pragma once
// A recorded run for identification (`midaas identify --data`): .mat with u (N x m), y (N x p),
// Ts and optional input_names / output_names cell arrays; or .csv with a header row, the time in
// the first column (uniformly sampled) and one channel per further column. Errors name the file
// and the variable, line or column.

#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

#include "platform/core/result.hpp"

namespace midaas::ssid {

// Invariants of a record read: u and y have the same N >= 2 rows, at least one column each, every
// entry finite; Ts finite and > 0; each name list empty or one name per column.
struct RunRecord {
  Eigen::MatrixXd u, y;
  double Ts = 0.0;
  std::vector<std::string> input_names, output_names;
};

// `inputs`: comma-separated input channels to keep, in that order (.mat: names in input_names;
// .csv: header columns); empty: all of u (.mat), or the columns ending in _cmd (.csv).
Result<RunRecord> read_run_record(const std::filesystem::path& file, const std::string& inputs);

}  // namespace midaas::ssid
