#include "adapt/adaptation/design_library.hpp"

#include "adapt/envelope/nominal_model_file.hpp"
#include "adapt/lti/modal.hpp"
#include "adapt/lti/model_file.hpp"

namespace midaas::adaptation {

Result<DesignLibrary> DesignLibrary::load(const AdaptationConfig& config, Eigen::Index surfaces,
                                          Eigen::Index sensors) {
  const std::string where = "adaptation nominal_models";
  DesignLibrary lib;
  if (config.nominal_models.empty())
    return make_error(where, "no nominal model given");
  const std::string first = config.nominal_models.front().string();
  auto reference = lti::read_model(first);
  if (!reference.ok())
    return make_error(where, reference.error().message);
  if (reference->outputs() != sensors) {
    return make_error(where + " " + first, std::to_string(reference->outputs()) +
                                               " outputs, the loop has " + std::to_string(sensors) +
                                               " sensors");
  }
  if (reference->inputs() < surfaces ||
      reference->input_names.size() != static_cast<std::size_t>(reference->inputs())) {
    return make_error(where + " " + first,
                      "must name its inputs, the " + std::to_string(surfaces) + " surfaces first");
  }
  for (const auto& file : config.nominal_models) {
    auto n = envelope::read_nominal_model(where, file.string(), reference.value());
    if (!n.ok())
      return n.error();
    lib.nominal.push_back(std::move(n).value());
  }
  lib.disturbances = lib.nominal.front().disturbances;
  auto r = lti::read_rigid_outputs(first, reference.value());
  if (!r.ok())
    return make_error(where, r.error().message);
  lib.rigid_outputs = std::move(r).value();
  lib.surface_names.assign(reference->input_names.begin(),
                           reference->input_names.begin() + surfaces);
  lib.sensor_names = reference->output_names;
  for (const lti::ModeRow& row : lti::modal_table(lib.nominal.front().sys)) {
    if (row.mode_class == lti::ModeClass::structural && row.damping < 0.3 &&
        row.frequency_hz <= config.synthesis.targets.band_max_hz)
      ++lib.modes_in_band;
  }
  return lib;
}

}  // namespace midaas::adaptation
