# bench_adaptation: one whole adaptation cycle on a 20 s window of the reference aircraft (81
# sensors) with a two-model nominal library, one core. Google Benchmark; not a ctest test.
if(MIDAAS_BUILD_BENCHMARKS AND TARGET midaas::plant)
  add_executable(bench_adaptation adaptation_bench.cpp)
  target_link_libraries(bench_adaptation PRIVATE midaas::adaptation midaas::plant midaas::lti
                                                 midaas::test_support midaas::platform benchmark::benchmark)
  midaas_warnings(bench_adaptation)
  set_target_properties(bench_adaptation PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                    ${CMAKE_BINARY_DIR}/bin)
endif()
