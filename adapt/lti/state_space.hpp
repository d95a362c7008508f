#pragma once
// StateSpace: x' = A x + B u, y = C x + D u (continuous, Ts == 0) or
// x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k] (discrete, sample time Ts > 0).

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "platform/core/result.hpp"

namespace midaas::lti {

// Beyond this a model's or a record's entry overflows in products inside the eigenvalue,
// Lyapunov and subspace solvers (a model scaled by 1e300 gave every pole as 0 with no error); no
// physical model or record in SI units comes near it. Refused by the validators.
inline constexpr double kLargestEntry = 1e100;

struct StateSpace {
  Eigen::MatrixXd A;                      // n x n
  Eigen::MatrixXd B;                      // n x m
  Eigen::MatrixXd C;                      // p x n
  Eigen::MatrixXd D;                      // p x m
  double Ts = 0.0;                        // sample time in seconds; 0 means continuous time
  std::vector<std::string> input_names;   // m entries, or empty
  std::vector<std::string> output_names;  // p entries, or empty
  std::vector<std::string> state_names;   // n entries, or empty

  Eigen::Index states() const { return A.rows(); }
  Eigen::Index inputs() const { return B.cols(); }
  Eigen::Index outputs() const { return C.rows(); }
  bool is_discrete() const { return Ts > 0.0; }
};

// Unmeasured disturbance inputs w a model may declare beside its commanded inputs (plant_sim's
// export: the three gust velocities): x' = A x + B u + Bw w, y = C x + D u + Dw w. The synthesis
// keeps Dw out of every output blend, as it keeps D out (a blend that passes gust feed-through
// commands the surfaces in proportion to the turbulence).
struct Disturbances {
  Eigen::MatrixXd Bw;              // n x q
  Eigen::MatrixXd Dw;              // p x q
  std::vector<std::string> names;  // q entries, or empty

  Eigen::Index count() const { return Dw.cols(); }
  // Nothing declared: a Bw without Dw columns (or names alone) is not empty, and fails validate.
  bool empty() const { return Bw.cols() == 0 && Dw.cols() == 0 && names.empty(); }
};

// Output directions of rigid-body motion a model may declare (p x k, `rigid_outputs` in model
// files): every rigid motion of the airframe gives outputs in their span. They follow from the
// sensor positions alone (plant_sim's export writes them), not from the dynamics, so an
// identified model can take them from the nominal one, and the synthesis can keep them out of
// every output blend (synthesize).

// Checks what every consumer assumes: A square, B n x m, C p x n, D p x m, every entry finite,
// Ts finite and >= 0, each name list empty or of the matching length. `where` prefixes the
// error (a file name, "c2d", ...); the message names the offending matrix or field.
Status validate(const StateSpace& sys, const std::string& where);
// Bw n x q and Dw p x q for the model's n and p, entries finite, names empty or q long.
Status validate(const Disturbances& w, const StateSpace& sys, const std::string& where);
// Rigid-body output directions: p rows for the model's p outputs, entries finite, at least one
// non-zero direction.
Status validate_rigid_outputs(const Eigen::MatrixXd& r, const StateSpace& sys,
                              const std::string& where);
// An orthonormal basis of their span (rank-revealing QR): what the synthesis keeps out and the
// validation measures, whatever the directions' scales.
Eigen::MatrixXd rigid_output_basis(const Eigen::MatrixXd& r);
// The disturbances appended as inputs m .. m+q-1, for operations that treat every input alike
// (d2c, the synthesis blend constraints); and back: inputs from `inputs` on become w's Bw, Dw.
// Unnamed disturbances are named "disturbance k" when the model's inputs have names; the split
// returns those names to w. The split is an error when `inputs` exceeds the model's inputs.
StateSpace with_disturbance_inputs(const StateSpace& sys, const Disturbances& w);
Status split_disturbance_inputs(StateSpace& sys, Eigen::Index inputs, Disturbances& w);
std::string disturbance_name(const Disturbances& w, Eigen::Index k);

}  // namespace midaas::lti
