#pragma once
// Closing u = -G y + v around x' = A x + B u, y = C x + D u (ALGORITHM.md section 6):
// E = (I + G D)^-1, A_cl = A - B E G C, B_cl = B E, C_cl = C - D E G C, D_cl = D E.
// The output stays y, so closing G1 and then G2 equals closing G1 + G2 (checked in tests).

#include <Eigen/Dense>

#include "adapt/lti/state_space.hpp"
#include "platform/core/result.hpp"

namespace midaas::synthesis {

Result<lti::StateSpace> close_loop(const lti::StateSpace& sys, const Eigen::MatrixXd& G);

// Shape check shared by every entry point: A n x n, B n x m, C p x n, D p x m, finite, names
// sized m / p when present. `where` names the model (file) in the message.
Status check_model_shapes(const lti::StateSpace& sys, const std::string& where);

}  // namespace midaas::synthesis
