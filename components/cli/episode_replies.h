#pragma once
// The replies a command that drives episodes over DDS waits for: an episode's settled status
// (or error), its step-0 scene graph, and answers by question id. Filled from the DDS
// callbacks, waited on by the command; one lock, one condition variable.

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "mqa/msg/AnswerPubSubTypes.h"

namespace mqa::cli {

class EpisodeReplies {
 public:
  void Settled(const std::string& episode, bool ok) {
    std::lock_guard<std::mutex> lock(mutex_);
    settled_.emplace(episode, ok);
    cv_.notify_all();
  }
  void Graph(const std::string& episode, uint32_t step) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (step == 0) ready_[episode] = true;
    cv_.notify_all();
  }
  void Answer(const mqa::msg::Answer& a) {
    std::lock_guard<std::mutex> lock(mutex_);
    answers_.emplace(a.question_id(), a);
    cv_.notify_all();
  }
  std::optional<bool> WaitSettled(const std::string& episode, double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                 [&] { return settled_.count(episode) > 0; });
    const auto it = settled_.find(episode);
    return it == settled_.end() ? std::nullopt : std::optional<bool>(it->second);
  }
  bool WaitReady(const std::string& episode, double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                        [&] { return ready_.count(episode) > 0; });
  }
  std::optional<mqa::msg::Answer> WaitAnswer(const std::string& question_id, double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                 [&] { return answers_.count(question_id) > 0; });
    const auto it = answers_.find(question_id);
    return it == answers_.end() ? std::nullopt : std::optional<mqa::msg::Answer>(it->second);
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, bool> settled_;
  std::map<std::string, bool> ready_;
  std::map<std::string, mqa::msg::Answer> answers_;
};

}  // namespace mqa::cli
