#pragma once
// AircraftConfig: every number of the aeroelastic aircraft model, read from a JSON file
// (plant_sim/config/fa18c.json; the fields and their sources are in plant_sim/docs/fa18c_model.md).

#include <Eigen/Dense>

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "platform/core/result.hpp"

namespace midaas::plant {

enum class Element { fuselage, wing, stabilator, fin };
enum class Symmetry { symmetric, antisymmetric };
enum class Surface { stabilator = 0, aileron = 1, rudder = 2 };
inline constexpr int kSurfaceCount = 3;

const char* to_string(Element e);
const char* to_string(Symmetry s);
const char* to_string(Surface s);
bool surface_from_name(const std::string& name, Surface& out);  // "stabilator", ...

struct MassProperties {
  double mass_kg = 0, ixx = 0, iyy = 0, izz = 0, ixz = 0;  // kg, kg m^2 (body axes)
};

struct ReferenceGeometry {
  double wing_area_m2 = 0, mean_chord_m = 0, span_m = 0;
};

// Non-dimensional stability and control derivatives (per rad; rates made non-dimensional with
// c/2V longitudinally and b/2V laterally).
struct Derivatives {
  double CD0 = 0, CD_induced_factor = 0, CD_u = 0, CD_alpha_extra = 0;
  double CL_alpha = 0, CL_q = 0, CL_u = 0;
  double Cm_alpha = 0, Cm_alpha_dot = 0, Cm_q = 0, Cm_u = 0;
  double CL_de = 0, CD_de = 0, Cm_de = 0;
  double CY_beta = 0, CY_p = 0, CY_r = 0, Cl_beta = 0, Cl_p = 0, Cl_r = 0, Cn_beta = 0, Cn_p = 0,
         Cn_r = 0;
  double CY_da = 0, Cl_da = 0, Cn_da = 0, CY_dr = 0, Cl_dr = 0, Cn_dr = 0;
};

struct UnsteadyAero {
  double wagner_fraction = 0.5;          // share of the circulatory flex load that lags
  double lag_reduced_frequency_min = 1;  // lag roots gamma_i = k_i 2V/c, k spread min..max
  double lag_reduced_frequency_max = 3;
  double rigid_lift_lag_fraction = 0.2;  // share of Z_w, M_w that lags
  double rigid_lift_lag_reduced_frequency = 0.8;
};

struct ActuatorConfig {
  double natural_frequency_rad_s = 0, damping = 0;
  double position_min_rad = 0, position_max_rad = 0, rate_limit_rad_s = 0;
};

// The installed sensors' white noise: RMS per sample at their sample rate, by quantity (optional
// in the config; all zero when absent).
struct SensorNoiseSpec {
  double rate_rad_s = 0, velocity_m_s = 0, accel_m_s2 = 0, sample_rate_hz = 0;
};

struct EngineConfig {
  double time_constant_s = 1.0, thrust_per_unit_throttle_n = 0;
};

struct ElementGeometry {
  double fuselage_half_length_m = 0;
  double wing_root_y = 0, wing_tip_y = 0, wing_ea_x_root = 0, wing_ea_sweep = 0, wing_z = 0;
  double stab_root_y = 0, stab_tip_y = 0, stab_ea_x_root = 0, stab_ea_sweep = 0, stab_z = 0;
  double fin_root_y = 0, fin_root_z = 0, fin_height = 0, fin_ea_x = 0;
};

struct PointOnStructure {
  std::string name;
  Element element = Element::fuselage;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // body axes, m, origin at the c.g.
};

struct AeroPanel {
  PointOnStructure point;
  int normal_axis = 2;  // 1 = y (fins), 2 = z (wing, stabilator)
  double area_m2 = 0, lift_slope = 0;
};

struct ControlLoad {
  Surface surface = Surface::stabilator;
  AeroPanel panel;
  double effectiveness = 1.0, sign = 1.0, unbalance_kg_m = 0.0;
};

struct FlightCondition {
  std::string name, description;
  double altitude_m = 0, mach = 0;
};

enum class ShapeKind { bending, torsion, vertical, lateral };

struct ShapeComponent {
  Element element = Element::wing;
  ShapeKind kind = ShapeKind::bending;
  int order = 1;      // 1..3
  double node = 0.0;  // nodal position parameter (fraction of the element), see mode_shape.hpp
  double amplitude = 0.0;
};

struct ModeConfig {
  std::string label, group;
  Symmetry symmetry = Symmetry::symmetric;
  double frequency_hz = 0, damping = 0, generalized_mass_kg = 0;
  std::vector<ShapeComponent> shape;
};

// How a stores configuration differs from the modes as listed (which are full stores).
struct StoresConfiguration {
  std::string name, description;
  std::map<std::string, double> frequency_ratio;  // by mode group
  std::map<std::string, double> damping_ratio;    // by mode group
  // group -> element -> {left, right} factor on that element's shape components
  std::map<std::string, std::map<std::string, std::array<double, 2>>> amplitude_factor;
  std::map<std::string, double> node_shift;  // by group, added to every node parameter
};

// A circulatory (non-symmetric) aerodynamic stiffness between two modes, proportional to qbar:
// the coalescence (flutter) mechanism the strip panels alone do not produce.
struct AeroCoupling {
  int mode_a = 0, mode_b = 0;  // indices into modes
  double coefficient = 0.0;    // 1 / (Pa s^2), on mass-normalised modal accelerations
};

struct DamageConfig {
  std::map<std::string, double> wing_energy_share;  // by mode group
};

struct AircraftConfig {
  std::string name, source_file;
  MassProperties mass;
  ReferenceGeometry reference;
  Derivatives derivatives;
  UnsteadyAero unsteady;
  std::array<ActuatorConfig, kSurfaceCount> actuators;
  EngineConfig engine;
  SensorNoiseSpec sensor_noise;
  ElementGeometry geometry;
  std::vector<PointOnStructure> sensors;
  std::vector<AeroPanel> aero_panels;
  std::vector<ControlLoad> control_loads;
  std::vector<FlightCondition> conditions;
  std::string default_condition, default_configuration;
  std::vector<ModeConfig> modes;
  std::vector<AeroCoupling> aero_coupling;
  std::vector<StoresConfiguration> configurations;
  DamageConfig damage;

  const FlightCondition* condition(const std::string& name) const;
  const StoresConfiguration* configuration(const std::string& name) const;
};

// Parses and validates; errors read "<file>: <field>: <what is wrong>".
Result<AircraftConfig> parse_aircraft_config(const std::string& json_text,
                                             const std::string& source_name);
Result<AircraftConfig> load_aircraft_config(const std::filesystem::path& file);

// Where `--aircraft NAME` finds NAME.json: $MIDAAS_PLANT_CONFIG_DIR, else the source tree.
std::filesystem::path aircraft_config_path(const std::string& aircraft);

}  // namespace midaas::plant
