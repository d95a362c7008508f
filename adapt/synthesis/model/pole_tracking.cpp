#include "adapt/synthesis/model/pole_tracking.hpp"

#include <cmath>
#include <limits>

#include "adapt/synthesis/model/closed_loop.hpp"
#include "adapt/synthesis/model/eigenbasis.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;

bool newton(const Eigen::VectorXcd& lambda, const Eigen::VectorXcd& q, Eigen::Index t, double kappa,
            cd& s) {
  for (int it = 0; it < 30; ++it) {
    cd sum1 = 0.0, sum2 = 0.0;
    for (Eigen::Index i = 0; i < lambda.size(); ++i) {
      if (i == t)
        continue;
      // 1 / z as conj(z) / |z|^2: no call to the library's scaled complex division (the
      // distances here are far from overflow), which made this loop the tracking's cost.
      const cd z = s - lambda(i);
      const cd r = std::conj(z) / std::norm(z);
      sum1 += q(i) * r;
      sum2 += q(i) * r * r;
    }
    const cd h = (s - lambda(t)) * (1.0 + kappa * sum1) + kappa * q(t);
    const cd dh = (1.0 + kappa * sum1) - (s - lambda(t)) * kappa * sum2;
    if (dh == cd(0.0))
      return false;
    const cd step = h / dh;
    s -= step;
    if (!std::isfinite(s.real()) || !std::isfinite(s.imag()))
      return false;
    if (std::abs(step) <= 1e-14 * std::max(1.0, std::abs(s)))
      return true;
  }
  return false;
}

}  // namespace

Result<std::complex<double>> track_rank_one_pole(const Eigen::VectorXcd& lambda,
                                                 const Eigen::VectorXcd& q, Eigen::Index t,
                                                 int steps) {
  if (t < 0 || t >= lambda.size() || q.size() != lambda.size()) {
    return make_error("pole tracking", "index or vector size out of range");
  }
  cd s = lambda(t);
  cd s_prev = s;
  double kappa = 0.0;
  double dk = 1.0 / std::max(1, steps);
  int refinements = 0;
  while (kappa < 1.0) {
    const double next = std::min(1.0, kappa + dk);
    // Linear predictor from the last two accepted points.
    cd guess = s + (s - s_prev) * (kappa > 0.0 ? (next - kappa) / dk : 0.0);
    if (kappa == 0.0)
      guess = lambda(t) - next * q(t);
    cd trial = guess;
    if (newton(lambda, q, t, next, trial) &&
        std::abs(trial - s) < 0.5 * std::max(std::abs(s), 1.0)) {
      s_prev = s;
      s = trial;
      kappa = next;
    } else {
      dk *= 0.5;
      if (++refinements > 40)
        return make_error("pole tracking", "continuation stalled");
    }
  }
  return s;
}

Result<std::vector<std::complex<double>>> track_poles_dense(
    const lti::StateSpace& sys, const Eigen::MatrixXd& G,
    const std::vector<std::complex<double>>& start, int steps) {
  std::vector<cd> current = start;
  steps = std::max(1, steps);
  for (int k = 1; k <= steps; ++k) {
    const double kappa = static_cast<double>(k) / steps;
    auto cl = close_loop(sys, kappa * G);
    if (!cl.ok())
      return cl.error();
    auto poles = eigenvalues_of(cl->A);
    if (!poles.ok())
      return make_error("pole tracking", poles.error().message);
    const Eigen::VectorXcd& eig = poles.value();
    std::vector<bool> used(static_cast<size_t>(eig.size()), false);
    for (cd& pole : current) {
      Eigen::Index best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < eig.size(); ++i) {
        if (used[static_cast<size_t>(i)])
          continue;
        // Stay on the same half plane member of a pair.
        if ((eig(i).imag() >= 0.0) != (pole.imag() >= 0.0) && pole.imag() != 0.0)
          continue;
        const double d = std::abs(eig(i) - pole);
        if (d < best_d) {
          best_d = d;
          best = i;
        }
      }
      if (best < 0)
        return make_error("pole tracking", "ran out of closed-loop poles");
      used[static_cast<size_t>(best)] = true;
      pole = eig(best);
    }
  }
  return current;
}

}  // namespace midaas::synthesis
