// Low-pass excitation (flight data are excited by band-limited signals): the input block-Hankel
// matrix is numerically rank deficient, so a projection that needs strict persistence of
// excitation refuses records that carry the information the order needs.
#include <gtest/gtest.h>

#include <cstdio>

#include "adapt/lti/modal.hpp"
#include "adapt/ssid/excitation.hpp"
#include "adapt/ssid/fit_report.hpp"
#include "adapt/ssid/identify.hpp"
#include "tests/ssid/ssid_test_systems.hpp"

namespace midaas::ssid {
namespace {

using Eigen::Index;
using cd = std::complex<double>;
constexpr double kTs = 0.01;  // 100 Hz

// Discrete pole of a continuous mode (hz, zeta).
cd pole(double hz, double zeta) {
  const double w = 2.0 * M_PI * hz;
  return std::exp(kTs * cd(-zeta * w, w * std::sqrt(1.0 - zeta * zeta)));
}

struct LowPassRecord {
  lti::StateSpace truth;
  Eigen::MatrixXd u, y;
};

// Single input, 1024 samples of white noise through an 8th-order Butterworth at 5 Hz (a tenth
// of Nyquist: the input Hankel singular values spread over many decades), three lightly damped
// modes inside the band, 1 % output noise.
LowPassRecord low_pass_record() {
  LowPassRecord r;
  r.truth = test_systems::system_with_poles({pole(1.1, 0.02), pole(2.2, 0.03), pole(3.2, 0.02)}, 1,
                                            2, 31);
  r.truth.Ts = kTs;
  ExcitationDesign design;
  design.rms = {1.0};
  design.bandwidth_hz = 5.0;
  design.filter_order = 8;
  design.seed = 32;
  auto u = band_limited_excitation(design, 1024, kTs);
  EXPECT_TRUE(u.ok()) << u.error().message;
  r.u = *u;
  r.y = test_systems::respond(r.truth, r.u);
  test_systems::add_relative_noise(r.y, 0.01, 33);
  return r;
}

// The projection through a Cholesky of the input Hankel Gram refused this record as "not
// persistently exciting of order 2s = 10" at the block rows its defaults chose (s = 5: Hankel
// singular values spread over 4e-8, relative pivot^2 4e-14 < 1e-13), and at the s = 15 chosen
// now (spread 3e-12, the Gram not positive definite). Identified with the defaults and the order.
TEST(BandLimited, LowPassSingleInputRecordIsIdentifiedAtTheRightOrder) {
  const LowPassRecord r = low_pass_record();
  IdentifyOptions o;
  o.order = 6;
  auto id = identify(io_of(r.u, r.y), kTs, o);
  ASSERT_TRUE(id.ok()) << id.error().message;
  EXPECT_EQ(id->order, 6);
  auto fit = output_fit(id->model, io_of(r.u, r.y), id->x0);
  ASSERT_TRUE(fit.ok());
  std::printf("s = %ld, subspace order %ld, band %.2f Hz, VAF worst %.2f %%\n",
              static_cast<long>(id->block_rows), static_cast<long>(id->svd_order),
              id->reduction_band_hz, fit->min_vaf);
  EXPECT_GT(fit->min_vaf, 90.0);
  for (const auto& mm : match_modes(lti::modal_table(r.truth), lti::modal_table(id->model))) {
    std::printf("  truth %.3f Hz zeta %.4f | id %.3f Hz zeta %.4f\n", mm.truth.frequency_hz,
                mm.truth.damping, mm.identified.frequency_hz, mm.identified.damping);
    EXPECT_LT(std::abs(mm.frequency_error_percent), 1.0) << mm.truth.frequency_hz << " Hz";
    EXPECT_LT(std::abs(mm.damping_error), 0.01) << mm.truth.frequency_hz << " Hz";
  }
}

// What carries no information is still refused, saying what the order needs: a single
// sinusoid is persistently exciting of order 2 only.
TEST(BandLimited, ASineCannotExciteOrderSixAndTheErrorSaysWhatItNeeds) {
  LowPassRecord r = low_pass_record();
  for (Index k = 0; k < r.u.rows(); ++k)
    r.u(k, 0) = std::sin(2.0 * M_PI * 2.0 * kTs * static_cast<double>(k));
  IdentifyOptions o;
  o.order = 6;
  auto id = identify(io_of(r.u, r.y), kTs, o);
  ASSERT_FALSE(id.ok());
  const std::string& msg = id.error().message;
  EXPECT_NE(msg.find("not persistently exciting enough for order 6"), std::string::npos) << msg;
  EXPECT_NE(msg.find("numerical rank 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("of their power below 2."), std::string::npos) << msg;
}

}  // namespace
}  // namespace midaas::ssid
