#include "components/common/node/health.h"

#include <unistd.h>

#include <array>

namespace mqa {

std::string_view HealthStateName(HealthState state) {
  switch (state) {
    case HealthState::kStarting:
      return "STARTING";
    case HealthState::kOk:
      return "OK";
    case HealthState::kDegraded:
      return "DEGRADED";
    case HealthState::kError:
      return "ERROR";
    case HealthState::kStopping:
      return "STOPPING";
  }
  return "UNKNOWN";
}

namespace {
std::string HostName() {
  std::array<char, 256> buffer{};
  if (gethostname(buffer.data(), buffer.size() - 1) != 0) return "unknown";
  return buffer.data();
}
}  // namespace

HealthMonitor::HealthMonitor(std::string component)
    : component_(std::move(component)),
      host_(HostName()),
      start_(std::chrono::steady_clock::now()) {}

void HealthMonitor::SetState(HealthState state, std::string message) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = state;
  message_ = std::move(message);
}

void HealthMonitor::CountError(const std::string& message) {
  errors_.fetch_add(1, std::memory_order_relaxed);
  std::lock_guard<std::mutex> lock(mutex_);
  message_ = message;
}

HealthReport HealthMonitor::CalcReport() const {
  HealthReport r;
  r.component = component_;
  r.host = host_;
  r.pid = static_cast<int>(getpid());
  r.uptime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  r.messages_in = in_.load();
  r.messages_out = out_.load();
  r.errors = errors_.load();
  std::lock_guard<std::mutex> lock(mutex_);
  r.state = state_;
  r.message = message_;
  return r;
}

}  // namespace mqa
