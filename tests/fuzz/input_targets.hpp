#pragma once
// The fuzz targets for every file and sample a user or a bus hands the product, beside the CAN
// one (can_frame_fuzz.hpp). Each takes one input and returns "" when every property held, else
// what broke. The properties: nothing is thrown out, and the loader either gives a clear error
// (a message that starts with the file or source it read) or a result that keeps the loader's
// documented invariants. Shared by the libFuzzer binaries (fuzz_<name>, clang) and the
// deterministic corpus tests (test_fuzz_inputs); README.md lists what each checks.

#include <cstddef>
#include <cstdint>
#include <string>

namespace midaas::test {

std::string fuzz_model_mat(const std::uint8_t* data, std::size_t size);   // adapt/lti model_file
std::string fuzz_model_json(const std::uint8_t* data, std::size_t size);  // adapt/lti model_file
std::string fuzz_run_csv(const std::uint8_t* data, std::size_t size);     // adapt/ssid run_record
std::string fuzz_run_mat(const std::uint8_t* data, std::size_t size);     // adapt/ssid run_record
std::string fuzz_gain_file(const std::uint8_t* data, std::size_t size);   // fcs/app gain_file
std::string fuzz_fcs_config(const std::uint8_t* data, std::size_t size);  // fcs/config
std::string fuzz_scenario(const std::uint8_t* data, std::size_t size);    // plant_sim/sim
std::string fuzz_aircraft_config(const std::uint8_t* data, std::size_t size);   // plant_sim
std::string fuzz_identify_options(const std::uint8_t* data, std::size_t size);  // adapt/ssid
std::string fuzz_dds_sample(const std::uint8_t* data, std::size_t size);        // hal/dds

}  // namespace midaas::test
