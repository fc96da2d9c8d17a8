#pragma once
// A single worker thread that runs posted jobs in order. Nodes post the work a
// DDS callback asks for (physics, planning, TCP) here, so listener threads stay
// quick and a slow job never blocks discovery. Jobs must not throw (the queue
// catches and reports, the thread lives on).

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "components/common/log/log.h"

namespace mqa {

class WorkQueue {
 public:
  WorkQueue() : thread_([this] { Loop(); }) {}
  ~WorkQueue() { Stop(); }

  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  void Post(std::function<void()> job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) return;
      jobs_.push_back(std::move(job));
    }
    cv_.notify_one();
  }

  size_t pending() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return jobs_.size() + (running_ ? 1 : 0);
  }

  // Finishes the running job, drops the rest, joins.
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_ && !thread_.joinable()) return;
      stopping_ = true;
      jobs_.clear();
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      cv_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (stopping_) return;
      std::function<void()> job = std::move(jobs_.front());
      jobs_.pop_front();
      running_ = true;
      lock.unlock();
      try {
        job();
      } catch (const std::exception& e) {
        Log().error("job failed: {}", e.what());
      } catch (...) {
        Log().error("job failed");
      }
      lock.lock();
      running_ = false;
    }
  }

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  bool running_ = false;
  std::thread thread_;
};

}  // namespace mqa
