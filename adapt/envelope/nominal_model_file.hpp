#pragma once
// Reading the models a design borrows from or is judged on: a nominal model over the same sensors
// as the design model (the aircraft's export for a model identified in flight, which cannot know
// its gusts, its rigid-body output directions or its structural modes outside the record's band).
// Every error starts with `where` (the option or config key and the file).

#include <string>

#include "adapt/envelope/validation.hpp"
#include "adapt/lti/model_file.hpp"
#include "adapt/lti/state_space.hpp"
#include "platform/core/result.hpp"

namespace midaas::envelope {

// The model in `file`, which must have the design model's outputs (their count, and their names
// when both name them).
Result<lti::StateSpace> read_sensor_donor(const std::string& where, const std::string& file,
                                          const lti::StateSpace& design);

// `file` as a nominal model the envelope is judged on (envelope_on), with its disturbances and
// activity declarations; a discrete one is converted (its disturbances with its inputs).
Result<NominalModel> read_nominal_model(const std::string& where, const std::string& file,
                                        const lti::StateSpace& design);

// The disturbance feed-through Dw a donor model declares (`w`, read with its own states), for a
// design model in other state coordinates: only Dw enters the synthesis, so Bw is replaced by
// zeros of the design's states. Error (naming `where`) when it declares none.
Result<lti::Disturbances> borrowed_disturbances(const std::string& where,
                                                const lti::Disturbances& w,
                                                const lti::StateSpace& design);

}  // namespace midaas::envelope
