#pragma once
// Numbers and poles as the verdict, the search and their messages print them.

#include <complex>
#include <string>

namespace midaas::synthesis {

// v with `digits` significant digits ("0.1014", "1.5e-05").
std::string significant(double v, int digits = 4);
// A pole's frequency |p| / 2 pi, four significant digits: "8.012 Hz".
std::string hz_of(std::complex<double> pole);

}  // namespace midaas::synthesis
