#pragma once
// Gain-set files: G (m x p, variable `G`) in a .mat file, and beside it (same path, .json) the
// channel names, per-mode K_i, L_i, rho, damping and the `valid` flag with the verdict's checks,
// and the synthesis notes. Only a validated gain set may be written with valid = true.

#include <filesystem>

#include <nlohmann/json_fwd.hpp>

#include "adapt/synthesis/design/synthesize.hpp"
#include "adapt/synthesis/verdict/verdict.hpp"
#include "platform/core/result.hpp"

namespace midaas::synthesis {

nlohmann::json gain_set_to_json(const GainSet& gains, const Verdict& verdict);

// Writes file (.mat) and file with extension .json. Refuses (error) when the verdict is not
// valid: a gain file on disk always claims a valid set.
Status write_gain_set(const std::filesystem::path& file, const GainSet& gains,
                      const Verdict& verdict);

}  // namespace midaas::synthesis
