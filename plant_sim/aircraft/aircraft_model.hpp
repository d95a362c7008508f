#pragma once
// The assembled linear aeroelastic aircraft: x' = A x + B u, y = C x + D u with named states,
// inputs and outputs, plus what the rest of the product needs to know about it (structural
// modes, rigid-body poles, sensor channel table, where each state lives).
//
// Inputs (this order): stabilator_cmd (collective stabilator, rad), aileron_cmd (differential
// aileron, rad, + rolls right), rudder_cmd (collective rudder, rad, + trailing edge left),
// throttle_cmd (normalised thrust increment).
// Outputs: 9 locations x 9 quantities, "<location>_<quantity>", cg first; quantities
// p q r (rad/s), u v w (m/s), ax ay az (m/s^2), body axes (x fwd, y right, z down).

#include <Eigen/Dense>

#include <array>
#include <complex>
#include <string>
#include <vector>

#include "adapt/lti/activity_model.hpp"
#include "adapt/lti/state_space.hpp"
#include "plant_sim/aircraft/aircraft_config.hpp"
#include "plant_sim/aircraft/mode_shape.hpp"
#include "platform/core/result.hpp"

namespace midaas::plant {

inline constexpr int kInputCount = 4;     // 3 surfaces + throttle
inline constexpr int kQuantityCount = 9;  // p q r u v w ax ay az
inline const std::array<const char*, kQuantityCount> kQuantityNames = {"p", "q",  "r",  "u", "v",
                                                                       "w", "ax", "ay", "az"};
inline const std::array<const char*, kInputCount> kInputNames = {"stabilator_cmd", "aileron_cmd",
                                                                 "rudder_cmd", "throttle_cmd"};

enum class DamagedWing { none, left, right };

struct DamageSpec {
  DamagedWing wing = DamagedWing::none;
  double stiffness_loss = 0.0;  // fraction of the wing's stiffness lost, 0..0.8
};

// Where each state lives in x (fixed layout; n = 9 + 3 * modes + 7).
struct StateLayout {
  static constexpr int u = 0, w = 1, q = 2, theta = 3, v = 4, p = 5, r = 6, phi = 7;
  static constexpr int lift_lag = 8;
  static constexpr int first_mode = 9;  // eta_i at first_mode + 2 i, eta_dot_i next to it
  int mode_count = 0;
  int first_aero_lag = 0;  // one lag state per mode
  int first_actuator = 0;  // position, rate per surface (stabilator, aileron, rudder)
  int thrust = 0;
  int states = 0;

  int eta(int i) const { return first_mode + 2 * i; }
  int eta_dot(int i) const { return first_mode + 2 * i + 1; }
  int aero_lag(int i) const { return first_aero_lag + i; }
  int surface_position(Surface s) const { return first_actuator + 2 * static_cast<int>(s); }
  int surface_rate(Surface s) const { return first_actuator + 2 * static_cast<int>(s) + 1; }
};

struct AirData {
  double altitude_m = 0, mach = 0, speed_of_sound = 0, density = 0, airspeed = 0, qbar = 0;
};

// ISA troposphere (ICAO 1993): T = 288.15 - 0.0065 h, p/p0 = (T/T0)^5.2559.
AirData air_data(double altitude_m, double mach);

struct StructuralMode {
  std::string label, group;
  Symmetry symmetry = Symmetry::symmetric;
  double nominal_hz = 0, nominal_damping = 0;  // in vacuo, this configuration
  std::complex<double> pole;                   // aeroelastic pole (Im > 0) of the assembled A
  double hz = 0, damping = 0;                  // of that pole
  int eta_state = 0, eta_dot_state = 0, lag_state = 0;
};

struct RigidBodyPole {
  std::string name;  // short period, phugoid, dutch roll, roll subsidence, spiral
  std::complex<double> pole;
  double hz = 0, damping = 0;
};

struct SensorChannel {
  std::string name, location, quantity;
  int location_index = 0, quantity_index = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct AircraftModel {
  lti::StateSpace continuous;  // the unlimited linear model (actuators and engine inside)
  std::string aircraft, configuration, condition;
  DamageSpec damage;
  AirData air;
  StateLayout layout;
  std::vector<StructuralMode> modes;       // in config order
  std::vector<RigidBodyPole> rigid_poles;  // identified from eigenvectors
  std::vector<SensorChannel> channels;     // output order
  std::vector<std::string> locations;      // sensor locations in order
  std::array<ActuatorConfig, kSurfaceCount> actuators;
  EngineConfig engine;
  SensorNoiseSpec sensor_noise;
  // Turbulence: gust velocities (u_g, v_g, w_g, m/s, body axes) enter like inputs.
  Eigen::MatrixXd gust_input;        // n x 3
  Eigen::MatrixXd gust_feedthrough;  // p x 3 (accelerometers)
  // Mode shapes at the sensor locations: shapes[l] is 6 x modes ([dx dy dz rx ry rz] per eta).
  std::vector<Eigen::MatrixXd> shapes;

  int output_index(const std::string& name) const;  // -1 when absent
  // The gusts as the model's unmeasured disturbance inputs (gust_u_m_s, gust_v_m_s, gust_w_m_s).
  lti::Disturbances gust_disturbances() const;
  // Output directions of rigid-body motion (p x 12), from the sensor positions alone: a rigid
  // airframe with angular rate w, c.g. velocity v, c.g. acceleration a and angular acceleration
  // w' gives, at a sensor at r, rates w, velocity v + w x r and acceleration a + w' x r (columns
  // w, v, a, w'; the quadratic w x (w x r) vanishes in the linear model).
  Eigen::MatrixXd rigid_body_outputs() const;
  // What the surface-activity check needs (lti/activity_model.hpp): the moderate-turbulence
  // Dryden filter of the flight condition for the three gusts (plant_sim/aircraft/turbulence.hpp),
  // the sensors' noise, and each surface's actuator states with its authority (the smaller of the
  // two position limits, the rate limit); throttle has no actuator state.
  lti::ActivityModel activity_model() const;
};

// Assembles the model. configuration: a name in config.configurations ("" = default);
// condition: a flight condition name ("" = default).
Result<AircraftModel> build_aircraft(const AircraftConfig& config, const std::string& configuration,
                                     const std::string& condition, const DamageSpec& damage = {});

// The modes after a configuration and damage are applied (exposed for tests and tools).
Result<std::vector<ResolvedMode>> resolve_modes(const AircraftConfig& config,
                                                const std::string& configuration,
                                                const DamageSpec& damage);

Result<DamageSpec> parse_damage(const std::string& text);  // "none", "left:0.3", "right:0.25"

}  // namespace midaas::plant
