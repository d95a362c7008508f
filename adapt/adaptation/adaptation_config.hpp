#pragma once
// Every number of the adaptation thread a user tunes, from one JSON file (documented defaults:
// fcs/config/adaptation.json). Paths of the nominal library are relative to the file.

#include <filesystem>
#include <string>
#include <vector>

#include "adapt/ssid/identify_options.hpp"
#include "adapt/synthesis/design/synthesis_options.hpp"
#include "platform/core/result.hpp"

namespace midaas::adaptation {

struct GuardConfig {
  double block_s = 1.0;   // flexible-response blocks the guard compares
  double growth = 1.5;    // a block above growth x the level before the swap counts
  int blocks = 2;         // consecutive such blocks: roll back
  double settle_s = 2.0;  // after a swap, before the guard judges (the fade)
  // How long after settling growth is blamed on the swap: a set that destabilises a mode shows
  // within a few of its periods; later growth is the aircraft changing, which asks for a cycle.
  double watch_s = 5.0;
};

struct AdaptationConfig {
  double window_s = 20.0;  // identification window at the loop rate
  // Ground-validated nominal models of the configurations the aircraft may be in: every set is
  // judged on each (the whole envelope); the first also lends the design its gusts (Dw), its
  // rigid-body output directions and the sensor and input names. At least one.
  std::vector<std::filesystem::path> nominal_models;
  ssid::IdentifyOptions identify;
  synthesis::SynthesisOptions synthesis;
  // The output blends' fit tolerance on an identified model (synthesis.blend_fit_tolerance, when
  // that is not set): the relative singular value below which a fit direction is dropped.
  double identified_fit_tolerance = 1e-2;
  // Excitation per surface while the thread wants a window (excitation_schedule.hpp), within the
  // loop's excitation budget; 0: none, the windows are the aircraft's own motion.
  double excitation_rms_rad = 0.01;
  // Once a set is trusted the excitation pauses (it rings the structure); it comes back for a
  // window this long after, to check the aircraft has not changed (0: only when asked for).
  double excitation_recheck_s = 60.0;
  // The identified model must explain the window: mean VAF over the sensors, percent.
  double min_mean_vaf_percent = 50.0;
  GuardConfig guard;
};

Result<AdaptationConfig> load_adaptation_config(const std::filesystem::path& file);

}  // namespace midaas::adaptation
