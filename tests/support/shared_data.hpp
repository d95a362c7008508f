#pragma once
// Locates the external reference data (../shared). CI always has it; a user's clone may not, so
// tests that need it call MIDAAS_REQUIRE_SHARED_DATA() and skip with a clear message (fail in CI).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace midaas::test {

// MIDAAS_SHARED overrides the path configured at build time.
inline std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("MIDAAS_SHARED"))
    return env;
  return MIDAAS_SHARED_DIR;
}

inline std::filesystem::path shared_file(const std::string& relative) {
  return shared_dir() / relative;
}

inline std::filesystem::path binary_dir() {
  return MIDAAS_BINARY_DIR;
}
inline std::filesystem::path source_dir() {
  return MIDAAS_SOURCE_DIR;
}

// MIDAAS_SHARED_REQUIRED=1 (set by .ci/run, where ../shared is always there) turns the skip into
// a failure, so a CI checkout that lost the data cannot pass these tests unchecked.
inline bool shared_data_required() {
  const char* env = std::getenv("MIDAAS_SHARED_REQUIRED");
  return env && *env && std::string(env) != "0";
}

}  // namespace midaas::test

#define MIDAAS_REQUIRE_SHARED_DATA(relative)                                               \
  do {                                                                                     \
    if (!std::filesystem::exists(::midaas::test::shared_file(relative))) {                 \
      if (::midaas::test::shared_data_required())                                          \
        FAIL() << "reference data " << ::midaas::test::shared_file(relative).string()      \
               << " not found, and MIDAAS_SHARED_REQUIRED is set";                         \
      GTEST_SKIP() << "reference data " << ::midaas::test::shared_file(relative).string()  \
                   << " not found (../shared is absent in this clone; set MIDAAS_SHARED)"; \
    }                                                                                      \
  } while (0)
