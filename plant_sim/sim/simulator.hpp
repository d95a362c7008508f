#pragma once
// Simulator: the aircraft model advanced by exact zero-order-hold steps at the frame rate
// (default 250 Hz) with internal sub-steps, where the non-linear parts act:
//  - actuator position and rate limits: after every sub-step the actuator states are clamped
//    (the linear model is the unlimited one; with no limit active the result is the exact ZOH
//    solution);
//  - faults: frozen and floating surfaces, sensor dropout / stuck / NaN / bias;
//  - disturbances: band-limited excitation added to the actuator commands, Dryden turbulence,
//    per-channel sensor noise and bias.
// Deterministic: one seed, one std::mt19937_64 stream per purpose, our own normal transform.
// step() never allocates; models for a configuration change are added before the run.
//
// Frame semantics: step(cmd) holds cmd over [t_k, t_k+1] and returns the sensor frame at t_k+1
// (accelerometer feed-through uses the command held at that instant).

#include <Eigen/Dense>

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "plant_sim/aircraft/aircraft_model.hpp"
#include "plant_sim/sim/noise_filters.hpp"
#include "plant_sim/sim/random.hpp"
#include "platform/core/result.hpp"

namespace midaas::plant {

struct Commands {
  std::array<double, kSurfaceCount> surface{};  // stabilator, aileron, rudder (rad)
  double throttle = 0.0;                        // normalised increment
};

struct SensorFrame {
  double time = 0.0;
  std::int64_t step = 0;
  Eigen::VectorXd values;           // p = 81, output order of the model
  std::vector<std::uint8_t> valid;  // 0 while a channel is dropped out
};

struct SurfaceState {
  double position = 0.0, rate = 0.0, command = 0.0;  // rad, rad/s; command as applied
  bool frozen = false, floating = false;
};

struct SimulatorOptions {
  double rate_hz = 250.0;
  int substeps = 4;
  std::uint64_t seed = 1;
  double float_frequency_rad_s = 6.0;  // a floating surface: lightly restrained
  double float_damping = 0.15;
};

struct ExcitationSettings {
  double rms_rad = 0.0;  // per surface; 0 = off
  double bandwidth_hz = 25.0;
  std::array<bool, kSurfaceCount> surfaces{true, true, true};
};

struct TurbulenceSettings {
  double sigma_m_s = 0.0;         // 0 = off
  double scale_length_m = 533.4;  // MIL-F-8785C above 2,000 ft: 1,750 ft
};

// bias: the true value plus a fixed offset (a drifted or mis-calibrated unit, still "valid").
enum class SensorFault { none, dropout, stuck, nan, bias };

class Simulator {
 public:
  static Result<Simulator> create(const AircraftModel& model, const SimulatorOptions& options);

  // Another model with the same layout (a stores configuration, damage); returns its index.
  Result<int> add_model(const AircraftModel& model);
  // Switches the dynamics at the next step; state carries over (same layout). No allocation.
  Status switch_model(int index);
  int model_index() const { return active_; }

  const SensorFrame& step(const Commands& commands);
  void reset();  // zero state, time 0, faults cleared, random streams re-seeded

  // Faults.
  void freeze_surface(Surface s, std::optional<double> position = std::nullopt);
  void float_surface(Surface s);
  void release_surface(Surface s);
  // value: the stuck value (default: the current one) or the bias offset (default 0).
  void set_sensor_fault(int channel, SensorFault fault, std::optional<double> value = std::nullopt);

  // Disturbances and sensor errors (set before the run; they allocate nothing per step).
  Status set_excitation(const ExcitationSettings& settings);     // builds the filters
  void enable_excitation(bool on) { excitation_enabled_ = on; }  // no allocation
  Status set_turbulence(const TurbulenceSettings& settings);
  void set_sensor_noise(const Eigen::VectorXd& sigma, const Eigen::VectorXd& bias);

  // Accessors.
  double time() const { return static_cast<double>(step_) / options_.rate_hz; }
  std::int64_t step_count() const { return step_; }
  double frame_period() const { return 1.0 / options_.rate_hz; }
  const AircraftModel& model() const { return models_[static_cast<std::size_t>(active_)].model; }
  const Eigen::VectorXd& state() const { return x_; }
  void set_state(const Eigen::VectorXd& x) { x_ = x; }
  double modal_displacement(int mode) const { return x_(model().layout.eta(mode)); }
  double modal_velocity(int mode) const { return x_(model().layout.eta_dot(mode)); }
  SurfaceState surface(Surface s) const;
  const Eigen::Vector3d& gust() const { return gust_; }
  const Eigen::Vector4d& applied_input() const { return u_; }  // after faults, excitation, limits
  const SensorFrame& frame() const { return frame_; }

 private:
  struct Discrete {
    AircraftModel model;
    Eigen::MatrixXd Ad, Bd;  // sub-step ZOH of [B | gust input]
    Eigen::MatrixXd C, D, DG;
  };
  Simulator() = default;
  static Result<Discrete> discretise(const AircraftModel& model, double h);
  void apply_surface_modes(Eigen::Vector4d& u) const;
  void clamp_actuators();

  SimulatorOptions options_;
  std::vector<Discrete> models_;
  int active_ = 0;
  std::int64_t step_ = 0;
  Eigen::VectorXd x_, x_next_, y_;
  Eigen::Vector4d u_ = Eigen::Vector4d::Zero();
  Eigen::Matrix<double, 7, 1> w_ = Eigen::Matrix<double, 7, 1>::Zero();
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
  std::array<bool, kSurfaceCount> frozen_{}, floating_{};
  std::array<double, kSurfaceCount> frozen_at_{};
  std::vector<SensorFault> sensor_fault_;
  Eigen::VectorXd fault_value_, noise_sigma_, noise_bias_;  // fault_value_: stuck value or bias
  SensorFrame frame_;
  ExcitationSettings excitation_;
  bool excitation_enabled_ = true;
  TurbulenceSettings turbulence_;
  std::array<DiscreteNoiseFilter, kSurfaceCount> excitation_filters_;
  std::array<DiscreteNoiseFilter, 3> gust_filters_;
  Random rng_excitation_, rng_gust_, rng_noise_;
};

}  // namespace midaas::plant
