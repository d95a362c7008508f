// Known systems: exact recovery from noise-free data, the structured least squares against a
// dense one, determinism, unstable and non-physical poles.
#include <gtest/gtest.h>

#include <algorithm>

#include "adapt/ssid/fit_report.hpp"
#include "adapt/ssid/identify.hpp"
#include "adapt/ssid/output_equation.hpp"
#include "tests/ssid/ssid_test_systems.hpp"

namespace midaas::ssid {
namespace {

using test_systems::Record;
using test_systems::simulate;
using test_systems::system_with_poles;
using cd = std::complex<double>;

std::vector<cd> poles_of(const Eigen::MatrixXd& a) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(a);
  std::vector<cd> v(es.eigenvalues().data(), es.eigenvalues().data() + a.rows());
  std::sort(v.begin(), v.end(), [](cd x, cd y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return v;
}

double markov_error(const lti::StateSpace& a, const lti::StateSpace& b, int count) {
  double err = (a.D - b.D).norm();
  Eigen::MatrixXd pa = Eigen::MatrixXd::Identity(a.states(), a.states());
  Eigen::MatrixXd pb = Eigen::MatrixXd::Identity(b.states(), b.states());
  for (int k = 0; k < count; ++k) {
    err = std::max(err, (a.C * pa * a.B - b.C * pb * b.B).norm());
    pa = pa * a.A;
    pb = pb * b.A;
  }
  return err;
}

const std::vector<cd> kPoles = {cd(0.95, 0.2), cd(0.7, -0.0), cd(0.5, 0.6), cd(0.2, 0.0)};

TEST(Identify, NoiseFreeRecordIsRecoveredExactly) {
  const auto truth = system_with_poles(kPoles, 2, 3, 1);
  Eigen::VectorXd x0(6);
  x0 << 1, -2, 0.5, 3, -1, 2;
  const Record r = simulate(truth, 1500, 0.0, 2, x0);
  IdentifyOptions o;
  o.order = 6;
  o.block_rows = 5;
  auto id = identify(io_of(r.u, r.y), 1.0, o);
  ASSERT_TRUE(id.ok()) << id.error().message;
  const auto pt = poles_of(truth.A), pi = poles_of(id->model.A);
  for (std::size_t i = 0; i < pt.size(); ++i)
    EXPECT_LT(std::abs(pt[i] - pi[i]), 1e-6) << i;
  EXPECT_LT(markov_error(truth, id->model, 30), 1e-6);
  auto fit = output_fit(id->model, io_of(r.u, r.y), id->x0);
  ASSERT_TRUE(fit.ok());
  EXPECT_GT(fit->min_vaf, 99.9999);
  // The model's A is the real modal form: block diagonal.
  EXPECT_NEAR(id->model.A(0, 2), 0.0, 0.0);
  EXPECT_NEAR(id->model.A(5, 0), 0.0, 0.0);
}

TEST(Identify, IsDeterministic) {
  const auto truth = system_with_poles(kPoles, 2, 3, 3);
  const Record r = simulate(truth, 800, 0.05, 4, Eigen::VectorXd::Zero(6));
  IdentifyOptions o;
  o.order = 6;
  auto a = identify(io_of(r.u, r.y), 0.01, o);
  auto b = identify(io_of(r.u, r.y), 0.01, o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ((a->model.A - b->model.A).norm(), 0.0);
  EXPECT_EQ((a->model.B - b->model.B).norm(), 0.0);
  EXPECT_EQ((a->x0 - b->x0).norm(), 0.0);
}

TEST(OutputEquation, StructuredLeastSquaresEqualsDenseLeastSquares) {
  const auto truth = system_with_poles(kPoles, 2, 3, 5);
  Eigen::VectorXd x0 = Eigen::VectorXd::LinSpaced(6, -1, 1);
  const Record r = simulate(truth, 300, 0.3, 6, x0);  // noisy: the LS solution is not exact
  auto modal = real_modal_form(truth.A, 1e10);
  ASSERT_TRUE(modal.ok());
  const Eigen::MatrixXd cm = truth.C * modal->T;
  const Eigen::MatrixXd am = block_diagonal(modal->blocks, 6);
  const Eigen::VectorXd w(Eigen::Vector3d(1.0, 2.0, 0.5));
  auto fit = fit_output_equation(modal->blocks, cm, io_of(r.u, r.y), w, true, true, 64);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  // Dense regressor: theta = [x0; vec(B); vec(D)], weighted rows.
  const Eigen::Index n = 6, m = 2, p = 3, N = 300, q = n + n * m + p * m;
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(N * p, q);
  Eigen::VectorXd rhs(N * p);
  Eigen::MatrixXd ak = Eigen::MatrixXd::Identity(n, n);
  std::vector<Eigen::MatrixXd> fb(static_cast<std::size_t>(m), Eigen::MatrixXd::Zero(n, n));
  for (Eigen::Index k = 0; k < N; ++k) {
    const auto rows = Eigen::seqN(k * p, p);
    phi(rows, Eigen::seqN(0, n)) = w.asDiagonal() * cm * ak;
    for (Eigen::Index b = 0; b < m; ++b) {
      phi(rows, Eigen::seqN(n + b * n, n)) = w.asDiagonal() * cm * fb[static_cast<std::size_t>(b)];
      phi(rows, Eigen::seqN(n + n * m + b * p, p)) = w.asDiagonal() * r.u(k, b);
      fb[static_cast<std::size_t>(b)] =
          am * fb[static_cast<std::size_t>(b)] + r.u(k, b) * Eigen::MatrixXd::Identity(n, n);
    }
    rhs.segment(k * p, p) = w.asDiagonal() * r.y.row(k).transpose();
    ak = am * ak;
  }
  const Eigen::VectorXd theta = phi.colPivHouseholderQr().solve(rhs);
  EXPECT_LT((fit->x0 - theta.head(n)).norm(), 1e-7 * theta.head(n).norm());
  for (Eigen::Index b = 0; b < m; ++b) {
    EXPECT_LT((fit->B.col(b) - theta.segment(n + b * n, n)).norm(), 1e-7);
    EXPECT_LT((fit->D.col(b) - theta.segment(n + n * m + b * p, p)).norm(), 1e-7);
  }
}

TEST(Identify, UnstablePoleIsReportedAndReflectedIntoTheDisc) {
  const std::vector<cd> poles = {cd(0.99, 0.1411), cd(0.6, 0.3), cd(0.4, 0.0)};  // |z1| = 1.0
  auto truth = system_with_poles(poles, 1, 2, 8);
  truth.A *= 1.004;  // the first pair becomes unstable, |z| = 1.004
  const Record r = simulate(truth, 600, 0.01, 9, Eigen::VectorXd::Zero(5));
  IdentifyOptions o;
  o.order = 5;
  o.block_rows = 6;
  o.over_order_factor = 1.0;  // the constraint on the poles of the order asked (no reduction)
  o.stability = StabilityConstraint::none;
  auto kept = identify(io_of(r.u, r.y), 1.0, o);
  ASSERT_TRUE(kept.ok()) << kept.error().message;
  ASSERT_EQ(kept->pole_issues.size(), 1u);
  EXPECT_EQ(kept->pole_issues[0].action, "kept");
  EXPECT_NE(kept->pole_issues[0].reason.find("unstable"), std::string::npos);

  o.stability = StabilityConstraint::reflect;
  auto refl = identify(io_of(r.u, r.y), 1.0, o);
  ASSERT_TRUE(refl.ok()) << refl.error().message;
  ASSERT_EQ(refl->pole_issues.size(), 1u);
  const PoleIssue& is = refl->pole_issues[0];
  EXPECT_EQ(is.action, "reflected");
  EXPECT_NEAR(std::abs(is.replaced), 1.0 / std::abs(is.original), 1e-12);
  EXPECT_NEAR(std::arg(is.replaced), std::arg(is.original), 1e-12);
  EXPECT_NEAR(std::abs(is.original), 1.004, 2e-3);
  for (cd z : poles_of(refl->model.A))
    EXPECT_LT(std::abs(z), 1.0);
}

TEST(Identify, NegativeRealPoleIsRemovedAsNonPhysical) {
  const std::vector<cd> poles = {cd(0.9, 0.3), cd(0.5, 0.0), cd(-0.6, 0.0)};
  const auto truth = system_with_poles(poles, 1, 2, 10);
  const Record r = simulate(truth, 1000, 0.01, 11, Eigen::VectorXd::Zero(4));
  IdentifyOptions o;
  o.order = 4;
  o.block_rows = 6;
  o.over_order_factor = 1.0;  // the removal among the poles of the order asked (no reduction)
  auto id = identify(io_of(r.u, r.y), 1.0, o);
  ASSERT_TRUE(id.ok()) << id.error().message;
  ASSERT_EQ(id->pole_issues.size(), 1u);
  EXPECT_EQ(id->pole_issues[0].action, "removed");
  EXPECT_NEAR(id->pole_issues[0].original.real(), -0.6, 0.01);
  EXPECT_EQ(id->order, 3);
  EXPECT_EQ(id->svd_order, 4);
}

TEST(Identify, OrderFromSingularValueGap) {
  const auto truth = system_with_poles(kPoles, 2, 3, 12);
  const Record r = simulate(truth, 2000, 0.01, 13, Eigen::VectorXd::Zero(6));
  IdentifyOptions o;
  o.order = 0;
  o.max_order = 12;
  o.block_rows = 6;
  auto id = identify(io_of(r.u, r.y), 1.0, o);
  ASSERT_TRUE(id.ok()) << id.error().message;
  EXPECT_EQ(id->order, 6);
}

}  // namespace
}  // namespace midaas::ssid
