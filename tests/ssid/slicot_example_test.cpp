// SLICOT IB01AD/IB01BD/IB01CD example (1000-sample SISO record, s = 15): the published singular
// values, order and the identified system's invariants (poles, Markov parameters, and the
// response of the estimated initial state).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <vector>

#include "adapt/ssid/identify.hpp"
#include "adapt/ssid/subspace.hpp"
#include "tests/support/shared_data.hpp"

namespace midaas::ssid {
namespace {

struct Ib01Data {
  Eigen::MatrixXd u, y;
};

Ib01Data read_ib01(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // heading
  int nobr = 0, n = 0, m = 0, l = 0, nsmp = 0;
  double rcond = 0, tol = 0;
  in >> nobr >> n >> m >> l >> nsmp >> rcond >> tol;
  std::getline(in, line);  // the option letters (METH ALG JOBD ...)
  if (file.filename() != "IB01AD.dat")
    std::getline(in, line);
  Ib01Data d{Eigen::MatrixXd(nsmp, m), Eigen::MatrixXd(nsmp, l)};
  for (int i = 0; i < nsmp; ++i)
    for (int j = 0; j < m; ++j)
      in >> d.u(i, j);
  for (int i = 0; i < nsmp; ++i)
    for (int j = 0; j < l; ++j)
      in >> d.y(i, j);
  EXPECT_TRUE(in.good()) << "could not read " << file;
  return d;
}

std::vector<std::complex<double>> sorted_eig(const Eigen::MatrixXd& a) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(a);
  std::vector<std::complex<double>> v;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    v.push_back(es.eigenvalues()(i));
  std::sort(v.begin(), v.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return v;
}

IdentifyOptions slicot_options() {
  IdentifyOptions o;
  o.block_rows = 15;
  o.order = 0;  // from the gap, as IB01AD with TOL < 0
  o.max_order = 14;
  o.normalize_channels = false;               // SLICOT works on the raw data
  o.method = Method::po_moesp;                // METH = 'M'
  o.over_order_factor = 1.0;                  // IB01BD identifies at the order
  o.output_weighting = OutputWeighting::rms;  // and does not weight the outputs
  return o;
}

TEST(SlicotIb01, SingularValuesAndOrderMatchIb01adResults) {
  MIDAAS_REQUIRE_SHARED_DATA("data/slicot_examples/IB01AD.dat");
  const auto d = read_ib01(test::shared_file("data/slicot_examples/IB01AD.dat"));
  ASSERT_EQ(d.u.rows(), 1000);
  auto hc = HankelCorrelation::create(1, 1, 15);
  ASSERT_TRUE(hc.ok());
  hc->add(io_of(d.u, d.y));
  auto est = estimate_subspace(*hc, slicot_options(), 0.5);
  ASSERT_TRUE(est.ok()) << est.error().message;
  // IB01AD.res, printed to 4 decimals.
  const std::vector<double> expected = {69.8841, 14.9963, 3.6675, 1.9677, 0.3000,
                                        0.2078,  0.1651,  0.1373, 0.1133, 0.1059,
                                        0.0856,  0.0784,  0.0733, 0.0678, 0.0571};
  ASSERT_EQ(est->singular_values.size(), 15);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(est->singular_values(static_cast<Eigen::Index>(i)), expected[i], 6e-5)
        << "sv " << i;
  }
  EXPECT_EQ(est->order, 4);
}

TEST(SlicotIb01, PolesAndMarkovParametersMatchIb01bdAndIb01cd) {
  MIDAAS_REQUIRE_SHARED_DATA("data/slicot_examples/IB01CD.dat");
  const auto d = read_ib01(test::shared_file("data/slicot_examples/IB01CD.dat"));
  IdentifyOptions o = slicot_options();
  o.order = 4;
  auto id = identify(io_of(d.u, d.y), 1.0, o);
  ASSERT_TRUE(id.ok()) << id.error().message;
  ASSERT_EQ(id->order, 4);
  EXPECT_TRUE(id->pole_issues.empty());

  // IB01BD.res / IB01CD.res (A and C are the same in both; B, D, x0 from IB01CD).
  Eigen::MatrixXd a(4, 4);
  a << 0.8924, 0.3887, 0.1285, 0.1716, -0.0837, 0.6186, -0.6273, -0.4582, 0.0052, 0.1307, 0.6685,
      -0.6755, 0.0055, 0.0734, -0.2148, 0.4788;
  Eigen::RowVector4d c(-0.4442, 0.6663, 0.3961, 0.4102);
  Eigen::Vector4d b(-0.2150, -0.1962, 0.0511, 0.0373);
  const double dd = -0.0018;
  Eigen::Vector4d x0(-11.4329, -0.6767, 0.0472, 0.3600);

  const auto ref = sorted_eig(a);
  const auto got = sorted_eig(id->model.A);
  // Published: 0.4758 +- 0.2001i, 0.7455, 0.9611 (A printed to 4 decimals).
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_LT(std::abs(got[i] - ref[i]), 2e-3) << i;
  EXPECT_NEAR(got[3].real(), 0.9611, 1e-3);

  // Markov parameters D, C B, C A B, ... (basis-free).
  // IB01CD prints D to 4 decimals: the reference is -0.0018 +- 0.00005, 2.8 % of it (a D of 0,
  // or of the wrong sign, is 100 % or more off). Identified here: -0.0018247 (1.4 %).
  EXPECT_LT(std::abs(id->model.D(0, 0) - dd) / std::abs(dd), 0.028) << id->model.D(0, 0);
  Eigen::MatrixXd ak = Eigen::MatrixXd::Identity(4, 4), akr = Eigen::MatrixXd::Identity(4, 4);
  for (int k = 0; k < 20; ++k) {
    const double hr = c * akr * b;
    const double h = (id->model.C * ak * id->model.B)(0, 0);
    EXPECT_NEAR(h, hr, 3e-3 + 0.01 * std::abs(hr)) << "Markov parameter " << k;
    ak = ak * id->model.A;
    akr = akr * a;
  }
  // The free response of the estimated x0 (C A^k x0) matches IB01CD's.
  ak.setIdentity();
  akr.setIdentity();
  for (int k = 0; k < 30; ++k) {
    const double fr = c * akr * x0;
    const double f = (id->model.C * ak * id->x0)(0, 0);
    EXPECT_NEAR(f, fr, 0.01 * std::abs(c * x0) + 1e-3) << "free response " << k;
    ak = ak * id->model.A;
    akr = akr * a;
  }
}

}  // namespace
}  // namespace midaas::ssid
