#pragma once
// Narrowing a bracketed downward crossing of a function of rho on log rho: safeguarded
// interpolation (inverse quadratic, else secant) whose probes are placed to close the bracket
// within the ratio tolerance, with a bisection whenever two probes have not halved it.

#include <functional>
#include <optional>

#include "platform/core/result.hpp"

namespace midaas::synthesis {

struct CrossingSample {
  double rho = 0.0;
  double value = 0.0;  // >= 0: reaches the goal
};

struct CrossingBracket {
  CrossingSample lo;  // value >= 0
  CrossingSample hi;  // value < 0, hi.rho > lo.rho
};

// From lo (value >= 0) and hi (value < 0, hi.rho > lo.rho) to a bracket with the same property
// and hi.rho / lo.rho <= ratio. prior: an earlier sample outside the bracket (improves the first
// interpolation). value(rho): the function (its errors end the search). Errors too when ratio is
// not > 1 (unreachable) or the bracket is not narrowed within 64 probes.
Result<CrossingBracket> narrow_crossing(CrossingBracket bracket,
                                        std::optional<CrossingSample> prior, double ratio,
                                        const std::function<Result<double>(double rho)>& value);

}  // namespace midaas::synthesis
