// A model no one tuned the defaults for: a random aircraft-like modal system (rigid-body poles,
// lightly damped structural modes across and beyond the excitation band), 80 sensors, 3
// surfaces, 20 s at 250 Hz of band-limited excitation, 1 % sensor noise. Identified with the
// defaults and only the model order given (`midaas identify --order 36`), every lightly damped
// structural mode inside the excitation band must come out within 1 % in frequency and 0.01 in
// damping ratio. Before over-order identification and data-chosen block rows were the defaults
// (s = 3, subspace at the order) seeds 1-3 missed modes by 1.4-15.6 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "adapt/lti/discretize.hpp"
#include "adapt/lti/modal.hpp"
#include "adapt/ssid/excitation.hpp"
#include "adapt/ssid/fit_report.hpp"
#include "adapt/ssid/identify.hpp"
#include "tests/ssid/ssid_test_systems.hpp"

namespace midaas::ssid {
namespace {

using Eigen::Index;
constexpr double kTs = 0.004;           // 250 Hz
constexpr double kBandHz = 12.0;        // excitation low-pass
constexpr double kLightDamping = 0.05;  // structural modes checked: zeta below this, in band
// The band's dynamics take 20-22 states (rigid body and 6-7 structural pairs). At 30 states,
// seeds 1 and 3-8 pass too; seed 2 loses its 6.09 Hz mode in the reduction, where spurious
// lightly damped in-band modes of the order-90 step outrank it by peak gain (README).
constexpr Index kOrder = 36;

// Continuous modal model of 106 states, laid out like an aircraft's but drawn at random: rigid
// body (short period, Dutch roll, phugoid, roll subsidence, spiral), 38 structural modes spread
// over 4.5-45 Hz (jittered ladder, zeta 0.012-0.04; symmetric ones reached by input 0 only,
// antisymmetric ones by inputs 1 and 2) and 22 fast real poles (actuators, unsteady aero).
lti::StateSpace foreign_aircraft(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto jitter = [&](double v, double rel) { return v * (1.0 + rel * unit(rng)); };
  std::vector<std::complex<double>> pairs = {{jitter(-0.86, 0.1), jitter(2.09, 0.1)},
                                             {jitter(-0.19, 0.1), jitter(2.28, 0.1)},
                                             {jitter(-0.007, 0.1), jitter(0.057, 0.1)}};
  constexpr int kStructural = 38;
  for (int k = 0; k < kStructural; ++k) {
    const double w = 2.0 * M_PI * (4.5 + 40.5 * (k + 0.5 + 0.25 * unit(rng)) / kStructural);
    const double zeta = 0.026 + 0.014 * unit(rng);
    pairs.push_back({-zeta * w, w * std::sqrt(1.0 - zeta * zeta)});
  }
  std::vector<double> reals = {jitter(-2.4, 0.1), jitter(-0.012, 0.1)};
  while (reals.size() < 24)
    reals.push_back(-80.0 + 70.0 * unit(rng));
  const Index n = 2 * static_cast<Index>(pairs.size()) + static_cast<Index>(reals.size());
  const auto rnd = [&](Index r, Index c) {
    Eigen::MatrixXd x(r, c);
    for (Index a = 0; a < r; ++a)
      for (Index b = 0; b < c; ++b)
        x(a, b) = g(rng);
    return x;
  };
  lti::StateSpace s;
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = rnd(n, 3);
  Index i = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k, i += 2) {
    s.A.block(i, i, 2, 2) << pairs[k].real(), pairs[k].imag(), -pairs[k].imag(), pairs[k].real();
    if (k >= 3)  // structural: symmetric (even) or antisymmetric
      s.B.block(i, k % 2 == 0 ? 1 : 0, 2, k % 2 == 0 ? 2 : 1).setZero();
  }
  for (const double r : reals)
    s.A(i, i) = r, s.B.row(i) *= std::abs(r), ++i;
  s.C = rnd(80, n);
  s.D = 0.1 * rnd(80, 3);
  return s;
}

struct Record {
  Eigen::MatrixXd u, y;
};

Record fly(const lti::StateSpace& plant, unsigned seed) {
  auto d = lti::c2d(plant, kTs);
  EXPECT_TRUE(d.ok()) << d.error().message;
  const Index samples = 5000;
  ExcitationDesign design;
  design.rms = {1.0, 1.0, 1.0};
  design.bandwidth_hz = kBandHz;
  design.seed = seed;
  auto u = band_limited_excitation(design, samples, kTs);
  EXPECT_TRUE(u.ok()) << u.error().message;
  Record r{*u, test_systems::respond(*d, *u)};
  test_systems::add_relative_noise(r.y, 0.01, seed + 100);
  return r;
}

class ForeignAircraft : public testing::TestWithParam<unsigned> {};

TEST_P(ForeignAircraft, DefaultsFindTheLightlyDampedModesInTheBand) {
  const lti::StateSpace plant = foreign_aircraft(GetParam());
  const Record r = fly(plant, GetParam());
  IdentifyOptions o;
  o.order = kOrder;
  auto id = identify(io_of(r.u, r.y), kTs, o);
  ASSERT_TRUE(id.ok()) << id.error().message;
  std::printf("seed %u: s = %ld, subspace order %ld -> %ld states\n", GetParam(),
              static_cast<long>(id->block_rows), static_cast<long>(id->svd_order),
              static_cast<long>(id->order));
  int checked = 0;
  for (const auto& mm : match_modes(lti::modal_table(plant), lti::modal_table(id->model))) {
    if (mm.truth.frequency_hz < 1.0 || mm.truth.frequency_hz > 0.95 * kBandHz ||
        mm.truth.damping > kLightDamping)
      continue;
    ++checked;
    std::printf("  truth %7.3f Hz zeta %.4f | id %7.3f Hz zeta %.4f | %+.3f %% %+.4f\n",
                mm.truth.frequency_hz, mm.truth.damping, mm.identified.frequency_hz,
                mm.identified.damping, mm.frequency_error_percent, mm.damping_error);
    EXPECT_LT(std::abs(mm.frequency_error_percent), 1.0) << mm.truth.frequency_hz << " Hz";
    EXPECT_LT(std::abs(mm.damping_error), 0.01) << mm.truth.frequency_hz << " Hz";
  }
  EXPECT_GE(checked, 4);
}

INSTANTIATE_TEST_SUITE_P(Seeds, ForeignAircraft, testing::Values(1u, 2u, 3u, 4u));

}  // namespace
}  // namespace midaas::ssid
