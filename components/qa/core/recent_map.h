#pragma once
// A map from key to value bounded by arrival: when full, the entry that arrived (or was
// replaced) first is forgotten to make room. The QA node keeps two: the planner's final
// exploration statuses until the question they answer collects them (statuses of questions
// nobody here asked, or a late joiner's replay of kept samples, must not crowd out the one a
// waiting question needs), and the latest scene graph of the episodes updated most recently.
// The order of arrival, not of the keys, says which entry is stale.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "components/common/demand.h"

namespace mqa::qa {

template <class Value>
class RecentMap {
 public:
  explicit RecentMap(std::size_t capacity) : capacity_(capacity) { MQA_DEMAND(capacity > 0); }

  // Stores value under key (replacing and renewing an entry of the same key); when the map is
  // full, the entry that arrived first is forgotten first.
  void Put(const std::string& key, Value value) {
    if (const auto it = entries_.find(key); it != entries_.end()) {
      order_.erase(it->second.first);
      entries_.erase(it);
    }
    // Full: forget the oldest arrival.
    while (entries_.size() >= capacity_) {
      const auto oldest = order_.begin();
      entries_.erase(oldest->second);
      order_.erase(oldest);
    }
    // The entry first, then its place in the order (undone if that fails): the two maps never
    // disagree, not even on an allocation failure.
    const std::uint64_t seq = next_seq_++;
    const auto entry = entries_.emplace(key, std::make_pair(seq, std::move(value))).first;
    try {
      order_.emplace(seq, key);
    } catch (...) {
      entries_.erase(entry);
      throw;
    }
  }

  // Removes and returns the value under key; nullopt when there is none.
  std::optional<Value> Take(const std::string& key) {
    const auto it = entries_.find(key);
    if (it == entries_.end()) return std::nullopt;
    std::optional<Value> value(std::move(it->second.second));
    order_.erase(it->second.first);
    entries_.erase(it);
    return value;
  }

  // The value under key, or nullptr; valid until the next Put, Take or Erase.
  const Value* Find(const std::string& key) const {
    const auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second.second;
  }

  // Forgets the value under key, if any.
  void Erase(const std::string& key) { Take(key); }

  bool Contains(const std::string& key) const { return entries_.count(key) > 0; }
  bool empty() const { return entries_.empty(); }
  std::size_t size() const { return entries_.size(); }
  std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_;
  std::uint64_t next_seq_ = 0;
  std::map<std::uint64_t, std::string> order_;                      // arrival -> key
  std::map<std::string, std::pair<std::uint64_t, Value>> entries_;  // key -> (arrival, value)
};

}  // namespace mqa::qa
