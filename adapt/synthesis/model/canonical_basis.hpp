#pragma once
// Canonical state basis for the synthesis (README "State basis"). The design weighs initial
// states with X0 = I and normalises blends with ||L C||_2 = 1 in state coordinates, so it depends
// on the basis a model comes in. In the canonical basis the state coordinates are fixed by the
// input-output system itself: the rigid-body block (ordered Schur, |lambda| < rigid radius, which
// holds integrators and defective chains) and a real modal form of the non-rigid block, each
// mode (real pole or complex pair) scaled by a rule that is invariant to any state
// transformation T and to sensor units (a sign or a phase of a mode would be an orthogonal change,
// a rotation within a pair, that X0 = I and 2-norms do not see; they are fixed anyway). The
// design never weighs the rigid block's states (L C V = 0, the LQR runs on the non-rigid block),
// but the blend's sensor-row norms include its columns of C, so it gets coordinates in which the
// normalised sensors see it through orthonormal columns. A diagonal balancing (exact) comes first,
// and a repeated pole (identical actuators) gets the eigenspace basis with orthonormal input
// couplings. Left basis-dependent: the scale of a sensor that sees only rigid-body states.

#include <Eigen/Dense>
#include <vector>

#include "adapt/lti/state_space.hpp"
#include "adapt/synthesis/model/rigid_body.hpp"
#include "platform/core/result.hpp"

namespace midaas::synthesis {

// model: the model's own coordinates (the design depends on them). modal_inputs: each mode scaled
// to unit input coupling |y_j B| = 1. modal_balanced: |C_s x_j| = |y_j B|, with C_s the sensor
// rows normalised by each sensor's residue norm over the eigenspaces (unit-free and basis-free).
enum class StateBasis { model, modal_inputs, modal_balanced };

// The non-rigid modes' poles and their couplings to the sensors (C x_j, every output) and to the
// synthesis inputs (y_j B), y_j x_j = 1: the modal residues C x_j y_j B, the same in every state
// basis (what target selection ranks modes by).
struct ModalCouplings {
  Eigen::VectorXcd poles;
  Eigen::MatrixXcd Cx;  // outputs x modes
  Eigen::MatrixXcd yB;  // modes x synthesis inputs
};

struct CanonicalModel {
  lti::StateSpace sys;    // (T^-1 A T, T^-1 B, C T, D), names and Ts kept
  ModalCouplings modes;   // of the non-rigid block, as the basis was built from them
  RigidBodySplit split;   // V = [I; 0], W = [0; I] in these coordinates
  Eigen::MatrixXd T;      // x_model = T x_canonical
  Eigen::MatrixXd T_inv;  // x_canonical = T_inv x_model
};

// inputs: the columns of B whose coupling sets the scaling (the synthesis inputs); rank_tolerance
// decides which rigid-body directions the sensors see. rule must not be StateBasis::model.
Result<CanonicalModel> canonical_basis(const lti::StateSpace& sys,
                                       const std::vector<Eigen::Index>& inputs,
                                       double rigid_max_rad_s, double rank_tolerance,
                                       StateBasis rule);

}  // namespace midaas::synthesis
