#pragma once
// A sensor sink that loses the next samples on their way, as DDS loses a sample on the network:
// the publisher cannot tell, and the reader keeps the newest sample it did get.

#include <cstdint>

#include "hal/api/sample_link.hpp"

namespace midaas::campaign {

class LossySensorSink final : public hal::SensorSink {
 public:
  explicit LossySensorSink(hal::SensorSink& inner) : inner_(inner) {}

  void lose(std::uint32_t samples) { to_lose_ = samples; }
  std::uint64_t lost() const { return lost_; }

  bool publish(const hal::SensorSample& sample) override {
    if (to_lose_ == 0)
      return inner_.publish(sample);
    --to_lose_;
    ++lost_;
    return true;
  }
  hal::LinkStatistics stats() const override { return inner_.stats(); }

 private:
  hal::SensorSink& inner_;
  std::uint32_t to_lose_ = 0;
  std::uint64_t lost_ = 0;
};

}  // namespace midaas::campaign
