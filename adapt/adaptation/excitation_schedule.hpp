#pragma once
// When the adaptation thread asks the loop for identification excitation. The excitation rings
// the structure about as much as a best-safe set damps it (measured with it always on: the
// stores-release flight's resonant response 26 % above the same flight with SAS only), so it runs
// only while the thread needs a window: from the start until a set it designed has passed its
// guard's watch, then again when something asks for a new identification (the flexible response
// grew with no swap to blame, an operator request) or `recheck` samples after it paused. A window
// is informative only when it was excited from end to end, and an asked-for one starts at the ask
// (what asked is a change: data from before it are the old aircraft). Pure logic, per sample.

#include <cstdint>
#include <string>

namespace midaas::adaptation {

class ExcitationSchedule {
 public:
  // recheck_samples 0: after a pause, excitation comes back only when asked.
  ExcitationSchedule(std::uint64_t window_samples, std::uint64_t recheck_samples);

  // Each sample fed: whether excitation was summed into it.
  void sample(bool excited);
  // A set passed its guard's watch: pause, unless a window was asked for meanwhile.
  void trusted();
  // A new identification is wanted, from a window that starts now; the reason becomes the
  // trigger of the cycle on it.
  void ask(std::string reason);
  // A cycle took the window: a reason asked for is spent.
  void window_taken() { reason_.clear(); }

  bool wanted() const { return wanted_; }
  bool informative() const { return excited_run_ >= window_; }
  bool asked() const { return !reason_.empty(); }
  const std::string& reason() const { return reason_; }

 private:
  std::uint64_t window_, recheck_;
  bool wanted_ = true;  // cold start: no window yet
  std::uint64_t excited_run_ = 0, paused_ = 0;
  std::string reason_;
};

}  // namespace midaas::adaptation
