#include "platform/core/blas_threads.hpp"

#include <atomic>
#include <cstdlib>
#include <string>

// OpenBLAS's run-time setter; weak, so a process linked with another BLAS still links.
extern "C" void openblas_set_num_threads(int) __attribute__((weak));

namespace midaas::platform {
namespace {

std::atomic<bool> chosen{false};

}  // namespace

int default_blas_threads() {
  if (const char* env = std::getenv("MIDAAS_BLAS_THREADS")) {
    char* end = nullptr;
    const long n = std::strtol(env, &end, 10);
    if (end != env && *end == '\0' && n >= 1 && n <= 1024)
      return static_cast<int>(n);
  }
  return 1;
}

bool set_blas_threads(int n) {
  chosen = true;
  if (openblas_set_num_threads == nullptr || n < 1)
    return false;
  openblas_set_num_threads(n);
  return true;
}

void ensure_blas_threads() {
  if (!chosen.exchange(true) && openblas_set_num_threads != nullptr)
    openblas_set_num_threads(default_blas_threads());
}

}  // namespace midaas::platform
