// Named cases for what fuzzing the loaders found (each input is in the corpus as regress_*), and
// a check that the corpus's valid_* seeds load: a corpus of inputs that all fail early would let
// the mutations test only the first error of each loader.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <vector>

#include "adapt/lti/mat_file.hpp"
#include "adapt/lti/model_file.hpp"
#include "adapt/ssid/identify_options.hpp"
#include "adapt/ssid/run_record.hpp"
#include "fcs/app/gain_file.hpp"
#include "fcs/config/fcs_config.hpp"
#include "hal/dds/sample_wire.hpp"
#include "plant_sim/aircraft/aircraft_config.hpp"
#include "plant_sim/sim/scenario.hpp"
#include "tests/fuzz/corpus_mutation.hpp"
#include "tests/fuzz/input_targets.hpp"
#include "tests/fuzz/scratch_file.hpp"

namespace midaas::test {
namespace {

std::vector<std::uint8_t> seed(const std::string& corpus, const std::string& file) {
  std::ifstream in(corpus_dir(corpus) / file, std::ios::binary);
  EXPECT_TRUE(in) << corpus << "/" << file;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string text_seed(const std::string& corpus, const std::string& file) {
  const auto b = seed(corpus, file);
  return {b.begin(), b.end()};
}

// The loader's error for a seed, or "" when it was accepted.
template <class Load>
std::string error_of(Load&& load) {
  auto r = load();
  return r ? "" : r.error().message;
}

TEST(LoaderRegression, GainSideFileWithNonBooleanValidIsAnError) {
  // json::value("valid", false) threw type_error out of read_gain_file for "valid": "yes".
  const auto b = seed("gain_file", "regress_valid_not_boolean.mat");
  EXPECT_EQ(fuzz_gain_file(b.data(), b.size()), "");
  const auto m = error_of([] { return fcs::read_gain_file(scratch_path("G.mat"), 4, 1); });
  EXPECT_NE(m.find("G.json: valid is not true"), std::string::npos) << m;
}

TEST(LoaderRegression, GainSideFileNamesMustBeStrings) {
  // names[i].get<std::string>() threw on a number; get<vector<string>> on a null entry.
  for (const char* file :
       {"regress_input_name_not_string.mat", "regress_output_names_not_strings.mat"}) {
    const auto b = seed("gain_file", file);
    EXPECT_EQ(fuzz_gain_file(b.data(), b.size()), "") << file;
    const auto m = error_of([] { return fcs::read_gain_file(scratch_path("G.mat"), 4, 1); });
    EXPECT_NE(m.find("is not a string"), std::string::npos) << file << ": " << m;
  }
}

TEST(LoaderRegression, FcsConfigIntegerBeyondLongLongIsOutOfRange) {
  // 18446744073709551615 wrapped to -1 and passed as "no CPU pinning".
  const auto m = error_of([] {
    return fcs::parse_fcs_config(text_seed("fcs_config", "regress_unsigned_wraps.json"), "f");
  });
  EXPECT_EQ(m, "f: loop.cpu is 18446744073709551615, must be in [-1, 1023]");
}

TEST(LoaderRegression, FcsConfigDefaultChannelBeyondSensorCountIsAnError) {
  // sensor_count 2 with the default SAS channels 0..3 passed: the SAS read channels 2 and 3.
  const auto m = error_of([] {
    return fcs::parse_fcs_config(
        text_seed("fcs_config", "regress_sensor_count_below_channels.json"), "f");
  });
  EXPECT_EQ(m, "f: sas.yaw_rate_channel is 2, beyond loop.sensor_count 2");
}

TEST(LoaderRegression, JsonNumberBeyondADoubleIsAnErrorNotAThrow) {
  // nlohmann throws out_of_range (406), not parse_error, for 1e999: it escaped read_model,
  // parse_scenario and parse_aircraft_config, which caught parse_error only.
  const auto b = seed("model_json", "regress_number_overflow.json");
  const auto path = scratch_file("model.json", b.data(), b.size());
  EXPECT_NE(error_of([&] { return lti::read_model(path); }).find("is not valid JSON: "),
            std::string::npos);
  const auto expect_json_error = [](const char* corpus, auto parse) {
    const std::string text = text_seed(corpus, "regress_number_overflow.json");
    const std::string m = error_of([&] { return parse(text, "x.json"); });
    EXPECT_EQ(m.rfind("x.json: invalid JSON: ", 0), 0u) << corpus << ": " << m;
  };
  expect_json_error("scenario", plant::parse_scenario);
  expect_json_error("aircraft_config", plant::parse_aircraft_config);
}

TEST(LoaderRegression, DoubletHalfPeriodBelowAMillisecondIsAnError) {
  // 1e-320 passed "> 0" and made a doublet that ends where it starts; so does any half period
  // below the rounding of start_s.
  const auto m = error_of([] {
    return plant::parse_scenario(text_seed("scenario", "regress_doublet_half_period.json"), "s");
  });
  EXPECT_EQ(m.rfind("s: pilot[1].half_period_s: ", 0), 0u) << m;
  const std::string tiny = R"({"pilot": [{"type": "doublet", "axis": "roll", "start_s": 1e6,
                                          "half_period_s": 1e-9, "amplitude_rad": 0.1}]})";
  EXPECT_EQ(error_of([&] { return plant::parse_scenario(tiny, "s"); }),
            "s: pilot[0].half_period_s: must be in [0.001, 10000], got 1e-09");
}

