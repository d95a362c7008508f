#include "adapt/lti/activity_model.hpp"

#include <cmath>
#include <string>

namespace midaas::lti {
namespace {

std::string dims(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

Status shaped(const char* name, const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols,
              const std::string& where) {
  if (m.rows() != rows || m.cols() != cols) {
    return make_error(where, std::string(name) + " is " + dims(m) + ", expected " +
                                 std::to_string(rows) + "x" + std::to_string(cols));
  }
  if (!m.allFinite())
    return make_error(where, std::string(name) + " has NaN or Inf entries");
  return {};
}

}  // namespace

Eigen::VectorXd ActivityModel::noise_intensity(Eigen::Index outputs) const {
  if (sensor_noise.size() == 0 || !(sensor_noise_rate_hz > 0.0))
    return Eigen::VectorXd::Zero(outputs);
  return sensor_noise.array().square() / sensor_noise_rate_hz;
}

Status validate(const ActivityModel& a, const StateSpace& sys, Eigen::Index disturbances,
                const std::string& where) {
  const ShapingFilter& f = a.disturbance_filter;
  if (!f.empty()) {
    if (disturbances == 0)
      return make_error(where, "disturbance_filter declared, but the model has no Bw/Dw inputs");
    const Eigen::Index nf = f.A.rows(), r = f.B.cols();
    if (Status s = shaped("disturbance_filter_A", f.A, nf, nf, where); !s)
      return s;
    if (Status s = shaped("disturbance_filter_B", f.B, nf, r, where); !s)
      return s;
    if (Status s = shaped("disturbance_filter_C", f.C, disturbances, nf, where); !s)
      return s;
    if (Status s = shaped("disturbance_filter_D", f.D, disturbances, r, where); !s)
      return s;
    if (nf > 0 && (f.A.eigenvalues().real().array() >= 0.0).any())
      return make_error(where, "disturbance_filter_A is not stable (stationary noise needs it)");
  }
  if (a.sensor_noise.size() > 0) {
    if (a.sensor_noise.size() != sys.outputs()) {
      return make_error(where, "sensor_noise has " + std::to_string(a.sensor_noise.size()) +
                                   " entries, the model " + std::to_string(sys.outputs()) +
                                   " outputs");
    }
    if (!a.sensor_noise.allFinite() || (a.sensor_noise.array() < 0.0).any())
      return make_error(where, "sensor_noise needs finite, non-negative entries");
    if (!(a.sensor_noise_rate_hz > 0.0) || !std::isfinite(a.sensor_noise_rate_hz))
      return make_error(where, "sensor_noise needs a positive sensor_noise_rate_hz");
  }
  if (a.has_actuators() || a.actuator_limits.rows() > 0) {
    const Eigen::Index m = sys.inputs();
    if (a.actuator_states.rows() != m || a.actuator_states.cols() != 2)
      return make_error(where, "actuator_states must be " + std::to_string(m) + "x2");
    if (Status s = shaped("actuator_limits", a.actuator_limits, m, 2, where); !s)
      return s;
    for (Eigen::Index k = 0; k < m; ++k) {
      const bool none = a.actuator_states(k, 0) == -1 && a.actuator_states(k, 1) == -1;
      if (none)
        continue;
      if (a.actuator_states(k, 0) == a.actuator_states(k, 1)) {
        return make_error(where, "actuator_states row " + std::to_string(k + 1) +
                                     " names one state for both deflection and rate");
      }
      for (int j = 0; j < 2; ++j) {
        if (a.actuator_states(k, j) < 0 || a.actuator_states(k, j) >= sys.states()) {
          return make_error(where, "actuator_states row " + std::to_string(k + 1) +
                                       " names a state outside 1.." + std::to_string(sys.states()));
        }
        if (!(a.actuator_limits(k, j) > 0.0)) {
          return make_error(where, "actuator_limits row " + std::to_string(k + 1) +
                                       " needs positive position and rate authority");
        }
      }
    }
  }
  return {};
}

}  // namespace midaas::lti
