# bench_synthesis: MIDAAS synthesis time for one and three modes on the reference aircraft
# (106 states, 3 surface inputs, 81 outputs). Google Benchmark; not a ctest test.
if(MIDAAS_BUILD_BENCHMARKS AND TARGET midaas::plant)
  add_executable(bench_synthesis synthesis_bench.cpp)
  target_link_libraries(bench_synthesis PRIVATE midaas::synthesis midaas::envelope midaas::plant
                                                midaas::platform benchmark::benchmark)
  target_include_directories(bench_synthesis PRIVATE ${PROJECT_SOURCE_DIR})
  midaas_warnings(bench_synthesis)
  set_target_properties(bench_synthesis PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                   ${CMAKE_BINARY_DIR}/bin)
endif()
