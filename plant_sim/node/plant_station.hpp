#pragma once
// The aircraft side of the flight computer's world: plays the three actuator ECUs (applies the
// newest command frame to the simulator's actuator inputs, answers with one feedback frame per
// node and a heartbeat at 10 Hz) and the sensor units (publishes the sensor frame and the pilot's
// stick) over whatever hal endpoints it is given: the loopback links in process, SocketCAN and
// Cyclone DDS in midaas-plant. The clock is the caller's: a real-time node calls publish() and
// advance() on its own timer; a lockstep caller calls advance() when the flight computer's
// command for the step has arrived, so the run is repeatable bit for bit.
//
// It also keeps the truth numbers a flight is judged by (flexible response, tracking error),
// which only the plant can know exactly.

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hal/api/actuator_ecu_bus.hpp"
#include "hal/api/sample_link.hpp"
#include "plant_sim/aircraft/aircraft_config.hpp"
#include "plant_sim/sim/pilot_task.hpp"
#include "plant_sim/sim/scenario.hpp"
#include "platform/core/result.hpp"

namespace midaas::plant::node {

// How the pilot flies the scenario's pitch and roll tracking segments.
//  attitude (default): the segments are attitude targets (axis value x target_per_axis, rad)
//    and the pilot closes the loop on the aircraft's true attitude, stick = gain x error, like
//    the paper's pilots tracking a target bar. Attitude stays bounded; tracking error is the
//    attitude error.
//  open_loop: the segments are the stick itself (axis x stick_per_rad); attitude integrates the
//    commanded rates (a random walk on a rate-command aircraft); tracking error is the body-rate
//    error against stick x rate_per_stick. For identification-like runs only.
enum class PilotModel { attitude, open_loop };

struct StationOptions {
  double throttle_trim = 0.5;  // lever position meaning zero thrust increment (fcs trim)
  PilotModel pilot_model = PilotModel::attitude;
  // attitude pilot: target = axis value x target_per_axis (rad); stick = gain x (target - angle)
  double pitch_target_per_axis = 0.2;  // 0.25 axis amplitude -> 2.9 deg pitch steps
  double roll_target_per_axis = 1.0;   // 0.3 axis amplitude -> 17 deg bank steps
  // Crossover-model gains (stick per rad): attitude bandwidth = gain x rate_per_stick, here
  // 1.5 rad/s in pitch and roll, well inside the SAS rate loops (4.5 and 2.5 rad/s).
  double pitch_stick_per_rad = 5.0;
  double roll_stick_per_rad = 1.5;
  double stick_per_rad = 2.0;  // open-loop pilot and pedal: axis value -> normalised stick
  // Commanded body rate per unit stick (the fcs config's stick_to_rate), for the open-loop
  // pilot's tracking error.
  double roll_rate_per_stick = 1.0;
  double pitch_rate_per_stick = 0.3;
  int heartbeat_every = 25;  // frames between heartbeats (10 Hz at 250 Hz)
  // Divergence bounds of the stability verdict, physical quantities only (states in mixed
  // units such as the thrust in N are never compared with a common number).
  double max_body_rate = 3.0;       // rad/s, |p|, |q|, |r|
  double max_attitude = 1.2;        // rad, |theta|, |phi|: the linear model's validity
  double max_flex_accel = 200.0;    // m/s^2, flexible part of any accelerometer channel
  double max_modal_velocity = 5.0;  // per structural mode, |eta_dot|
};

// An ECU that stops answering at a time (unplugged): no feedback, no heartbeat, and its
// surface holds the last command it applied.
struct EcuOutage {
  Surface surface = Surface::stabilator;
  double time_s = 0.0;
};

// Truth figures of the run so far.
struct FlightTruth {
  std::int64_t frames = 0;
  double flex_accel_rms = 0.0;  // RMS over time and channels of the flexible part of ax/ay/az
  std::vector<double> mode_velocity_rms;  // per structural mode: RMS of eta_dot
  // per structural mode: its share of flex_accel_rms (RMS over time and ax/ay/az channels of
  // the acceleration its own states produce); the squares do not add up to flex_accel_rms^2
  // exactly (cross terms between modes)
  std::vector<double> mode_accel_rms;
  // RMS rigid-body tracking error: attitude pilot (theta_t - theta, phi_t - phi) in rad;
  // open-loop pilot (p_cmd - p, q_cmd - q) in rad/s.
  double tracking_rms = 0.0;
  // Peaks of the physical quantities the stability verdict bounds (StationOptions::max_*).
  double max_body_rate = 0.0;
  double max_attitude = 0.0;
  double max_flex_accel = 0.0;
  double max_modal_velocity = 0.0;
  double max_thrust_n = 0.0;  // |thrust increment|, reported (the auto-throttle's work)
  bool stable = true;         // every peak within its bound, no NaN
  std::string verdict;        // which bound was exceeded, when not stable
  std::uint64_t commands_received = 0;
};

class PlantStation {
 public:
  // The scenario's pilot segments become the stick of the pilot channel (not surface inputs);
  // configuration / condition override the scenario's when not empty.
  static Result<PlantStation> create(const AircraftConfig& aircraft, Scenario scenario,
                                     const std::string& configuration, const std::string& condition,
                                     const StationOptions& options,
                                     std::vector<EcuOutage> outages = {});

