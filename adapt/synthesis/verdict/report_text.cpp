#include "adapt/synthesis/verdict/report_text.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace midaas::synthesis {

std::string significant(double v, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

std::string hz_of(std::complex<double> pole) {
  return significant(std::abs(pole) / (2.0 * std::numbers::pi)) + " Hz";
}

}  // namespace midaas::synthesis
