#pragma once
// One target mode: the K <-> L iteration (ALGORITHM.md section 5) and the automatic choice of
// rho (least control effort reaching the damping goal within the gain bound).

#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adapt/lti/state_space.hpp"
#include "adapt/synthesis/blend/output_blend.hpp"
#include "adapt/synthesis/design/synthesis_options.hpp"
#include "adapt/synthesis/lqr/output_feedback_lqr.hpp"
#include "adapt/synthesis/model/rigid_body.hpp"
#include "adapt/synthesis/verdict/verdict.hpp"
#include "platform/core/result.hpp"

namespace midaas::synthesis {

struct ModeDesign {
  std::complex<double> pole_open;    // on the system the mode was designed on
  std::complex<double> pole_closed;  // after closing this mode's loop
  Eigen::VectorXd K;                 // over `inputs` of design_mode
  Eigen::RowVectorXd L;              // 1 x p, ||L C||_2 = 1
  double rho = 0.0;
  bool rho_automatic = false;
  BlendRule blend = BlendRule::fit;  // the blend used (fit or modal_filter)
  int kl_iterations = 0;
  int kl_extrapolations = 0;  // of those passes, the ones that jumped to the extrapolated limit
  int lqr_iterations = 0;     // summed over every LQR solve of this mode
  int lqr_solves = 0;
  bool sign_cycle = false;  // K and L flipped sign every pass (K L fixed): poorly isolated
  // False (rho automatic, goal out of reach): the K/L iteration stalled at this rho and K, L are
  // the most damping LQR design of its blend family there (`shortfall` says so).
  bool kl_converged = true;
  LyapunovPath lyapunov_path = LyapunovPath::eigenbasis;
  double eigenvector_condition = 0.0;
  std::vector<std::complex<double>> tracked_closed;  // `track` poles after closing this loop
  // With rho automatic: whether the damping goal was reached; if not, the design is the most
  // damping one within the gain bound and `shortfall` says what stopped the search.
  bool goal_met = true;
  std::string shortfall;
};

// What every design of one target on one loop shares, whatever rho or blend rule: the reduced
// plant's LQR with its eigenbasis, the target's index, the blend constraints. Built once, it
// serves each rho the search for the best safe damping probes (the same computation each time,
// so the designs are bit for bit those of design_mode below). The options it was created with
// must agree with the design's on lqr, rank_tolerance and the blend fit's noise and tolerance.
struct ModeSetup;
class PreparedMode {
 public:
  static Result<PreparedMode> create(const lti::StateSpace& sys,
                                     const std::vector<Eigen::Index>& inputs,
                                     const RigidBodySplit& split, std::complex<double> target,
                                     const SynthesisOptions& options);

 private:
  friend Result<ModeDesign> design_mode(const PreparedMode&, const lti::StateSpace&,
                                        const RigidBodySplit&,
                                        const std::vector<std::complex<double>>&,
                                        const SynthesisOptions&, std::optional<ModeDesign>*);
  std::shared_ptr<const ModeSetup> setup_;
};

// sys: the current (nested) closed loop with ALL model inputs; inputs: the columns of B the
// design may use (K is over these, in this order). The blend enforces L D = 0 over every column
// of D (declared disturbances are columns too, see synthesize). target: estimate of the target pole
// (Im > 0). track: other poles to follow.
Result<ModeDesign> design_mode(const lti::StateSpace& sys, const std::vector<Eigen::Index>& inputs,
                               const RigidBodySplit& split, std::complex<double> target,
                               const std::vector<std::complex<double>>& track,
                               const SynthesisOptions& options);
// The same on a set-up made by PreparedMode::create for that sys, inputs, split and target.
// other_family (if given): with blend_rule automatic, the design of the blend family it did not
// choose when it designed that one too (a search that finds the chosen one unsafe tries it next).
Result<ModeDesign> design_mode(const PreparedMode& prepared, const lti::StateSpace& sys,
                               const RigidBodySplit& split,
                               const std::vector<std::complex<double>>& track,
                               const SynthesisOptions& options,
                               std::optional<ModeDesign>* other_family = nullptr);

}  // namespace midaas::synthesis
