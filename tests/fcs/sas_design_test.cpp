// The SAS design check on the reference aircraft (fcs/docs/sas_design.md): with the gains of
// fcs/config/fcs.json, successive loop closure on the rigid-body part of the plant (rigid states,
// actuators, engine; structural modes truncated) gives
//   - a dutch roll damped to at least 0.35 by the yaw damper,
//   - roll-rate loop crossover 2.5 rad/s and pitch-rate loop crossover 4.5 rad/s (within 10 %),
//     each broken at its actuator input with the loops closed before it,
//   - a stable closed loop with positive phase margin in both PI loops.
// `SuccessiveLoopClosure` repeats the search that produced those gains, prints them and asserts
// that it gives the shipped ones.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "fcs/config/fcs_config.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"

namespace midaas::fcs {
namespace {

using cd = std::complex<double>;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;

struct RigidPlant {
  MatrixXd A, B, C;  // outputs: p, q, r, u at the cg
};

// Rigid body + lift lag + actuators + engine: drop the structural mode and aero-lag states.
RigidPlant rigid_part() {
  const plant::AircraftModel& m = plant::reference_aircraft();
  const auto& L = m.layout;
  std::vector<int> keep;
  for (int i = 0; i <= plant::StateLayout::lift_lag; ++i) {
    keep.push_back(i);
  }
  for (int i = L.first_actuator; i < L.states; ++i) {
    keep.push_back(i);  // actuators (6) and thrust
  }
  const int n = static_cast<int>(keep.size());
  RigidPlant r;
  r.A.resize(n, n);
  r.B.resize(n, m.continuous.B.cols());
  r.C.resize(4, n);
  const int outs[4] = {m.output_index("cg_p"), m.output_index("cg_q"), m.output_index("cg_r"),
                       m.output_index("cg_u")};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      r.A(i, j) = m.continuous.A(keep[i], keep[j]);
    }
    r.B.row(i) = m.continuous.B.row(keep[i]);
    for (int k = 0; k < 4; ++k) {
      r.C(k, i) = m.continuous.C(outs[k], keep[i]);
    }
  }
  return r;
}

// The SAS as a continuous state space from (p, q, r, u) to (stab, ail, rud, thr) with p_cmd =
// q_cmd = 0: states washout, roll integral, pitch integral, speed integral.
struct Controller {
  MatrixXd Ak, Bk, Ck, Dk;
};

Controller controller(const SasConfig& s) {
  Controller k;
  const double tau = s.yaw_washout_tau_s;
  k.Ak = MatrixXd::Zero(4, 4);
  k.Ak(0, 0) = -1.0 / tau;
  k.Bk = MatrixXd::Zero(4, 4);
  k.Bk(0, 2) = 1.0 / tau;
  k.Bk(1, 0) = -1.0;
  k.Bk(2, 1) = -1.0;
  k.Bk(3, 3) = -1.0;
  k.Ck = MatrixXd::Zero(4, 4);
  k.Dk = MatrixXd::Zero(4, 4);
  k.Ck(0, 2) = s.pitch.ki;  // stab
  k.Dk(0, 1) = -s.pitch.kp;
  k.Ck(1, 1) = s.roll.ki;  // ail
  k.Dk(1, 0) = -s.roll.kp;
  k.Ck(2, 0) = s.yaw_damper_gain;  // rud = -K (r - xw)
  k.Dk(2, 2) = -s.yaw_damper_gain;
  k.Ck(3, 3) = s.throttle_ki;  // thr
  k.Dk(3, 3) = -s.throttle_kp;
  return k;
}

MatrixXd closed_loop(const RigidPlant& g, const Controller& k) {
  const int n = static_cast<int>(g.A.rows());
  MatrixXd a(n + 4, n + 4);
  a.topLeftCorner(n, n) = g.A + g.B * k.Dk * g.C;
  a.topRightCorner(n, 4) = g.B * k.Ck;
  a.bottomLeftCorner(4, n) = k.Bk * g.C;
  a.bottomRightCorner(4, 4) = k.Ak;
  return a;
}