  // Publishes the current frame: sensors, pilot stick, feedback of each answering ECU.
  void publish(hal::SensorSink& sensors, hal::PilotSink* pilot, hal::ActuatorEcuBus& ecus,
               std::int64_t now_ns);
  // Drains the bus; true when a new valid command arrived (it becomes the held command).
  bool receive(hal::ActuatorEcuBus& ecus, std::int64_t now_ns);
  // One simulator frame holding the current command; updates the truth figures.
  void advance();

  double time() const { return runner_.simulator().time(); }
  std::int64_t frame() const { return runner_.simulator().step_count(); }
  const Simulator& simulator() const { return runner_.simulator(); }
  const AircraftModel& model() const { return runner_.simulator().model(); }
  const hal::ActuatorCommand& held_command() const { return command_; }
  bool ecu_answering(Surface s) const { return !silent_[static_cast<std::size_t>(s)]; }
  FlightTruth truth() const;
  // Per structural mode: the sum of eta_dot^2 over the frames judged so far (truth().frames of
  // them), for the RMS over any span between two reads.
  const std::vector<double>& mode_velocity_squares() const { return mode_sq_; }
  const hal::PilotCommand& pilot() const { return pilot_cmd_; }

 private:
  PlantStation(ScenarioRunner runner, PilotTask pilot, StationOptions options,
               std::vector<EcuOutage> outages);
  void update_pilot();
  void judge(const Eigen::VectorXd& x, double flex_peak);

  ScenarioRunner runner_;
  PilotTask pilot_;
  StationOptions options_;
  std::vector<EcuOutage> outages_;
  std::array<bool, kSurfaceCount> silent_{};
  hal::ActuatorCommand command_{};
  std::array<double, kSurfaceCount> applied_{};  // per ECU: the command it holds
  hal::SensorSample sample_{};
  hal::PilotCommand pilot_cmd_{};
  std::uint64_t commands_ = 0;
  // Truth accumulators.
  std::vector<int> accel_rows_;
  std::vector<int> flex_states_;  // eta, eta_dot, aero lag of each structural mode, in order
  double flex_sq_ = 0.0;
  std::vector<double> mode_sq_;
  std::vector<double> mode_accel_sq_;
  double track_sq_ = 0.0;
  double target_[2] = {0.0, 0.0};  // attitude pilot: pitch, roll target (rad)
  FlightTruth peaks_;
  std::int64_t frames_ = 0;
};

}  // namespace midaas::plant::node
