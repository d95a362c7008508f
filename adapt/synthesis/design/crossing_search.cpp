#include "adapt/synthesis/design/crossing_search.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace midaas::synthesis {
namespace {

// Probes at most: a decade narrows to 1.02 in well under 20; more means the function misbehaves.
constexpr int kMaxProbes = 64;

struct Point {
  double x, f;  // log rho, value
};

// Root of the inverse quadratic x(f) through three points with distinct values; NaN otherwise.
double inverse_quadratic(Point a, Point b, Point c) {
  if (a.f == b.f || a.f == c.f || b.f == c.f)
    return std::numeric_limits<double>::quiet_NaN();
  return a.x * b.f * c.f / ((a.f - b.f) * (a.f - c.f)) +
         b.x * a.f * c.f / ((b.f - a.f) * (b.f - c.f)) +
         c.x * a.f * b.f / ((c.f - a.f) * (c.f - b.f));
}

}  // namespace

Result<CrossingBracket> narrow_crossing(CrossingBracket b, std::optional<CrossingSample> prior,
                                        double ratio,
                                        const std::function<Result<double>(double rho)>& value) {
  if (!(ratio > 1.0))  // the bracket can never close to a ratio <= 1
    return make_error("narrow_crossing",
                      "ratio tolerance must be > 1, got " + std::to_string(ratio));
  const double tol = std::log(ratio);
  const double inf = std::numeric_limits<double>::infinity();
  double width_1 = inf, width_2 = inf;  // bracket widths before the last and the one before
  bool last_moved_lo = false;
  for (int probes = 0; b.hi.rho / b.lo.rho > ratio; ++probes) {
    if (probes == kMaxProbes) {
      return make_error("narrow_crossing", "bracket [" + std::to_string(b.lo.rho) + ", " +
                                               std::to_string(b.hi.rho) + "] not narrowed to " +
                                               std::to_string(ratio) + " in " +
                                               std::to_string(kMaxProbes) + " probes");
    }
    const Point lo{std::log(b.lo.rho), b.lo.value}, hi{std::log(b.hi.rho), b.hi.value};
    const double w = hi.x - lo.x;
    // Estimate of the crossing: inverse quadratic with the prior sample when it lands inside,
    // else the secant through the bracket.
    double estimate = lo.x + lo.f * w / (lo.f - hi.f);
    if (prior) {
      const double iq = inverse_quadratic(lo, hi, {std::log(prior->rho), prior->value});
      if (iq > lo.x && iq < hi.x)
        estimate = iq;
    }
    // Probes aim to close the bracket: near an end, one probe 0.95 tol from it; else one 0.45 tol
    // beside the estimate, on the side that moves the end the last probe did not (so both ends
    // close in on the crossing and an accurate estimate needs two probes).
    double x;
    if (w > 0.5 * width_2)
      x = lo.x + 0.5 * w;  // two probes did not halve the bracket: bisect
    else if (hi.x - estimate < 0.9 * tol)
      x = hi.x - 0.95 * tol;
    else if (estimate - lo.x < 0.9 * tol)
      x = lo.x + 0.95 * tol;
    else
      x = estimate + (last_moved_lo ? 0.45 : -0.45) * tol;
    width_2 = width_1;
    width_1 = w;
    const CrossingSample s{std::exp(x), 0.0};
    auto v = value(s.rho);
    if (!v.ok())
      return v.error();
    last_moved_lo = v.value() >= 0.0;
    if (last_moved_lo) {
      prior = b.lo;
      b.lo = {s.rho, v.value()};
    } else {
      prior = b.hi;
      b.hi = {s.rho, v.value()};
    }
  }
  return b;
}

}  // namespace midaas::synthesis
