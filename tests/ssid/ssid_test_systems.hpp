#pragma once
// Small known discrete systems and their simulated records for the identification tests.
#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "adapt/lti/state_space.hpp"

namespace midaas::ssid::test_systems {

// Discrete system with the given poles (pairs as Im > 0 members), random B, C, D.
inline lti::StateSpace system_with_poles(const std::vector<std::complex<double>>& poles,
                                         Eigen::Index m, Eigen::Index p, unsigned seed) {
  Eigen::Index n = 0;
  for (auto z : poles)
    n += z.imag() != 0.0 ? 2 : 1;
  lti::StateSpace s;
  s.A = Eigen::MatrixXd::Zero(n, n);
  Eigen::Index i = 0;
  for (auto z : poles) {
    if (z.imag() != 0.0) {
      s.A(i, i) = s.A(i + 1, i + 1) = z.real();
      s.A(i, i + 1) = z.imag();
      s.A(i + 1, i) = -z.imag();
      i += 2;
    } else {
      s.A(i, i) = z.real();
      i += 1;
    }
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto rnd = [&](Eigen::Index r, Eigen::Index c) {
    Eigen::MatrixXd x(r, c);
    for (Eigen::Index a = 0; a < r; ++a)
      for (Eigen::Index b = 0; b < c; ++b)
        x(a, b) = g(rng);
    return x;
  };
  // A random similarity so the state basis is not already modal.
  const Eigen::MatrixXd t = Eigen::MatrixXd::Identity(n, n) + 0.3 * rnd(n, n);
  s.A = t * s.A * t.inverse();
  s.B = rnd(n, m);
  s.C = rnd(p, n);
  s.D = 0.5 * rnd(p, m);
  s.Ts = 1.0;
  return s;
}

struct Record {
  Eigen::MatrixXd u, y;
};

// White Gaussian input, output with optional white measurement noise of standard deviation
// noise (absolute), from initial state x0.
inline Record simulate(const lti::StateSpace& s, Eigen::Index samples, double noise, unsigned seed,
                       const Eigen::VectorXd& x0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Record r{Eigen::MatrixXd(samples, s.inputs()), Eigen::MatrixXd(samples, s.outputs())};
  Eigen::VectorXd x = x0;
  for (Eigen::Index k = 0; k < samples; ++k) {
    Eigen::VectorXd u(s.inputs());
    for (Eigen::Index j = 0; j < u.size(); ++j)
      u(j) = g(rng);
    r.u.row(k) = u.transpose();
    Eigen::VectorXd y = s.C * x + s.D * u;
    for (Eigen::Index j = 0; j < y.size(); ++j)
      y(j) += noise * g(rng);
    r.y.row(k) = y.transpose();
    x = s.A * x + s.B * u;
  }
  return r;
}

// Output of a discrete system from rest for the given input record (samples x inputs).
inline Eigen::MatrixXd respond(const lti::StateSpace& s, const Eigen::MatrixXd& u) {
  Eigen::MatrixXd y(u.rows(), s.outputs());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(s.states());
  for (Eigen::Index k = 0; k < u.rows(); ++k) {
    const Eigen::VectorXd uk = u.row(k).transpose();
    y.row(k) = (s.C * x + s.D * uk).transpose();
    x = s.A * x + s.B * uk;
  }
  return y;
}

// Adds white sensor noise of `fraction` times each channel's RMS.
inline void add_relative_noise(Eigen::MatrixXd& y, double fraction, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (Eigen::Index c = 0; c < y.cols(); ++c) {
    const double rms = std::sqrt(y.col(c).squaredNorm() / static_cast<double>(y.rows()));
    for (Eigen::Index k = 0; k < y.rows(); ++k)
      y(k, c) += fraction * rms * g(rng);
  }
}

}  // namespace midaas::ssid::test_systems
