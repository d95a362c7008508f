// Identification data (midaas identify --data): read_run_record on .csv and .mat records.
#include <cmath>

#include "adapt/ssid/run_record.hpp"
#include "tests/fuzz/input_targets.hpp"
#include "tests/fuzz/loader_verdict.hpp"
#include "tests/fuzz/scratch_file.hpp"

namespace midaas::test {
namespace {

// run_record.hpp's invariants, checked from outside.
std::string check_run_record(const std::filesystem::path& file) {
  auto rec = ssid::read_run_record(file, "");
  if (!rec)
    return unclear_error(rec.error(), file.string());
  const ssid::RunRecord& r = *rec;
  if (r.u.rows() != r.y.rows() || r.u.rows() < 2 || r.u.cols() < 1 || r.y.cols() < 1)
    return "record shapes: u " + std::to_string(r.u.rows()) + " x " + std::to_string(r.u.cols()) +
           ", y " + std::to_string(r.y.rows()) + " x " + std::to_string(r.y.cols());
  if (!r.u.allFinite() || !r.y.allFinite() || !std::isfinite(r.Ts) || !(r.Ts > 0.0))
    return "record has a non-finite sample or a sample time that is not > 0";
  const auto names_fit = [](const std::vector<std::string>& n, Eigen::Index cols) {
    return n.empty() || n.size() == static_cast<std::size_t>(cols);
  };
  if (!names_fit(r.input_names, r.u.cols()) || !names_fit(r.output_names, r.y.cols()))
    return "channel names do not match the columns";
  return "";
}

}  // namespace

std::string fuzz_run_csv(const std::uint8_t* data, std::size_t size) {
  return without_throwing([&] { return check_run_record(scratch_file("run.csv", data, size)); });
}

std::string fuzz_run_mat(const std::uint8_t* data, std::size_t size) {
  return without_throwing([&] { return check_run_record(scratch_file("run.mat", data, size)); });
}

}  // namespace midaas::test
