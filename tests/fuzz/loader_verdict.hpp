#pragma once
// The two verdicts every loader target shares: an error must be clear, and nothing may be thrown
// out of a loader.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "platform/core/result.hpp"

namespace midaas::test {

// "" when the error starts with `where` (the file or source) and says something after it.
std::string unclear_error(const Error& e, const std::string& where);

// Runs `check` (returns "" or what broke); anything it lets escape is itself a broken property.
template <class Check>
std::string without_throwing(Check&& check) {
  try {
    return check();
  } catch (const std::exception& e) {
    return std::string("threw ") + e.what();
  } catch (...) {
    return "threw a non-standard exception";
  }
}

// A text loader's verdict on one input: `parse(text, where)` must not throw, and its result must
// keep `check` (returns "" or what broke) or be an error naming `where`.
template <class Parse, class Check>
std::string judge_text(const std::uint8_t* data, std::size_t size, const std::string& where,
                       Parse&& parse, Check&& check) {
  return without_throwing([&] {
    auto r = parse(std::string(reinterpret_cast<const char*>(data), size), where);
    return r ? check(*r) : unclear_error(r.error(), where);
  });
}

}  // namespace midaas::test
