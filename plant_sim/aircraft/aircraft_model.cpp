#include "plant_sim/aircraft/aircraft_model.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "plant_sim/aircraft/try.hpp"
#include "plant_sim/aircraft/turbulence.hpp"

namespace midaas::plant {
namespace {

constexpr double kGravity = 9.80665;

double lookup(const std::map<std::string, double>& m, const std::string& key, double fallback) {
  const auto it = m.find(key);
  return it == m.end() ? fallback : it->second;
}

Element element_from_name(const std::string& n) {
  if (n == "wing")
    return Element::wing;
  if (n == "stabilator")
    return Element::stabilator;
  if (n == "fin")
    return Element::fin;
  return Element::fuselage;
}

// Normal-direction translation and the local incidence rotation of a mode at a panel: the
// incidence is the pitch-like twist for horizontal panels, minus the yaw twist for fins.
struct PanelModal {
  double normal = 0, incidence = 0;
};

PanelModal panel_modal(const ModeVector& v, int normal_axis) {
  if (normal_axis == 2)
    return {v(2), v(4)};
  return {v(1), -v(5)};
}

}  // namespace

AirData air_data(double altitude_m, double mach) {
  const double T0 = 288.15, p0 = 101325.0, R = 287.053, gamma = 1.4, lapse = 0.0065;
  AirData a;
  a.altitude_m = altitude_m;
  a.mach = mach;
  const double T = T0 - lapse * altitude_m;
  const double p = p0 * std::pow(T / T0, kGravity / (lapse * R));
  a.density = p / (R * T);
  a.speed_of_sound = std::sqrt(gamma * R * T);
  a.airspeed = mach * a.speed_of_sound;
  a.qbar = 0.5 * a.density * a.airspeed * a.airspeed;
  return a;
}

lti::Disturbances AircraftModel::gust_disturbances() const {
  return {gust_input, gust_feedthrough, {"gust_u_m_s", "gust_v_m_s", "gust_w_m_s"}};
}

lti::ActivityModel AircraftModel::activity_model() const {
  lti::ActivityModel a;
  a.disturbance_filter = dryden_shaping_filter(moderate_turbulence_sigma(air.altitude_m),
                                               kDrydenScaleLength_m, air.airspeed);
  const SensorNoiseSpec& n = sensor_noise;
  if (n.sample_rate_hz > 0.0) {
    a.sensor_noise.resize(static_cast<Eigen::Index>(channels.size()));
    for (std::size_t k = 0; k < channels.size(); ++k) {
      const int q = channels[k].quantity_index / 3;  // rates, velocities, accelerations
      a.sensor_noise(static_cast<Eigen::Index>(k)) =
          q == 0 ? n.rate_rad_s : (q == 1 ? n.velocity_m_s : n.accel_m_s2);
    }
    a.sensor_noise_rate_hz = n.sample_rate_hz;
  }
  a.actuator_states = Eigen::MatrixXi::Constant(kInputCount, 2, -1);
  a.actuator_limits = Eigen::MatrixXd::Zero(kInputCount, 2);
  for (int s = 0; s < kSurfaceCount; ++s) {
    const auto surface = static_cast<Surface>(s);
    const ActuatorConfig& act = actuators[static_cast<std::size_t>(s)];
    a.actuator_states(s, 0) = layout.surface_position(surface);
    a.actuator_states(s, 1) = layout.surface_rate(surface);
    a.actuator_limits(s, 0) =
        std::min(std::abs(act.position_min_rad), std::abs(act.position_max_rad));
    a.actuator_limits(s, 1) = act.rate_limit_rad_s;
  }
  return a;
}

Eigen::MatrixXd AircraftModel::rigid_body_outputs() const {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(channels.size()), 12);
  for (std::size_t k = 0; k < channels.size(); ++k) {
    const SensorChannel& ch = channels[k];
    const Eigen::Vector3d& r = ch.position;
    Eigen::Matrix3d r_cross;  // r_cross * x = r x x, so w x r = -r_cross * w
    r_cross << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    const auto row = static_cast<Eigen::Index>(k);
    const int axis = ch.quantity_index % 3;
    switch (ch.quantity_index / 3) {
      case 0:  // p q r
        out(row, axis) = 1.0;
        break;
      case 1:  // u v w
        out(row, 3 + axis) = 1.0;
        out.block<1, 3>(row, 0) = -r_cross.row(axis);
        break;
      default:  // ax ay az
        out(row, 6 + axis) = 1.0;
        out.block<1, 3>(row, 9) = -r_cross.row(axis);
        break;
    }
  }
  return out;
}

