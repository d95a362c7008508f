#include "adapt/synthesis/model/rigid_body.hpp"

#include <lapacke.h>

namespace midaas::synthesis {
namespace {

// dgees takes a plain function pointer; the radius travels through a thread-local.
thread_local double g_rigid_radius = 0.0;

lapack_logical select_rigid(const double* re, const double* im) {
  return (*re) * (*re) + (*im) * (*im) < g_rigid_radius * g_rigid_radius ? 1 : 0;
}

}  // namespace

Result<RigidBodySplit> split_rigid_body(const Eigen::MatrixXd& A, double rigid_max_rad_s) {
  const Eigen::Index n = A.rows();
  if (n != A.cols() || n == 0)
    return make_error("rigid-body split", "A must be square, n > 0");
  if (!A.allFinite())
    return make_error("rigid-body split", "A has non-finite entries");
  if (!(rigid_max_rad_s >= 0.0))
    return make_error("rigid-body split", "negative radius");
  Eigen::MatrixXd t = A;
  Eigen::MatrixXd q(n, n);
  Eigen::VectorXd wr(n), wi(n);
  lapack_int sdim = 0;
  g_rigid_radius = rigid_max_rad_s;
  const lapack_int nn = static_cast<lapack_int>(n);
  const lapack_int info = LAPACKE_dgees(LAPACK_COL_MAJOR, 'V', 'S', &select_rigid, nn, t.data(), nn,
                                        &sdim, wr.data(), wi.data(), q.data(), nn);
  if (info != 0) {
    return make_error("rigid-body split",
                      info == nn + 2 ? std::string("ordering changed a rigid/non-rigid selection "
                                                   "(a pole sits on the rigid-body radius)")
                                     : "LAPACK dgees failed (info " + std::to_string(info) + ")");
  }
  RigidBodySplit out;
  const Eigen::Index r = sdim;
  out.V = q.leftCols(r);
  out.W = q.rightCols(n - r);
  out.schur = std::move(t);
  out.rigid_poles.resize(r);
  out.nonrigid_poles.resize(n - r);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::complex<double> lam{wr(i), wi(i)};
    if (i < r) {
      out.rigid_poles(i) = lam;
    } else {
      out.nonrigid_poles(i - r) = lam;
    }
  }
  return out;
}

}  // namespace midaas::synthesis
