#pragma once
// One adaptation cycle, stage by stage, each timed: the window's data checked -> SSID (the
// excitation as instruments, the healthy surfaces' commands as inputs) -> continuous model and
// its structural modes -> MIDAAS synthesis inside the safety envelope, judged on the identified
// model and every nominal model of the library -> the identified model's agreement with the
// window -> a set to publish, or the reason there is none. A redesign (a surface flagged) reuses
// the last identified model without the surfaces that were lost. Runs on the adaptation thread:
// it allocates freely and never touches the loop.

#include <cstdint>
#include <optional>
#include <utility>

#include "adapt/adaptation/adaptation_config.hpp"
#include "adapt/adaptation/cycle_report.hpp"
#include "adapt/adaptation/cycle_runner.hpp"
#include "adapt/adaptation/design_library.hpp"
#include "adapt/adaptation/loop_data_window.hpp"

namespace midaas::adaptation {

// `lost`: surfaces not to use (bit i: surface i). Ts: the loop period. On adopt, `set` holds the
// gains (version left to the caller) and `model` the identified model.
CycleReport run_cycle(const WindowSnapshot& window, double Ts, std::uint32_t lost,
                      const DesignLibrary& library, const AdaptationConfig& config,
                      PublishedSet& set, std::optional<IdentifiedModel>& model);

// The synthesis again on `model` without the surfaces in `lost` (nothing identified anew).
CycleReport redesign(const IdentifiedModel& model, std::uint32_t lost, const DesignLibrary& library,
                     const AdaptationConfig& config, PublishedSet& set);

// The flight computer's runner: both on `library`, with `config`.
class LibraryCycleRunner final : public CycleRunner {
 public:
  LibraryCycleRunner(DesignLibrary library, AdaptationConfig config)
      : library_(std::move(library)), config_(std::move(config)) {}
  CycleReport cycle(const WindowSnapshot& window, double Ts, std::uint32_t lost, PublishedSet& set,
                    std::optional<IdentifiedModel>& model) override {
    return run_cycle(window, Ts, lost, library_, config_, set, model);
  }
  CycleReport redesign(const IdentifiedModel& model, std::uint32_t lost,
                       PublishedSet& set) override {
    return adaptation::redesign(model, lost, library_, config_, set);
  }

 private:
  DesignLibrary library_;
  AdaptationConfig config_;
};

}  // namespace midaas::adaptation
