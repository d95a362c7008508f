#pragma once
// What the adaptation thread runs off the loop's path, on its own thread: a cycle on a window,
// or a redesign on the model it holds. The flight computer's runner is the library's
// (LibraryCycleRunner, adaptation_cycle.hpp); with another, the thread's scheduling, hand-over
// and guard are tested -- under ThreadSanitizer too -- without the numerics.

#include <cstdint>
#include <optional>

#include "adapt/adaptation/cycle_report.hpp"
#include "adapt/adaptation/loop_data_window.hpp"

namespace midaas::adaptation {

class CycleRunner {
 public:
  virtual ~CycleRunner() = default;
  // `lost`: surfaces not to use (bit i: surface i); Ts: the loop period. On adopt, `set` holds
  // the gains (version left to the caller) and `model` the identified model.
  virtual CycleReport cycle(const WindowSnapshot& window, double Ts, std::uint32_t lost,
                            PublishedSet& set, std::optional<IdentifiedModel>& model) = 0;
  // The synthesis again on `model` without the surfaces in `lost`.
  virtual CycleReport redesign(const IdentifiedModel& model, std::uint32_t lost,
                               PublishedSet& set) = 0;
};

}  // namespace midaas::adaptation
