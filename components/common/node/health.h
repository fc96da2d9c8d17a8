#pragma once
// Health of a component, as a pure core struct (no DDS): what every node
// reports once a second on rt/mqa/health.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace mqa {

enum class HealthState : uint8_t {
  kStarting = 0,
  kOk = 1,
  kDegraded = 2,
  kError = 3,
  kStopping = 4
};

std::string_view HealthStateName(HealthState state);

struct HealthReport {
  std::string component;
  std::string host;
  int pid = 0;
  HealthState state = HealthState::kStarting;
  std::string message;
  double uptime_s = 0.0;
  uint64_t messages_in = 0;
  uint64_t messages_out = 0;
  uint64_t errors = 0;
};

// Thread-safe counters and state that a node updates from its callbacks.
class HealthMonitor {
 public:
  explicit HealthMonitor(std::string component);

  void SetState(HealthState state, std::string message = "");
  void CountIn() { in_.fetch_add(1, std::memory_order_relaxed); }
  void CountOut() { out_.fetch_add(1, std::memory_order_relaxed); }
  // Counts an error and keeps its message as the latest one.
  void CountError(const std::string& message);

  HealthReport CalcReport() const;

 private:
  const std::string component_;
  const std::string host_;
  const std::chrono::steady_clock::time_point start_;
  std::atomic<uint64_t> in_{0}, out_{0}, errors_{0};
  mutable std::mutex mutex_;
  HealthState state_ = HealthState::kStarting;
  std::string message_;
};

}  // namespace mqa