int AircraftModel::output_index(const std::string& name) const {
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (channels[i].name == name)
      return static_cast<int>(i);
  }
  return -1;
}

Result<DamageSpec> parse_damage(const std::string& text) {
  DamageSpec d;
  if (text.empty() || text == "none")
    return d;
  const auto colon = text.find(':');
  const std::string side = text.substr(0, colon);
  if (side == "left") {
    d.wing = DamagedWing::left;
  } else if (side == "right") {
    d.wing = DamagedWing::right;
  } else {
    return make_error("--damage", "expected none, left:LOSS or right:LOSS, got \"" + text + "\"");
  }
  d.stiffness_loss = 0.3;
  if (colon != std::string::npos) {
    try {
      std::size_t used = 0;
      d.stiffness_loss = std::stod(text.substr(colon + 1), &used);
      if (used != text.size() - colon - 1)
        throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      return make_error("--damage",
                        "stiffness loss must be a number, got \"" + text.substr(colon + 1) + "\"");
    }
  }
  if (!(d.stiffness_loss > 0.0 && d.stiffness_loss <= 0.8)) {
    return make_error("--damage", "stiffness loss must be in (0, 0.8]");
  }
  return d;
}

Result<std::vector<ResolvedMode>> resolve_modes(const AircraftConfig& config,
                                                const std::string& configuration,
                                                const DamageSpec& damage) {
  const std::string name = configuration.empty() ? config.default_configuration : configuration;
  const StoresConfiguration* sc = config.configuration(name);
  if (!sc) {
    std::string known;
    for (const auto& c : config.configurations)
      known += (known.empty() ? "" : ", ") + c.name;
    return make_error(config.source_file,
                      "no stores configuration \"" + name + "\" (known: " + known + ")");
  }
  std::vector<ResolvedMode> out;
  for (const ModeConfig& m : config.modes) {
    ResolvedMode r;
    r.mode = m;
    r.mode.frequency_hz *= lookup(sc->frequency_ratio, m.group, 1.0);
    r.mode.damping *= lookup(sc->damping_ratio, m.group, 1.0);
    const double shift = lookup(sc->node_shift, m.group, 0.0);
    for (auto& c : r.mode.shape)
      c.node = std::clamp(c.node + shift, -0.9, 0.9);
    if (auto it = sc->amplitude_factor.find(m.group); it != sc->amplitude_factor.end()) {
      for (const auto& [element, sides] : it->second) {
        r.side_factor[element_from_name(element)] = sides;
      }
    }
    if (damage.wing != DamagedWing::none) {
      // The damaged wing carries a share e of the mode's strain energy: k -> k (1 - loss e);
      // the shape localises on the softer side.
      const double e = lookup(config.damage.wing_energy_share, m.group, 0.0);
      const double loss = damage.stiffness_loss * e;
      r.mode.frequency_hz *= std::sqrt(1.0 - loss);
      auto& sides =
          r.side_factor.try_emplace(Element::wing, std::array<double, 2>{1.0, 1.0}).first->second;
      const int hurt = damage.wing == DamagedWing::left ? 0 : 1;
      sides[static_cast<std::size_t>(hurt)] *= 1.0 + 2.0 * loss;
      sides[static_cast<std::size_t>(1 - hurt)] *= 1.0 - loss;
    }
    out.push_back(std::move(r));
  }
  return out;
}

