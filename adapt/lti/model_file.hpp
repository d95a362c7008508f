#pragma once
// Model files: MATLAB .mat v5/v7 (libmatio) with double matrices A B C D, optional Ts and cell
// arrays of strings input_names / output_names / state_names; or the JSON form documented in
// adapt/lti/README.md. The format is chosen by extension (.mat, .json). Other variables in a
// file are ignored on read.

#include <filesystem>

#include "adapt/lti/activity_model.hpp"
#include "adapt/lti/mat_file.hpp"
#include "adapt/lti/state_space.hpp"
#include "platform/core/result.hpp"

namespace midaas::lti {

Result<StateSpace> read_model(const std::filesystem::path& file);
// With disturbances (non-empty): also Bw, Dw and disturbance_names; with rigid_outputs (columns):
// also rigid_outputs; with an activity model, its declared variables (activity_model.hpp).
Status write_model(const StateSpace& sys, const std::filesystem::path& file,
                   const Disturbances& disturbances = {}, const Eigen::MatrixXd& rigid_outputs = {},
                   const ActivityModel& activity = {});
// The activity variables alone, into a .mat another writer is filling (plant_sim's export).
Status write_activity_model(MatFileWriter& out, const ActivityModel& activity);
// What the surface-activity check needs (activity_model.hpp), checked against `sys` and its
// `disturbances` inputs; nothing declared: an empty model.
Result<ActivityModel> read_activity_model(const std::filesystem::path& file, const StateSpace& sys,
                                          Eigen::Index disturbances);
// The disturbance variables alone, into a .mat another writer is filling (plant_sim's export).
Status write_disturbances(MatFileWriter& out, const Disturbances& disturbances);
// The model's rigid-body output directions (.mat variable / JSON field rigid_outputs, see
// state_space.hpp), checked against `sys`; none declared: p x 0.
Result<Eigen::MatrixXd> read_rigid_outputs(const std::filesystem::path& file,
                                           const StateSpace& sys);
// The model's unmeasured disturbance inputs: .mat variables (JSON fields) Bw, Dw and optional
// disturbance_names, checked against `sys` read from the same file; none declared: empty.
Result<Disturbances> read_disturbances(const std::filesystem::path& file, const StateSpace& sys);

}  // namespace midaas::lti
