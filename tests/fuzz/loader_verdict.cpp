#include "tests/fuzz/loader_verdict.hpp"

namespace midaas::test {

std::string unclear_error(const Error& e, const std::string& where) {
  const std::string& m = e.message;
  if (m.rfind(where, 0) != 0 || m.size() < where.size() + 3)
    return "error does not name " + where + " and say what is wrong: '" + m + "'";
  return "";
}

}  // namespace midaas::test