namespace {

// Names the structural poles (by eigenvector participation) and the rigid-body ones.
void analyse_poles(AircraftModel& model) {
  const Eigen::MatrixXd& A = model.continuous.A;
  const StateLayout& L = model.layout;
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  const Eigen::VectorXcd lambda = es.eigenvalues();
  const Eigen::MatrixXcd X = es.eigenvectors();
  const int n = static_cast<int>(A.rows());
  const int N = L.mode_count;
  const double V = model.air.airspeed;

  // The rigid body lies well below the structure: poles under half the lowest in-vacuo mode
  // frequency are rigid-body (or engine) candidates, the rest are structural candidates. In a
  // slow pole the modal coordinates follow quasi-statically and would otherwise out-weigh the
  // rigid states in the eigenvector (the short period at high qbar).
  double w_struct = 1e300;
  for (const StructuralMode& m : model.modes)
    w_struct = std::min(w_struct, 2 * std::numbers::pi * m.nominal_hz);
  const double w_split = 0.5 * w_struct;

  // Structural: for each complex pole, the share of each mode in its (eta, eta_dot/omega).
  struct Candidate {
    double share;
    int mode, pole;
  };
  std::vector<Candidate> cands;
  for (int k = 0; k < n; ++k) {
    if (lambda(k).imag() <= 0 || std::abs(lambda(k)) < w_split)
      continue;
    const double w = std::abs(lambda(k));
    double total = 0;
    std::vector<double> per(static_cast<std::size_t>(N));
    for (int i = 0; i < N; ++i) {
      per[static_cast<std::size_t>(i)] =
          std::abs(X(L.eta(i), k)) * w + std::abs(X(L.eta_dot(i), k));
      total += per[static_cast<std::size_t>(i)];
    }
    // Ignore poles that are not mainly structural (actuators, lags).
    double other = 0;
    for (int s = 0; s < 6; ++s)
      other += std::abs(X(L.first_actuator + s, k)) * (s % 2 ? 1 : w);
    for (int s = 0; s < 8; ++s)
      other += std::abs(X(s, k)) * (s == 0 || s == 1 || s == 4 ? w / V : w);
    if (total < other)
      continue;
    for (int i = 0; i < N; ++i)
      cands.push_back({per[static_cast<std::size_t>(i)] / total, i, k});
  }
  std::sort(cands.begin(), cands.end(),
            [](const Candidate& a, const Candidate& b) { return a.share > b.share; });
  std::vector<bool> mode_done(static_cast<std::size_t>(N)), pole_done(static_cast<std::size_t>(n));
  for (const Candidate& c : cands) {
    if (mode_done[static_cast<std::size_t>(c.mode)] ||
        pole_done[static_cast<std::size_t>(c.pole)]) {
      continue;
    }
    mode_done[static_cast<std::size_t>(c.mode)] = pole_done[static_cast<std::size_t>(c.pole)] =
        true;
    StructuralMode& m = model.modes[static_cast<std::size_t>(c.mode)];
    m.pole = lambda(c.pole);
    m.hz = std::abs(m.pole) / (2 * std::numbers::pi);
    m.damping = -m.pole.real() / std::abs(m.pole);
  }

  // Rigid body: slow poles whose eigenvector lives in the rigid states rather than in the
  // engine or actuator states (the modal coordinates are quasi-static there and not counted).
  // Angles: u/V, alpha = w/V, beta = v/V, theta, phi, rates / |lambda|.
  struct Rigid {
    std::complex<double> pole;
    bool longitudinal;
    double short_share;  // (alpha, q) participation over (alpha, q, u, theta)
  };
  std::vector<Rigid> rigid;
  for (int k = 0; k < n; ++k) {
    if (lambda(k).imag() < 0 || std::abs(lambda(k)) >= w_split)
      continue;
    const double w = std::max(std::abs(lambda(k)), 1e-3);
    auto part = [&](int s) {
      double scale = 1.0;
      if (s == StateLayout::u || s == StateLayout::w || s == StateLayout::v ||
          s == StateLayout::lift_lag) {
        scale = 1.0 / V;
      } else if (s == StateLayout::q || s == StateLayout::p || s == StateLayout::r) {
        scale = 1.0 / w;
      }
      return std::abs(X(s, k)) * scale;
    };
    const double ua = part(StateLayout::u),
                 alpha = part(StateLayout::w) + part(StateLayout::lift_lag),
                 qa = part(StateLayout::q), th = part(StateLayout::theta);
    const double lon = ua + alpha + qa + th;
    const double lat =
        part(StateLayout::v) + part(StateLayout::p) + part(StateLayout::r) + part(StateLayout::phi);
    double rest = 0;
    for (int s = L.first_actuator; s < n; ++s)
      rest += std::abs(X(s, k));  // surface angles, rates and thrust (N): engine and actuators
    if (std::max(lon, lat) > rest)
      rigid.push_back({lambda(k), lon > lat, (alpha + qa) / std::max(lon, 1e-300)});
  }
  auto pick = [&](bool longitudinal, bool oscillatory) {
    std::vector<Rigid> v;
    for (const Rigid& r : rigid) {
      if (r.longitudinal == longitudinal && (r.pole.imag() > 1e-9) == oscillatory)
        v.push_back(r);
    }
    std::sort(v.begin(), v.end(),
              [](const Rigid& a, const Rigid& b) { return std::abs(a.pole) > std::abs(b.pole); });
    return v;
  };
  auto add = [&](const std::string& name, std::complex<double> p) {
    RigidBodyPole r;
    r.name = name;
    r.pole = p;
    r.hz = std::abs(p) / (2 * std::numbers::pi);
    r.damping = std::abs(p) > 0 ? -p.real() / std::abs(p) : 1.0;
    model.rigid_poles.push_back(r);
  };
  auto lon_osc = pick(true, true);
  const auto lat_osc = pick(false, true), lat_real = pick(false, false);
  const auto lon_real = pick(true, false);
  // Short period: the (alpha, q) mode; phugoid: the (u, theta) mode. By participation, the
  // higher frequency winning a tie (stable_sort keeps the |lambda| order).
  std::stable_sort(lon_osc.begin(), lon_osc.end(), [](const Rigid& a, const Rigid& b) {
    return a.short_share > b.short_share + 1e-6;
  });
  if (lon_osc.size() >= 2 && lon_osc.front().short_share > 0.5) {
    add("short period", lon_osc.front().pole);
    add("phugoid", lon_osc.back().pole);
  } else if (!lon_osc.empty()) {
    // A short period that has split into two real roots (low q) is reported as such.
    add(lon_osc.front().short_share > 0.5 ? "short period" : "phugoid", lon_osc.front().pole);
    for (const Rigid& r : lon_real)
      add("longitudinal real root", r.pole);
  }
  if (!lat_osc.empty())
    add("dutch roll", lat_osc[0].pole);
  if (lat_real.size() >= 1)
    add("roll subsidence", lat_real[0].pole);
  if (lat_real.size() >= 2)
    add("spiral", lat_real.back().pole);
}

}  // namespace

