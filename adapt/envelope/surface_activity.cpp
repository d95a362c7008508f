#include "adapt/envelope/surface_activity.hpp"

#include <algorithm>
#include <cmath>

#include "adapt/envelope/validation.hpp"
#include "adapt/lti/lyapunov.hpp"
#include "adapt/synthesis/model/closed_loop.hpp"
#include "adapt/synthesis/model/rigid_body.hpp"

namespace midaas::envelope {

Result<SurfaceActivity> SurfaceActivity::create(const lti::StateSpace& sys,
                                                const lti::Disturbances& disturbances,
                                                const lti::ActivityModel& activity,
                                                double rigid_max_rad_s) {
  if (!activity.has_actuators())
    return make_error("surface activity", "the model declares no actuator states");
  if (auto s = lti::validate(activity, sys, disturbances.count(), "surface activity"); !s)
    return s.error();
  auto split = synthesis::split_rigid_body(sys.A, rigid_max_rad_s);
  if (!split)
    return make_error("surface activity", split.error().message);
  SurfaceActivity out;
  out.sys_ = sys;
  out.w_ = disturbances;
  out.activity_ = activity;
  out.W_ = split->W;
  out.noise_ = activity.noise_intensity(sys.outputs());
  return out;
}

Result<std::vector<synthesis::SurfaceActivityFigure>> SurfaceActivity::evaluate(
    const Eigen::MatrixXd& G) const {
  const lti::StateSpace& s = sys_;
  const Eigen::Index n = s.states(), m = s.inputs(), p = s.outputs();
  const lti::ShapingFilter& f = activity_.disturbance_filter;
  const Eigen::Index nf = f.A.rows(), r = f.B.cols();
  // The plant with the filter in front of its disturbances, inputs [u, xi, n]: y + n is what the
  // feedback reads.
  lti::StateSpace aug;
  aug.A = Eigen::MatrixXd::Zero(n + nf, n + nf);
  aug.B = Eigen::MatrixXd::Zero(n + nf, m + r + p);
  aug.C = Eigen::MatrixXd::Zero(p, n + nf);
  aug.D = Eigen::MatrixXd::Zero(p, m + r + p);
  aug.A.topLeftCorner(n, n) = s.A;
  aug.B.topLeftCorner(n, m) = s.B;
  aug.C.leftCols(n) = s.C;
  aug.D.leftCols(m) = s.D;
  aug.D.rightCols(p).setIdentity();
  if (nf > 0 || r > 0) {
    aug.A.topRightCorner(n, nf) = w_.Bw * f.C;
    aug.A.bottomRightCorner(nf, nf) = f.A;
    aug.B.block(0, m, n, r) = w_.Bw * f.D;
    aug.B.block(n, m, nf, r) = f.B;
    aug.C.rightCols(nf) = w_.Dw * f.C;
    aug.D.block(0, m, p, r) = w_.Dw * f.D;
  }
  Eigen::MatrixXd G_aug = Eigen::MatrixXd::Zero(m + r + p, p);
  G_aug.topRows(m) = G;
  auto cl = synthesis::close_loop(aug, G_aug);
  if (!cl)
    return make_error("surface activity", cl.error().message);
  Eigen::MatrixXd Wa = Eigen::MatrixXd::Zero(n + nf, W_.cols() + nf);
  Wa.topLeftCorner(n, W_.cols()) = W_;
  Wa.bottomRightCorner(nf, nf).setIdentity();
  const Eigen::MatrixXd Ar = Wa.transpose() * cl->A * Wa;
  const Eigen::MatrixXd Br = Wa.transpose() * cl->B.rightCols(r + p);
  Eigen::VectorXd intensity(r + p);
  intensity << Eigen::VectorXd::Ones(r), noise_;
  auto covariance =
      lti::solve_stable_continuous_lyapunov(Ar, Br * intensity.asDiagonal() * Br.transpose());
  if (!covariance)
    return make_error("surface activity", covariance.error().message);
  if (!*covariance) {
    return make_error("surface activity",
                      "the non-rigid closed loop is not stable: the RMS is unbounded");
  }
  const std::optional<Eigen::MatrixXd>& P = *covariance;
  std::vector<synthesis::SurfaceActivityFigure> out;
  for (Eigen::Index k = 0; k < m; ++k) {
    if (activity_.actuator_states(k, 0) < 0)
      continue;
    synthesis::SurfaceActivityFigure a;
    a.surface = input_label(s, k);
    // The state's row in the non-rigid coordinates x = W b.
    const Eigen::RowVectorXd pos = Wa.row(activity_.actuator_states(k, 0));
    const Eigen::RowVectorXd rate = Wa.row(activity_.actuator_states(k, 1));
    a.position_rms = std::sqrt(std::max(0.0, (pos * (*P) * pos.transpose()).value()));
    a.rate_rms = std::sqrt(std::max(0.0, (rate * (*P) * rate.transpose()).value()));
    if (!std::isfinite(a.position_rms) || !std::isfinite(a.rate_rms))
      return make_error("surface activity", "the covariance of " + a.surface + " is not finite");
    a.position_authority = activity_.actuator_limits(k, 0);
    a.rate_authority = activity_.actuator_limits(k, 1);
    out.push_back(std::move(a));
  }
  return out;
}

ActivityMargin activity_share(const std::vector<synthesis::SurfaceActivityFigure>& figures,
                              double sigmas) {
  ActivityMargin out;
  for (const auto& a : figures) {
    const double pos = sigmas * a.position_rms / a.position_authority;
    const double rate = sigmas * a.rate_rms / a.rate_authority;
    if (pos > out.worst_share) {
      out.worst_share = pos;
      out.binding = a.surface + " deflection";
    }
    if (rate > out.worst_share) {
      out.worst_share = rate;
      out.binding = a.surface + " rate";
    }
  }
  return out;
}

}  // namespace midaas::envelope
