// Identification options (midaas identify --config): options_from_json over the defaults.
#include <cmath>

#include "adapt/ssid/identify_options.hpp"
#include "tests/fuzz/input_targets.hpp"
#include "tests/fuzz/loader_verdict.hpp"

namespace midaas::test {
namespace {

// The ranges identify_options.hpp documents, and every number finite.
std::string check_options(const ssid::IdentifyOptions& o) {
  for (double v :
       {o.reduction_band_hz, o.band_power_fraction, o.over_order_factor, o.innovation_floor,
        o.rank_tolerance, o.order_tolerance, o.max_pole_radius, o.modal_condition_limit}) {
    if (!std::isfinite(v))
      return "a numeric option is not finite";
  }
  for (Eigen::Index v : {o.order, o.identification_order, o.max_order, o.block_rows,
                         o.block_rows_margin, o.excitation_channels}) {
    if (v < 0)
      return "a count option is negative";
  }
  if (!(o.innovation_floor > 0 && o.innovation_floor < 1) || o.chunk <= 0 ||
      !(o.max_pole_radius > 0) || !(o.modal_condition_limit > 1) || o.rank_tolerance < 0 ||
      o.reduction_band_hz < 0 || o.order_tolerance < 0)
    return "an option is outside its documented range";
  return "";
}

}  // namespace

std::string fuzz_identify_options(const std::uint8_t* data, std::size_t size) {
  const auto parse = [](const std::string& text, const std::string& where) {
    return ssid::options_from_json(text, ssid::IdentifyOptions{}, where);
  };
  return judge_text(data, size, "identify.json", parse, check_options);
}

}  // namespace midaas::test