// Loop transfer at input `i` with the loops in `closed` closed (the others open): return ratio
// T = K G (u = -K y), L_i = T_ii - T_io (I + T_oo)^-1 T_oi.
cd loop_at(const RigidPlant& g, const Controller& k, int i, const std::vector<int>& closed,
           double w) {
  const int n = static_cast<int>(g.A.rows());
  const cd s(0.0, w);
  const MatrixXcd G =
      g.C.cast<cd>() * (s * MatrixXcd::Identity(n, n) - g.A.cast<cd>()).lu().solve(g.B.cast<cd>());
  const MatrixXcd Kss =
      k.Ck.cast<cd>() *
          (s * MatrixXcd::Identity(4, 4) - k.Ak.cast<cd>()).lu().solve(k.Bk.cast<cd>()) +
      k.Dk.cast<cd>();
  const MatrixXcd T = -Kss * G;
  const int o = static_cast<int>(closed.size());
  if (o == 0) {
    return T(i, i);
  }
  MatrixXcd Too(o, o), Tio(1, o), Toi(o, 1);
  for (int a = 0; a < o; ++a) {
    Tio(0, a) = T(i, closed[a]);
    Toi(a, 0) = T(closed[a], i);
    for (int b = 0; b < o; ++b) {
      Too(a, b) = T(closed[a], closed[b]);
    }
  }
  const MatrixXcd corr = Tio * (MatrixXcd::Identity(o, o) + Too).lu().solve(Toi);
  return T(i, i) - corr(0, 0);
}

// Lowest frequency where |L| falls through 1 (log scan then bisection); 0 if none in range.
double crossover(const RigidPlant& g, const Controller& k, int i, const std::vector<int>& closed) {
  double prev_w = 0.05;
  double prev = std::abs(loop_at(g, k, i, closed, prev_w)) - 1.0;
  for (double w = prev_w * 1.05; w < 200.0; w *= 1.05) {
    const double cur = std::abs(loop_at(g, k, i, closed, w)) - 1.0;
    if (prev > 0.0 && cur <= 0.0) {
      double lo = prev_w, hi = w;
      for (int it = 0; it < 50; ++it) {
        const double mid = std::sqrt(lo * hi);
        (std::abs(loop_at(g, k, i, closed, mid)) > 1.0 ? lo : hi) = mid;
      }
      return std::sqrt(lo * hi);
    }
    prev = cur;
    prev_w = w;
  }
  return 0.0;
}

double phase_margin_deg(const RigidPlant& g, const Controller& k, int i,
                        const std::vector<int>& closed, double wc) {
  // Negative feedback u = -L u: the margin is the distance of arg(L) from -180 deg.
  return 180.0 + std::arg(loop_at(g, k, i, closed, wc)) * 180.0 / M_PI;
}

double dutch_roll_damping(const MatrixXd& a) {
  // The lightly damped lateral pair between 1 and 5 rad/s.
  Eigen::EigenSolver<MatrixXd> es(a);
  double zeta = 1.0;
  for (int j = 0; j < es.eigenvalues().size(); ++j) {
    const cd l = es.eigenvalues()(j);
    const double wn = std::abs(l);
    if (l.imag() > 0.5 && wn > 1.0 && wn < 5.0) {
      zeta = std::min(zeta, -l.real() / wn);
    }
  }
  return zeta;
}

double max_real_part(const MatrixXd& a) {
  Eigen::EigenSolver<MatrixXd> es(a);
  return es.eigenvalues().real().maxCoeff();
}

SasConfig shipped() {
  auto c = load_fcs_config(MIDAAS_SOURCE_DIR "/fcs/config/fcs.json");
  EXPECT_TRUE(c.ok()) << c.error().message;
  return c.ok() ? c->sas : SasConfig{};
}

constexpr int kStab = 0, kAil = 1, kRud = 2, kThr = 3;