TEST(LoaderRegression, AircraftNumbersOfImplausibleMagnitudeAreErrors) {
  // A sensor coordinate and an elastic-axis position of -1e308 passed their own checks, and the
  // built model's C and A had -inf entries.
  for (const auto& [file, field] :
       {std::pair{"regress_sensor_position_overflow.json", "a: sensors[1].position_m: is -1e+308"},
        std::pair{"regress_geometry_overflow.json",
                  "a: structure.stabilator.elastic_axis_x_root_m: is -1e+308"}}) {
    const auto b = seed("aircraft_config", file);
    EXPECT_EQ(fuzz_aircraft_config(b.data(), b.size()), "") << file;
    const auto m = error_of(
        [&] { return plant::parse_aircraft_config(std::string(b.begin(), b.end()), "a"); });
    EXPECT_EQ(m.rfind(field, 0), 0u) << m;
  }
}

TEST(LoaderRegression, MatHeadersThatLieAreCorruptNotAllocations) {
  // libmatio 1.5.23 allocates what a header announces before reading it: a cell count behind an
  // untyped name, a char data tag of 0xfffffffe bytes, a cell element running past its array, a
  // dimensions tag read at a fixed offset, counts of function-handle arrays, a "MATLAB 7.3" text
  // over a v5 version (gigabytes, or ASan's allocation-size-too-big, from ~1 KB files).
  for (const auto& [corpus, file] :
       {std::pair{"model_mat", "regress_cell_count_behind_untyped_name.mat"},
        std::pair{"model_mat", "regress_char_count_in_cell.mat"},
        std::pair{"model_mat", "regress_cell_element_past_its_array.mat"},
        std::pair{"model_mat", "regress_dims_tag_at_fixed_offset.mat"},
        std::pair{"model_mat", "regress_function_class_count.mat"},
        std::pair{"run_mat", "regress_flags_tag_longer_than_8.mat"},
        std::pair{"run_mat", "regress_v73_text_over_v5_version.mat"}}) {
    const auto b = seed(corpus, file);
    const auto path = scratch_file("lying.mat", b.data(), b.size());
    const auto m = error_of([&] { return lti::MatFileReader::open(path); });
    EXPECT_NE(m.find(": variable "), std::string::npos) << file << ": " << m;
    EXPECT_NE(m.find("is corrupt"), std::string::npos) << file << ": " << m;
  }
}

TEST(LoaderRegression, EmptyRigidOutputsIsAnErrorNotACrash) {
  // A 2 x 0 rigid_outputs reached Eigen's ColPivHouseholderQR, which reads past an empty matrix.
  const auto b = seed("model_mat", "regress_rigid_outputs_empty.mat");
  const auto path = scratch_file("model.mat", b.data(), b.size());
  auto sys = lti::read_model(path);
  ASSERT_TRUE(sys) << sys.error().message;
  const auto m = error_of([&] { return lti::read_rigid_outputs(path, *sys); });
  EXPECT_NE(m.find("rigid_outputs has no non-zero direction (2 x 0)"), std::string::npos) << m;
}

TEST(LoaderRegression, CsvRecordNeedsAdvancingTimeAndFiniteCells) {
  // A constant time column gave Ts = 0 and passed the uniform-sampling check; strtod took "inf";
  // a 3e300 cell overflowed the identification ("singular value 1 is 0 (relative -nan)").
  for (const auto& [file, expected] :
       {std::pair{"regress_time_does_not_advance.csv", "column 'time': time does not increase"},
        std::pair{"regress_infinite_cells.csv", "column 'aileron_cmd': not a finite number"},
        std::pair{"regress_huge_cells.csv", "y sample 2, channel 1 is 3e+300 (beyond 1e100"}}) {
    const auto b = seed("run_csv", file);
    const auto path = scratch_file("run.csv", b.data(), b.size());
    const auto m = error_of([&] { return ssid::read_run_record(path, ""); });
    EXPECT_NE(m.find(expected), std::string::npos) << file << ": " << m;
  }
}

