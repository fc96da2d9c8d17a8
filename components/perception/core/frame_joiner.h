#pragma once
// Joins an RGB-D frame with the simulator's truth of the same (episode, step):
// either may arrive first; a small bounded buffer of each waits for its partner
// (the oldest is dropped when full). Backends without truth get every frame at
// once and truth is ignored. Pure C++, not thread-safe (the node locks).

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <utility>

#include "components/perception/core/detector.h"

namespace mqa::perception {

struct JoinedFrame {
  RgbdFrame frame;
  std::optional<SimTruth> truth;  // set when the joiner needs truth
};

class FrameJoiner {
 public:
  // Throws std::invalid_argument when capacity is 0.
  FrameJoiner(size_t capacity, bool needs_truth);

  // The frame joined with its waiting truth (or alone when no truth is needed);
  // nullopt while its truth has not come. A second frame of the same key
  // replaces the first.
  std::optional<JoinedFrame> AddFrame(RgbdFrame frame);
  // The waiting frame joined with this truth; nullopt while the frame has not come.
  std::optional<JoinedFrame> AddTruth(SimTruth truth);

  size_t pending_frames() const { return frames_.size(); }
  size_t pending_truths() const { return truths_.size(); }
  // Entries pushed out of a full buffer without a partner.
  uint64_t dropped() const { return dropped_; }

 private:
  using Key = std::pair<std::string, int>;  // (episode_id, step)

  template <class T>
  void Keep(std::deque<std::pair<Key, T>>& buffer, Key key, T value);

  size_t capacity_;
  bool needs_truth_;
  std::deque<std::pair<Key, RgbdFrame>> frames_;  // oldest first
  std::deque<std::pair<Key, SimTruth>> truths_;
  uint64_t dropped_ = 0;
};

}  // namespace mqa::perception
