#pragma once
// What the flight computer carries for its designs, read once at start-up (this allocates): the
// ground-validated nominal models of the configurations it may be in, and what the first of them
// lends a model identified in flight, which cannot know it: the gust feed-through Dw, the
// rigid-body output directions, and the names of the surfaces and sensors.

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "adapt/adaptation/adaptation_config.hpp"
#include "adapt/envelope/validation.hpp"
#include "platform/core/result.hpp"

namespace midaas::adaptation {

struct DesignLibrary {
  std::vector<envelope::NominalModel> nominal;
  lti::Disturbances disturbances;  // the first model's (Bw is replaced for each design model)
  Eigen::MatrixXd rigid_outputs;   // sensors x r (r may be 0)
  std::vector<std::string> surface_names;  // the loop's surfaces, in its order
  std::vector<std::string> sensor_names;
  // Structural modes of the first model up to the synthesis target band's top (lightly damped,
  // zeta < 0.3: not actuators): what an identified model must hold, for its default order.
  int modes_in_band = 0;

  // surfaces, sensors: the loop's; each model must have those sensors and name its surface
  // inputs first (the export's stabilator_cmd, aileron_cmd, rudder_cmd, then throttle_cmd).
  static Result<DesignLibrary> load(const AdaptationConfig& config, Eigen::Index surfaces,
                                    Eigen::Index sensors);
};

}  // namespace midaas::adaptation
