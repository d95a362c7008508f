#include "adapt/envelope/surface_activity.hpp"

#include <algorithm>
#include <cmath>

#include "adapt/envelope/validation.hpp"
#include "adapt/lti/lyapunov.hpp"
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
  const Eigen::Index n = sys.states(), m = sys.inputs(), p = sys.outputs();
  const lti::ShapingFilter& f = activity.disturbance_filter;
  const Eigen::Index nf = f.A.rows(), r = f.B.cols();
  // The plant with the filter in front of its disturbances, inputs [u, xi, n]: y + n is what the
  // feedback reads. Only its non-rigid quotient x = Wa b is kept.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + nf, n + nf);
  Eigen::MatrixXd Bu = Eigen::MatrixXd::Zero(n + nf, m);
  Eigen::MatrixXd Bw = Eigen::MatrixXd::Zero(n + nf, r + p);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(p, n + nf);
  SurfaceActivity out;
  ActivityQuotient& q = out.q_;
  q.Z = Eigen::MatrixXd::Zero(p, r + p);
  A.topLeftCorner(n, n) = sys.A;
  Bu.topRows(n) = sys.B;
  C.leftCols(n) = sys.C;
  q.Z.rightCols(p).setIdentity();
  if (nf > 0 || r > 0) {
    A.topRightCorner(n, nf) = disturbances.Bw * f.C;
    A.bottomRightCorner(nf, nf) = f.A;
    Bw.topLeftCorner(n, r) = disturbances.Bw * f.D;
    Bw.bottomLeftCorner(nf, r) = f.B;
    C.rightCols(nf) = disturbances.Dw * f.C;
    q.Z.leftCols(r) = disturbances.Dw * f.D;
  }
  const Eigen::MatrixXd& W = split->W;
  Eigen::MatrixXd Wa = Eigen::MatrixXd::Zero(n + nf, W.cols() + nf);
  Wa.topLeftCorner(n, W.cols()) = W;
  Wa.bottomRightCorner(nf, nf).setIdentity();
  q.A = Wa.transpose() * A * Wa;
  q.Bu = Wa.transpose() * Bu;
  q.Bw = Wa.transpose() * Bw;
  q.C = C * Wa;
  q.D = sys.D;
  q.filter_states = nf;
  q.intensity.resize(r + p);
  q.intensity << Eigen::VectorXd::Ones(r), activity.noise_intensity(p);
  for (Eigen::Index k = 0; k < m; ++k) {
    if (activity.actuator_states(k, 0) < 0)
      continue;
    out.surfaces_.push_back(input_label(sys, k));
    const auto s = static_cast<Eigen::Index>(out.surfaces_.size()) - 1;
    out.limits_.conservativeResize(s + 1, 2);
    out.limits_.row(s) = activity.actuator_limits.row(k);
    q.actuator_rows.conservativeResize(2 * s + 2, Wa.cols());
    // The state's row in the non-rigid coordinates x = Wa b.
    q.actuator_rows.row(2 * s) = Wa.row(activity.actuator_states(k, 0));
    q.actuator_rows.row(2 * s + 1) = Wa.row(activity.actuator_states(k, 1));
  }
  return out;
}

Result<Eigen::MatrixXd> ActivityQuotient::feedback(const Eigen::MatrixXd& G) const {
  if (G.rows() != Bu.cols() || G.cols() != C.rows()) {
    return make_error("surface activity",
                      "gain must be " + std::to_string(Bu.cols()) + "x" + std::to_string(C.rows()));
  }
  const Eigen::Index m = G.rows();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(m, m) + G * D);
  if (!lu.isInvertible())
    return make_error("surface activity", "I + G D is singular (algebraic loop)");
  return Eigen::MatrixXd(lu.solve(G));
}

Result<std::vector<synthesis::SurfaceActivityFigure>> SurfaceActivity::evaluate(
    const Eigen::MatrixXd& G) const {
  auto M = q_.feedback(G);
  if (!M)
    return M.error();
  const Eigen::MatrixXd BuM = q_.Bu * *M;
  const Eigen::MatrixXd A = q_.A - BuM * q_.C;
  const Eigen::MatrixXd B = q_.Bw - BuM * q_.Z;
  auto covariance =
      lti::solve_stable_continuous_lyapunov(A, B * q_.intensity.asDiagonal() * B.transpose());
  if (!covariance)
    return make_error("surface activity", covariance.error().message);
  if (!*covariance) {
    return make_error("surface activity",
                      "the non-rigid closed loop is not stable: the RMS is unbounded");
  }
  const Eigen::MatrixXd& P = **covariance;
  return figures((q_.actuator_rows * P).cwiseProduct(q_.actuator_rows).rowwise().sum());
}

Result<std::vector<synthesis::SurfaceActivityFigure>> SurfaceActivity::figures(
    const Eigen::VectorXd& variances) const {
  std::vector<synthesis::SurfaceActivityFigure> out;
  for (size_t s = 0; s < surfaces_.size(); ++s) {
    const auto k = static_cast<Eigen::Index>(s);
    synthesis::SurfaceActivityFigure a;
    a.surface = surfaces_[s];
    a.position_rms = std::sqrt(std::max(0.0, variances(2 * k)));
    a.rate_rms = std::sqrt(std::max(0.0, variances(2 * k + 1)));
    if (!std::isfinite(a.position_rms) || !std::isfinite(a.rate_rms))
      return make_error("surface activity", "the covariance of " + a.surface + " is not finite");
    a.position_authority = limits_(k, 0);
    a.rate_authority = limits_(k, 1);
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