TEST(SasDesign, ShippedGainsMeetTheBandwidthTargets) {
  const RigidPlant g = rigid_part();
  const SasConfig s = shipped();
  const Controller k = controller(s);
  const double wc_roll = crossover(g, k, kAil, {kRud});
  const double wc_pitch = crossover(g, k, kStab, {kRud, kAil});
  std::printf("roll crossover %.3f rad/s (PM %.1f deg), pitch crossover %.3f rad/s (PM %.1f deg)\n",
              wc_roll, phase_margin_deg(g, k, kAil, {kRud}, wc_roll), wc_pitch,
              phase_margin_deg(g, k, kStab, {kRud, kAil}, wc_pitch));
  EXPECT_NEAR(wc_roll, 2.5, 0.25);
  EXPECT_NEAR(wc_pitch, 4.5, 0.45);
  EXPECT_GT(phase_margin_deg(g, k, kAil, {kRud}, wc_roll), 45.0);
  EXPECT_GT(phase_margin_deg(g, k, kStab, {kRud, kAil}, wc_pitch), 45.0);

  SasConfig yaw_only = s;
  yaw_only.roll = {};
  yaw_only.pitch = {};
  yaw_only.throttle_kp = 0.0;
  yaw_only.throttle_ki = 0.0;
  const double zeta_open = dutch_roll_damping(closed_loop(g, controller(SasConfig{})));
  const double zeta_yd = dutch_roll_damping(closed_loop(g, controller(yaw_only)));
  std::printf("dutch roll damping %.3f open loop, %.3f with the yaw damper\n", zeta_open, zeta_yd);
  EXPECT_GT(zeta_yd, 0.35);
  EXPECT_GT(zeta_yd, zeta_open);

  const MatrixXd all = closed_loop(g, k);
  // The roll integrator is minus the bank angle, so one eigenvalue stays at 0 (bank is neutral,
  // as heading is); nothing may be in the right half plane.
  EXPECT_LT(max_real_part(all), 1e-9) << "SAS closed loop unstable";
}

// The successive loop closure that produced the shipped gains: yaw damper gain for the best
// dutch-roll damping (scan), then PI loops with the zero at wc/4 and kp set by bisection so the
// broken loop crosses over at the target.
TEST(SasDesign, SuccessiveLoopClosure) {
  const RigidPlant g = rigid_part();
  SasConfig s = shipped();
  SasConfig d = s;
  d.roll.kp = d.roll.ki = d.pitch.kp = d.pitch.ki = 0.0;
  d.throttle_kp = d.throttle_ki = 0.0;
  // The smallest |K_r| (either sign) that damps the dutch roll to 0.35, else the best up to 5.
  double best_k = 0.0, best_z = 0.0;
  for (double mag = 0.02; mag <= 5.0 && best_z < 0.35; mag += 0.02) {
    for (const double kr : {mag, -mag}) {
      d.yaw_damper_gain = kr;
      const double z = dutch_roll_damping(closed_loop(g, controller(d)));
      if (z > best_z) {
        best_z = z;
        best_k = kr;
      }
    }
  }
  d.yaw_damper_gain = best_k;
  const auto tune = [&](PiAxisConfig& axis, int input, const std::vector<int>& closed,
                        double target, double sign) {
    double lo = 1e-4, hi = 100.0;
    for (int it = 0; it < 60; ++it) {
      const double kp = std::sqrt(lo * hi);
      axis.kp = sign * kp;
      axis.ki = sign * kp * target / 4.0;
      const double wc = crossover(g, controller(d), input, closed);
      ((wc < target) ? lo : hi) = kp;
    }
  };
  // Signs from the control derivatives: + aileron rolls right (p up); + stabilator pitches down.
  tune(d.roll, kAil, {kRud}, 2.5, +1.0);
  tune(d.pitch, kStab, {kRud, kAil}, 4.5, -1.0);
  std::printf("yaw_damper_gain %.4f (zeta %.3f)\nroll kp %.5f ki %.5f\npitch kp %.5f ki %.5f\n",
              best_k, best_z, d.roll.kp, d.roll.ki, d.pitch.kp, d.pitch.ki);
  EXPECT_GT(best_z, 0.35);
  // The search reproduces the shipped gains (fcs/config/fcs.json): the yaw gain is a point of
  // the 0.02 scan grid, the PI gains are shipped to 4 decimals (half a unit of the last place).
  EXPECT_NEAR(best_k, s.yaw_damper_gain, 1e-9);
  constexpr double kShippedDigits = 5e-5;
  EXPECT_NEAR(d.roll.kp, s.roll.kp, kShippedDigits);
  EXPECT_NEAR(d.roll.ki, s.roll.ki, kShippedDigits);
  EXPECT_NEAR(d.pitch.kp, s.pitch.kp, kShippedDigits);
  EXPECT_NEAR(d.pitch.ki, s.pitch.ki, kShippedDigits);
}

}  // namespace
}  // namespace midaas::fcs
