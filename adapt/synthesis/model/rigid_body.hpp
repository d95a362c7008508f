#pragma once
// Rigid-body / non-rigid split of the state space (ALGORITHM.md sections 1 and 4).
// V spans the invariant subspace of the poles with |lambda| < rigid_max_rad_s, W is its
// orthonormal complement. Computed from an ordered real Schur form (LAPACK dgees with a
// selection), which is exact even for the defective integrator chains a flight model has, where
// span(Re X_rb, Im X_rb) from eigenvectors would miss directions.

#include <Eigen/Dense>

#include "platform/core/result.hpp"

namespace midaas::synthesis {

struct RigidBodySplit {
  Eigen::MatrixXd V;                // n x r, orthonormal, A V = V T11
  Eigen::MatrixXd W;                // n x (n - r), orthonormal, W' A V = 0
  Eigen::VectorXcd rigid_poles;     // the r poles inside the rigid-body radius
  Eigen::VectorXcd nonrigid_poles;  // the others
  Eigen::MatrixXd schur;            // [V W]' A [V W], quasi upper triangular, rigid block first
};

Result<RigidBodySplit> split_rigid_body(const Eigen::MatrixXd& A, double rigid_max_rad_s);

}  // namespace midaas::synthesis
