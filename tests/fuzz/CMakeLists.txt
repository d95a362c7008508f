# Fuzzing of everything a user or a bus hands the product (README.md lists the targets).
# - test_hal_fuzz_can, test_fuzz_inputs (ctest label fuzz, gcc): deterministic, every build.
# - fuzz_<target> (the fuzz preset only: clang++ with libFuzzer, ASan and UBSan), see README.md.
add_library(midaas_can_fuzz STATIC can_frame_fuzz.cpp)
target_link_libraries(midaas_can_fuzz PUBLIC midaas::hal_loopback)
midaas_warnings(midaas_can_fuzz)
midaas_gtest(NAME test_hal_fuzz_can LABEL fuzz TIMEOUT 60 SOURCES can_frame_fuzz_test.cpp
  DEPS midaas_can_fuzz)

add_library(midaas_fuzz_support STATIC scratch_file.cpp loader_verdict.cpp)
target_include_directories(midaas_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(midaas_fuzz_support PUBLIC midaas::platform)
midaas_warnings(midaas_fuzz_support)

# One library per input source file, linking only what that loader needs, so that a libFuzzer
# binary builds no more of the product than it fuzzes.
set(fuzz_libraries)
function(midaas_fuzz_input name)
  add_library(midaas_fuzz_${name} STATIC ${name}_fuzz.cpp)
  target_link_libraries(midaas_fuzz_${name} PUBLIC midaas_fuzz_support ${ARGN})
  midaas_warnings(midaas_fuzz_${name})
  set(fuzz_libraries ${fuzz_libraries} midaas_fuzz_${name} PARENT_SCOPE)
endfunction()
midaas_fuzz_input(model_file midaas::lti)
midaas_fuzz_input(run_record midaas::ssid)
midaas_fuzz_input(identify_options midaas::ssid)
midaas_fuzz_input(gain_file midaas::fcs_app)
midaas_fuzz_input(fcs_config midaas::fcs)
midaas_fuzz_input(scenario midaas::plant)
midaas_fuzz_input(aircraft_config midaas::plant)
midaas_fuzz_input(dds_sample midaas::hal_dds)

midaas_gtest(NAME test_fuzz_inputs LABEL fuzz TIMEOUT 120
  SOURCES input_fuzz_test.cpp loader_regression_test.cpp corpus_mutation.cpp
  DEPS ${fuzz_libraries})

# libFuzzer binaries, fuzz_<target> on its library: the whole build carries
# -fsanitize=fuzzer-no-link (coverage), only these link libFuzzer's main. Not part of `all`.
option(MIDAAS_LIBFUZZER "Build the fuzz_* libFuzzer targets (clang, the fuzz preset)" OFF)
if(MIDAAS_LIBFUZZER)
  foreach(pair can_frames:can_fuzz model_mat:fuzz_model_file model_json:fuzz_model_file
               run_csv:fuzz_run_record run_mat:fuzz_run_record
               identify_options:fuzz_identify_options gain_file:fuzz_gain_file
               fcs_config:fuzz_fcs_config scenario:fuzz_scenario
               aircraft_config:fuzz_aircraft_config dds_sample:fuzz_dds_sample)
    string(REPLACE ":" ";" pair ${pair})
    list(GET pair 0 target)
    list(GET pair 1 library)
    add_executable(fuzz_${target} EXCLUDE_FROM_ALL libfuzzer_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE MIDAAS_FUZZ_TARGET=fuzz_${target})
    target_link_libraries(fuzz_${target} PRIVATE midaas_${library})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
