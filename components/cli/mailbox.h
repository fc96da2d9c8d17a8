#pragma once
// Mailbox<T>: a DDS callback puts the one reply a command waits for (the answer
// to its question, the result of its push, the first scene graph); the command
// waits for it with a timeout.

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>

namespace mqa::cli {

template <class T>
class Mailbox {
 public:
  // Keeps the first value put; later ones are ignored.
  void Put(const T& value) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (value_) return;
    value_ = value;
    cv_.notify_all();
  }
  // The value, or nothing after timeout_s.
  std::optional<T> WaitFor(double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                 [&] { return value_.has_value(); });
    return value_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<T> value_;
};

}  // namespace mqa::cli
