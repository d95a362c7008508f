# Fuzzing of everything a user or a bus hands the product (README.md lists the targets).
# - test_hal_fuzz_can, test_fuzz_inputs (ctest label fuzz, gcc): deterministic, every build.
# - fuzz_<target> (the fuzz preset only: clang++ with libFuzzer, ASan and UBSan), see README.md.
add_library(midaas_can_fuzz STATIC can_frame_fuzz.cpp)
target_link_libraries(midaas_can_fuzz PUBLIC midaas::hal_loopback)
midaas_warnings(midaas_can_fuzz)
midaas_gtest(NAME test_hal_fuzz_can LABEL fuzz TIMEOUT 60 SOURCES can_frame_fuzz_test.cpp
  DEPS midaas_can_fuzz)

set(input_targets model_mat model_json run_csv run_mat gain_file fcs_config scenario
                  aircraft_config identify_options dds_sample)
add_library(midaas_input_fuzz STATIC
  model_file_fuzz.cpp run_record_fuzz.cpp gain_file_fuzz.cpp fcs_config_fuzz.cpp scenario_fuzz.cpp
  aircraft_config_fuzz.cpp identify_options_fuzz.cpp dds_sample_fuzz.cpp scratch_file.cpp
  loader_verdict.cpp)
target_include_directories(midaas_input_fuzz PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(midaas_input_fuzz PUBLIC midaas::lti midaas::ssid midaas::fcs_app
                                               midaas::plant midaas::hal_dds)
midaas_warnings(midaas_input_fuzz)
midaas_gtest(NAME test_fuzz_inputs LABEL fuzz TIMEOUT 120
  SOURCES input_fuzz_test.cpp loader_regression_test.cpp corpus_mutation.cpp
  DEPS midaas_input_fuzz)

# libFuzzer binaries: the whole build carries -fsanitize=fuzzer-no-link (coverage), only these
# link libFuzzer's main. Not part of `all`: build them by name.
option(MIDAAS_LIBFUZZER "Build the fuzz_* libFuzzer targets (clang, the fuzz preset)" OFF)
if(MIDAAS_LIBFUZZER)
  foreach(target can_frames ${input_targets})
    set(lib midaas_input_fuzz)
    if(target STREQUAL can_frames)
      set(lib midaas_can_fuzz)
    endif()
    add_executable(fuzz_${target} EXCLUDE_FROM_ALL libfuzzer_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE MIDAAS_FUZZ_TARGET=fuzz_${target})
    target_link_libraries(fuzz_${target} PRIVATE ${lib})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
