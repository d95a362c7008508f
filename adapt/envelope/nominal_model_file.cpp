#include "adapt/envelope/nominal_model_file.hpp"

#include <algorithm>

#include "adapt/lti/discretize.hpp"

namespace midaas::envelope {

Result<lti::StateSpace> read_sensor_donor(const std::string& where, const std::string& file,
                                          const lti::StateSpace& design) {
  const std::string at = where + " " + file;
  auto donor = lti::read_model(file);
  if (!donor.ok())
    return make_error(at, donor.error().message);
  if (donor->outputs() != design.outputs()) {
    return make_error(at, std::to_string(donor->outputs()) + " outputs, the model has " +
                              std::to_string(design.outputs()));
  }
  const auto& a = donor->output_names;
  const auto& b = design.output_names;
  if (!a.empty() && !b.empty()) {
    const auto [da, db] = std::mismatch(a.begin(), a.end(), b.begin());
    if (da != a.end()) {
      return make_error(at, "output " + std::to_string(da - a.begin() + 1) + " is '" + *da +
                                "' there and '" + *db + "' in the model");
    }
  }
  return donor;
}

Result<NominalModel> read_nominal_model(const std::string& where, const std::string& file,
                                        const lti::StateSpace& design) {
  const std::string at = where + " " + file;
  auto sys = read_sensor_donor(where, file, design);
  if (!sys.ok())
    return sys.error();
  NominalModel n;
  n.label = file;
  n.sys = std::move(sys).value();
  auto w = lti::read_disturbances(file, n.sys);
  if (!w.ok())
    return w.error();
  n.disturbances = std::move(w).value();
  auto a = lti::read_activity_model(file, n.sys, n.disturbances.count());
  if (!a.ok())
    return a.error();
  n.activity = std::move(a).value();
  if (!n.sys.is_discrete())
    return n;
  auto cont = lti::d2c(lti::with_disturbance_inputs(n.sys, n.disturbances));
  if (!cont.ok())
    return make_error(at, "discrete model has no continuous equivalent: " + cont.error().message);
  const Eigen::Index m = n.sys.inputs();
  n.sys = std::move(cont).value();
  if (auto s = lti::split_disturbance_inputs(n.sys, m, n.disturbances); !s)
    return make_error(at, s.error().message);
  return n;
}

Result<lti::Disturbances> borrowed_disturbances(const std::string& where,
                                                const lti::Disturbances& w,
                                                const lti::StateSpace& design) {
  if (w.empty())
    return make_error(where, "declares no disturbance inputs (Bw, Dw)");
  lti::Disturbances out = w;
  out.Bw = Eigen::MatrixXd::Zero(design.states(), w.count());
  return out;
}

}  // namespace midaas::envelope
