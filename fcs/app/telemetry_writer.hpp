#pragma once
// Drains the loop's telemetry ring into a CSV file (and to a consumer) on its own
// (non-real-time) thread, or on demand (lockstep runs). All formatting and I/O happen here, never
// in the loop.

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "fcs/telemetry/telemetry_record.hpp"
#include "platform/core/result.hpp"

namespace midaas::fcs {

// Also sees every record drained (the adaptation thread's window feed), on the writer's thread.
class TelemetryConsumer {
 public:
  virtual ~TelemetryConsumer() = default;
  virtual void consume(const TelemetryRecord& record) = 0;
};

class TelemetryWriter {
 public:
  TelemetryWriter() = default;
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  // Opens the file and writes the header for `sensors` channels.
  Status open(const std::filesystem::path& file, std::size_t sensors);
  // Hands each record drained to `consumer` too (set before start(); null: none).
  void forward_to(TelemetryConsumer* consumer) { forward_ = consumer; }
  // Writes everything in the ring now (the consumer side); returns how many records.
  std::size_t drain(TelemetryRing& ring);
  // Background draining every period_ms until stop(); stop() drains the rest and closes.
  void start(TelemetryRing& ring, int period_ms = 20);
  void stop();
  std::uint64_t written() const { return written_; }

 private:
  void write(const TelemetryRecord& r);
  std::FILE* file_ = nullptr;
  TelemetryConsumer* forward_ = nullptr;
  std::size_t sensors_ = 0;
  std::uint64_t written_ = 0;
  TelemetryRing* ring_ = nullptr;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace midaas::fcs
