#pragma once
// A benchmark's main, as the flight computer runs its adaptation work: the memory lock keeps the
// heap resident there, so freed blocks are reused, not returned and faulted in again.

#include <benchmark/benchmark.h>

#include "platform/rt/resident_heap.hpp"

namespace midaas::test {

inline int run_benchmarks_with_resident_heap(int argc, char** argv) {
  platform::keep_heap_resident();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace midaas::test
