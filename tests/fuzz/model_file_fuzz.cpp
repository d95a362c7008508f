// Model files (.mat and .json): read_model and the optional parts read from the same file.
#include "adapt/lti/model_file.hpp"
#include "tests/fuzz/input_targets.hpp"
#include "tests/fuzz/loader_verdict.hpp"
#include "tests/fuzz/scratch_file.hpp"

namespace midaas::test {
namespace {

// A model read keeps state_space.hpp's validate() invariants; so do the optional parts, each
// checked against that model.
std::string check_model_file(const std::filesystem::path& file) {
  const std::string where = file.string();
  auto sys = lti::read_model(file);
  if (!sys)
    return unclear_error(sys.error(), where);
  if (Status s = lti::validate(*sys, where); !s)
    return "read_model gave a model that fails validate: " + s.error().message;
  auto w = lti::read_disturbances(file, *sys);
  if (!w)
    return unclear_error(w.error(), where);
  if (Status s = lti::validate(*w, *sys, where); !w->empty() && !s)
    return "read_disturbances gave disturbances that fail validate: " + s.error().message;
  auto rigid = lti::read_rigid_outputs(file, *sys);
  if (!rigid)
    return unclear_error(rigid.error(), where);
  if (rigid->rows() != sys->C.rows() || !rigid->allFinite())
    return "read_rigid_outputs gave a matrix that is not p x k and finite";
  auto activity = lti::read_activity_model(file, *sys, w->count());
  if (!activity)
    return unclear_error(activity.error(), where);
  if (Status s = lti::validate(*activity, *sys, w->count(), where); !s)
    return "read_activity_model gave a model that fails validate: " + s.error().message;
  return "";
}

}  // namespace

std::string fuzz_model_mat(const std::uint8_t* data, std::size_t size) {
  return without_throwing([&] { return check_model_file(scratch_file("model.mat", data, size)); });
}

std::string fuzz_model_json(const std::uint8_t* data, std::size_t size) {
  return without_throwing([&] { return check_model_file(scratch_file("model.json", data, size)); });
}

}  // namespace midaas::test