Result<AircraftModel> build_aircraft(const AircraftConfig& cfg, const std::string& configuration,
                                     const std::string& condition, const DamageSpec& damage) {
  const std::string cond_name = condition.empty() ? cfg.default_condition : condition;
  const FlightCondition* fc = cfg.condition(cond_name);
  if (!fc) {
    std::string known;
    for (const auto& c : cfg.conditions)
      known += (known.empty() ? "" : ", ") + c.name;
    return make_error(cfg.source_file,
                      "no flight condition \"" + cond_name + "\" (known: " + known + ")");
  }
  PLANT_TRY(modes, resolve_modes(cfg, configuration, damage));

  AircraftModel model;
  model.aircraft = cfg.name;
  model.configuration = configuration.empty() ? cfg.default_configuration : configuration;
  model.condition = cond_name;
  model.damage = damage;
  model.air = air_data(fc->altitude_m, fc->mach);
  model.actuators = cfg.actuators;
  model.engine = cfg.engine;
  model.sensor_noise = cfg.sensor_noise;

  const int N = static_cast<int>(modes.size());
  StateLayout& L = model.layout;
  L.mode_count = N;
  L.first_aero_lag = StateLayout::first_mode + 2 * N;
  L.first_actuator = L.first_aero_lag + N;
  L.thrust = L.first_actuator + 2 * kSurfaceCount;
  L.states = L.thrust + 1;
  const int n = L.states;

  const double V = model.air.airspeed, qbar = model.air.qbar;
  const double S = cfg.reference.wing_area_m2, c = cfg.reference.mean_chord_m,
               b = cfg.reference.span_m;
  const double mass = cfg.mass.mass_kg, qS = qbar * S;
  const Derivatives& d = cfg.derivatives;
  const double kappa_r = cfg.unsteady.rigid_lift_lag_fraction;
  const double kappa = cfg.unsteady.wagner_fraction;
  const int ds = L.surface_position(Surface::stabilator), da = L.surface_position(Surface::aileron),
            dr = L.surface_position(Surface::rudder);

  // Trim (level flight, alpha0 ~ 0 in body axes taken as stability axes).
  const double CL0 = mass * kGravity / qS;
  const double CD = d.CD0 + d.CD_induced_factor * CL0 * CL0;
  const double CD_alpha = 2 * d.CD_induced_factor * CL0 * d.CL_alpha + d.CD_alpha_extra;

  // Aerodynamic forces and moments [X Y Z L M N] as linear functions of the state.
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(6, n);
  F(0, StateLayout::u) = -qS * (2 * CD + d.CD_u) / V;
  F(0, StateLayout::w) = qS * (CL0 - CD_alpha) / V;
  F(0, ds) = -qS * d.CD_de;
  F(0, L.thrust) = 1.0;  // thrust along x through the c.g.
  F(2, StateLayout::u) = -qS * (2 * CL0 + d.CL_u) / V;
  F(2, StateLayout::w) = -qS * (d.CL_alpha + CD) * (1 - kappa_r) / V;
  F(2, StateLayout::lift_lag) = -qS * (d.CL_alpha + CD) * kappa_r / V;
  F(2, StateLayout::q) = -qS * d.CL_q * c / (2 * V);
  F(2, ds) = -qS * d.CL_de;
  F(4, StateLayout::u) = qS * c * d.Cm_u / V;
  F(4, StateLayout::w) = qS * c * d.Cm_alpha * (1 - kappa_r) / V;
  F(4, StateLayout::lift_lag) = qS * c * d.Cm_alpha * kappa_r / V;
  F(4, StateLayout::q) = qS * c * d.Cm_q * c / (2 * V);
  F(4, ds) = qS * c * d.Cm_de;
  const double lat[3][6] = {{d.CY_beta, d.CY_p, d.CY_r, d.CY_da, d.CY_dr, 1.0},
                            {d.Cl_beta, d.Cl_p, d.Cl_r, d.Cl_da, d.Cl_dr, b},
                            {d.Cn_beta, d.Cn_p, d.Cn_r, d.Cn_da, d.Cn_dr, b}};
  const int lat_rows[3] = {1, 3, 5};
  for (int k = 0; k < 3; ++k) {
    const double scale = qS * lat[k][5];
    F(lat_rows[k], StateLayout::v) = scale * lat[k][0] / V;
    F(lat_rows[k], StateLayout::p) = scale * lat[k][1] * b / (2 * V);
    F(lat_rows[k], StateLayout::r) = scale * lat[k][2] * b / (2 * V);
    F(lat_rows[k], da) = scale * lat[k][3];
    F(lat_rows[k], dr) = scale * lat[k][4];
  }

  // Mode shapes at panels, control loads and sensors.
  auto shapes_at = [&](const PointOnStructure& p) {
    Eigen::MatrixXd s(6, N);
    for (int i = 0; i < N; ++i)
      s.col(i) = mode_shape_at(modes[static_cast<std::size_t>(i)], cfg.geometry, p);
    return s;
  };

  // Generalised forces Q (N x n) and their direct command part QB (N x m).
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(N, n), QB = Eigen::MatrixXd::Zero(N, kInputCount);
  for (const AeroPanel& panel : cfg.aero_panels) {
    const Eigen::MatrixXd phi = shapes_at(panel.point);
    const Eigen::Vector3d& r = panel.point.position;
    Eigen::RowVectorXd alpha = Eigen::RowVectorXd::Zero(n);
    if (panel.normal_axis == 2) {  // local incidence from the rigid motion at the panel
      alpha(StateLayout::w) += 1.0 / V;
      alpha(StateLayout::q) += -r.x() / V;
      alpha(StateLayout::p) += r.y() / V;
    } else {
      alpha(StateLayout::v) += 1.0 / V;
      alpha(StateLayout::r) += r.x() / V;
      alpha(StateLayout::p) += -r.z() / V;
    }
    Eigen::RowVectorXd flex = Eigen::RowVectorXd::Zero(n);
    for (int i = 0; i < N; ++i) {
      const PanelModal pm = panel_modal(phi.col(i), panel.normal_axis);
      flex(L.eta(i)) += (1 - kappa) * pm.incidence;  // quasi-steady part of the twist
      flex(L.aero_lag(i)) += kappa * pm.incidence;   // Wagner-lagged part
      flex(L.eta_dot(i)) += pm.normal / V;           // plunge velocity
    }
    const double gain = -qbar * panel.area_m2 * panel.lift_slope;  // force along +normal
    const Eigen::RowVectorXd f_all = gain * (alpha + flex), f_flex = gain * flex;
    for (int k = 0; k < N; ++k) {
      Q.row(k) += panel_modal(phi.col(k), panel.normal_axis).normal * f_all;
    }
    // Flexible deflection feeds back into the rigid-body forces and moments.
    Eigen::Vector3d nvec = Eigen::Vector3d::Zero();
    nvec(panel.normal_axis) = 1.0;
    const Eigen::Vector3d mom = r.cross(nvec);
    for (int a = 0; a < 3; ++a) {
      F.row(a) += nvec(a) * f_flex;
      F.row(3 + a) += mom(a) * f_flex;
    }
  }
  for (const ControlLoad& load : cfg.control_loads) {
    const Eigen::MatrixXd phi = shapes_at(load.panel.point);
    const int s = static_cast<int>(load.surface);
    const int pos = L.surface_position(load.surface), rate = L.surface_rate(load.surface);
    const ActuatorConfig& act = cfg.actuators[static_cast<std::size_t>(s)];
    const double wa = act.natural_frequency_rad_s, za = act.damping;
    const double aero =
        -qbar * load.panel.area_m2 * load.panel.lift_slope * load.effectiveness * load.sign;
    const double inertia = -load.unbalance_kg_m * load.sign;  // times surface acceleration
    for (int k = 0; k < N; ++k) {
      const double h = panel_modal(phi.col(k), load.panel.normal_axis).normal;
      Q(k, pos) += h * aero;
      // Surface acceleration = wa^2 (cmd - pos) - 2 za wa rate: the command appears directly.
      Q(k, pos) += h * inertia * (-wa * wa);
      Q(k, rate) += h * inertia * (-2 * za * wa);
      QB(k, s) += h * inertia * wa * wa;
    }
  }

  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, kInputCount);
  // Rigid body (small perturbations about level flight, mean axes).
  A.row(StateLayout::u) = F.row(0) / mass;
  A(StateLayout::u, StateLayout::theta) += -kGravity;
  A.row(StateLayout::v) = F.row(1) / mass;
  A(StateLayout::v, StateLayout::phi) += kGravity;
  A(StateLayout::v, StateLayout::r) += -V;
  A.row(StateLayout::w) = F.row(2) / mass;
  A(StateLayout::w, StateLayout::q) += V;
  Eigen::Matrix3d inertia;
  inertia << cfg.mass.ixx, 0, -cfg.mass.ixz, 0, cfg.mass.iyy, 0, -cfg.mass.ixz, 0, cfg.mass.izz;
  const Eigen::Matrix3d inv_inertia = inertia.inverse();
  const Eigen::MatrixXd omega_dot = inv_inertia * F.bottomRows(3);
  A.row(StateLayout::p) = omega_dot.row(0);
  A.row(StateLayout::q) = omega_dot.row(1);
  A.row(StateLayout::r) = omega_dot.row(2);
  // Cm_alpha_dot: M += qS c Cm_adot (c / 2V) w_dot / V.
  A.row(StateLayout::q) +=
      qS * c * d.Cm_alpha_dot * c / (2 * V * V) / cfg.mass.iyy * A.row(StateLayout::w);
  A(StateLayout::theta, StateLayout::q) = 1.0;
  A(StateLayout::phi, StateLayout::p) = 1.0;
  const double two_v_c = 2 * V / c;
  const double gamma_r = cfg.unsteady.rigid_lift_lag_reduced_frequency * two_v_c;
  A(StateLayout::lift_lag, StateLayout::lift_lag) = -gamma_r;
  A(StateLayout::lift_lag, StateLayout::w) = gamma_r;

  model.modes.resize(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i) {
    const ModeConfig& m = modes[static_cast<std::size_t>(i)].mode;
    const double w = 2 * std::numbers::pi * m.frequency_hz;
    A(L.eta(i), L.eta_dot(i)) = 1.0;
    A.row(L.eta_dot(i)) = Q.row(i) / m.generalized_mass_kg;
    A(L.eta_dot(i), L.eta(i)) += -w * w;
    A(L.eta_dot(i), L.eta_dot(i)) += -2 * m.damping * w;
    B.row(L.eta_dot(i)) = QB.row(i) / m.generalized_mass_kg;
    const double k_lag =
        cfg.unsteady.lag_reduced_frequency_min +
        (N > 1 ? (cfg.unsteady.lag_reduced_frequency_max - cfg.unsteady.lag_reduced_frequency_min) *
                     i / (N - 1)
               : 0.0);
    const double gamma = k_lag * two_v_c;
    A(L.aero_lag(i), L.aero_lag(i)) = -gamma;
    A(L.aero_lag(i), L.eta(i)) = gamma;
    StructuralMode& sm = model.modes[static_cast<std::size_t>(i)];
    sm.label = m.label;
    sm.group = m.group;
    sm.symmetry = m.symmetry;
    sm.nominal_hz = m.frequency_hz;
    sm.nominal_damping = m.damping;
    sm.eta_state = L.eta(i);
    sm.eta_dot_state = L.eta_dot(i);
    sm.lag_state = L.aero_lag(i);
  }
  for (const AeroCoupling& ac : cfg.aero_coupling) {
    A(L.eta_dot(ac.mode_a), L.eta(ac.mode_b)) += ac.coefficient * qbar;
    A(L.eta_dot(ac.mode_b), L.eta(ac.mode_a)) -= ac.coefficient * qbar;
  }
  for (int s = 0; s < kSurfaceCount; ++s) {
    const ActuatorConfig& act = cfg.actuators[static_cast<std::size_t>(s)];
    const int pos = L.first_actuator + 2 * s, rate = pos + 1;
    const double wa = act.natural_frequency_rad_s;
    A(pos, rate) = 1.0;
    A(rate, pos) = -wa * wa;
    A(rate, rate) = -2 * act.damping * wa;
    B(rate, s) = wa * wa;
  }
  A(L.thrust, L.thrust) = -1.0 / cfg.engine.time_constant_s;
  B(L.thrust, 3) = cfg.engine.thrust_per_unit_throttle_n / cfg.engine.time_constant_s;

  // Sensors.
  const int locations = static_cast<int>(cfg.sensors.size());
  const int p = locations * kQuantityCount;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(p, n), D = Eigen::MatrixXd::Zero(p, kInputCount);
  // Gusts: the air moves, so aerodynamic terms see (u - u_g, v - v_g, w - w_g).
  Eigen::MatrixXd G(n, 3);
  G.col(0) = -A.col(StateLayout::u);
  G.col(1) = -A.col(StateLayout::v);
  G.col(2) = -A.col(StateLayout::w);
  Eigen::MatrixXd DG = Eigen::MatrixXd::Zero(p, 3);
  for (int l = 0; l < locations; ++l) {
    const PointOnStructure& pt = cfg.sensors[static_cast<std::size_t>(l)];
    const Eigen::MatrixXd phi = shapes_at(pt);
    const Eigen::Vector3d& r = pt.position;
    Eigen::MatrixXd Vt = Eigen::MatrixXd::Zero(3, n), W = Eigen::MatrixXd::Zero(3, n);
    Vt(0, StateLayout::u) = Vt(1, StateLayout::v) = Vt(2, StateLayout::w) = 1.0;
    // omega x r
    Vt(0, StateLayout::q) += r.z();
    Vt(0, StateLayout::r) += -r.y();
    Vt(1, StateLayout::r) += r.x();
    Vt(1, StateLayout::p) += -r.z();
    Vt(2, StateLayout::p) += r.y();
    Vt(2, StateLayout::q) += -r.x();
    W(0, StateLayout::p) = W(1, StateLayout::q) = W(2, StateLayout::r) = 1.0;
    for (int i = 0; i < N; ++i) {
      Vt.col(L.eta_dot(i)) += phi.block(0, i, 3, 1);
      W.col(L.eta_dot(i)) += phi.block(3, i, 3, 1);
    }
    // Acceleration of the point: d/dt of its body-axis velocity plus omega x V0.
    Eigen::MatrixXd Ca = Vt * A;
    Ca(1, StateLayout::r) += V;
    Ca(2, StateLayout::q) += -V;
    const int row = l * kQuantityCount;
    C.block(row, 0, 3, n) = W;
    C.block(row + 3, 0, 3, n) = Vt;
    C.block(row + 6, 0, 3, n) = Ca;
    D.block(row + 6, 0, 3, kInputCount) = Vt * B;
    DG.block(row + 6, 0, 3, 3) = Vt * G;
    model.shapes.push_back(phi);
    model.locations.push_back(pt.name);
    for (int qi = 0; qi < kQuantityCount; ++qi) {
      SensorChannel ch;
      ch.location = pt.name;
      ch.quantity = kQuantityNames[static_cast<std::size_t>(qi)];
      ch.name = ch.location + "_" + ch.quantity;
      ch.location_index = l;
      ch.quantity_index = qi;
      ch.position = r;
      model.channels.push_back(ch);
    }
  }

  lti::StateSpace& ss = model.continuous;
  ss.A = A;
  ss.B = B;
  ss.C = C;
  ss.D = D;
  ss.Ts = 0.0;
  for (const char* in : kInputNames)
    ss.input_names.emplace_back(in);
  for (const auto& ch : model.channels)
    ss.output_names.push_back(ch.name);
  ss.state_names = {"u", "w", "q", "theta", "v", "p", "r", "phi", "lift_lag"};
  auto two = [](int i) {
    std::ostringstream s;
    s.width(2);
    s.fill('0');
    s << i + 1;
    return s.str();
  };
  for (int i = 0; i < N; ++i) {
    ss.state_names.push_back("eta_" + two(i));
    ss.state_names.push_back("eta_dot_" + two(i));
  }
  for (int i = 0; i < N; ++i)
    ss.state_names.push_back("aero_lag_" + two(i));
  for (int s = 0; s < kSurfaceCount; ++s) {
    const std::string sn = to_string(static_cast<Surface>(s));
    ss.state_names.push_back(sn + "_position");
    ss.state_names.push_back(sn + "_rate");
  }
  ss.state_names.push_back("thrust");
  model.gust_input = G;
  model.gust_feedthrough = DG;
  analyse_poles(model);
  return model;
}

}  // namespace midaas::plant