TEST(LoaderRegression, CsvHeaderNamesMayBeQuotedButNotRepeated) {
  // R's write.csv quotes every name: it read as "no input columns". Two columns of one name both
  // became channels of that name.
  {
    const auto b = seed("run_csv", "regress_quoted_header.csv");
    const auto path = scratch_file("run.csv", b.data(), b.size());
    auto rec = ssid::read_run_record(path, "");
    ASSERT_TRUE(rec) << rec.error().message;
    EXPECT_EQ(rec->input_names, std::vector<std::string>{"aileron_cmd"});
    EXPECT_EQ(rec->output_names, std::vector<std::string>{"p"});
  }
  const auto b = seed("run_csv", "regress_duplicate_columns.csv");
  const auto path = scratch_file("run.csv", b.data(), b.size());
  const auto m = error_of([&] { return ssid::read_run_record(path, ""); });
  EXPECT_NE(m.find("header columns 3 and 4 are both named 'p'"), std::string::npos) << m;
}

TEST(LoaderRegression, MatRecordChecksSampleTimeSamplesAndNames) {
  for (const auto& [file, expected] :
       {std::pair{"broken_ts_negative.mat", "sample time Ts is -0.01"},
        std::pair{"broken_inf_sample.mat", "y sample 1, channel 1 is not finite"},
        std::pair{"broken_names.mat", "output_names has 1 names for 2 channels"}}) {
    const auto b = seed("run_mat", file);
    const auto path = scratch_file("run.mat", b.data(), b.size());
    const auto m = error_of([&] { return ssid::read_run_record(path, ""); });
    EXPECT_NE(m.find(expected), std::string::npos) << file << ": " << m;
  }
}

TEST(LoaderRegression, DdsPilotSampleOutOfRangeOrNanIsRejected) {
  // from_wire passed a NaN stick into the loop's command sum.
  for (const char* file : {"pilot_nan_stick.bin", "pilot_out_of_range.bin"}) {
    const auto b = seed("dds_sample", file);
    MidaasDds_PilotCommand w{};
    std::memcpy(&w, b.data(), std::min(b.size(), sizeof w));
    hal::PilotCommand p;
    EXPECT_FALSE(hal::dds::from_wire(w, p)) << file;
  }
}

// How each corpus's seeds are loaded: the loader's error for the seed's bytes, or "".
using SeedLoader =
    std::function<std::string(const std::vector<std::uint8_t>& bytes, const std::string& name)>;

std::string load_model(const std::vector<std::uint8_t>& b, const std::string& name) {
  const auto path = scratch_file(name, b.data(), b.size());
  return error_of([&] { return lti::read_model(path); });
}

std::string load_run(const std::vector<std::uint8_t>& b, const std::string& name) {
  const auto path = scratch_file(name, b.data(), b.size());
  return error_of([&] { return ssid::read_run_record(path, ""); });
}

std::string load_gain(const std::vector<std::uint8_t>& b, const std::string&) {
  const std::string verdict = fuzz_gain_file(b.data(), b.size());  // writes G.mat and G.json
  return verdict.empty() ? error_of([] { return fcs::read_gain_file(scratch_path("G.mat"), 4, 1); })
                         : verdict;
}

template <class Parse>
SeedLoader text_loader(Parse parse) {
  return [parse](const std::vector<std::uint8_t>& b, const std::string& name) {
    return error_of([&] { return parse(std::string(b.begin(), b.end()), name); });
  };
}

// Every valid_* seed is accepted by its loader (the targets accept errors too, so they alone
// would not notice a seed that no longer loads).
TEST(LoaderRegression, ValidSeedsLoad) {
  const std::vector<std::pair<const char*, SeedLoader>> loaders = {
      {"model_mat", load_model},
      {"model_json", load_model},
      {"run_csv", load_run},
      {"run_mat", load_run},
      {"gain_file", load_gain},
      {"fcs_config", text_loader(fcs::parse_fcs_config)},
      {"scenario", text_loader(plant::parse_scenario)},
      {"aircraft_config", text_loader(plant::parse_aircraft_config)},
      {"identify_options", text_loader([](const std::string& t, const std::string& where) {
         return ssid::options_from_json(t, {}, where);
       })}};
  for (const auto& [corpus, load] : loaders) {
    int valid = 0;
    for (const auto& entry : std::filesystem::directory_iterator(corpus_dir(corpus))) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("valid_", 0) != 0)
        continue;
      ++valid;
      EXPECT_EQ(load(seed(corpus, name), name), "") << corpus << "/" << name;
    }
    EXPECT_GT(valid, 0) << corpus;
  }
}

}  // namespace
}  // namespace midaas::test
