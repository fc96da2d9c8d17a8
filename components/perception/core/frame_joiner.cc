#include "components/perception/core/frame_joiner.h"

#include <algorithm>
#include <stdexcept>

namespace mqa::perception {

FrameJoiner::FrameJoiner(size_t capacity, bool needs_truth)
    : capacity_(capacity), needs_truth_(needs_truth) {
  if (capacity == 0) throw std::invalid_argument("frame joiner: capacity must be at least 1");
}

template <class T>
void FrameJoiner::Keep(std::deque<std::pair<Key, T>>& buffer, Key key, T value) {
  // Replace an entry of the same key, else append and drop the oldest beyond capacity.
  auto same =
      std::find_if(buffer.begin(), buffer.end(), [&](const auto& e) { return e.first == key; });
  if (same != buffer.end()) buffer.erase(same);
  buffer.emplace_back(std::move(key), std::move(value));
  while (buffer.size() > capacity_) {
    buffer.pop_front();
    ++dropped_;
  }
}

std::optional<JoinedFrame> FrameJoiner::AddFrame(RgbdFrame frame) {
  if (!needs_truth_) return JoinedFrame{std::move(frame), std::nullopt};
  Key key{frame.episode_id, frame.step};
  // Its truth is waiting: join and forget both.
  auto truth =
      std::find_if(truths_.begin(), truths_.end(), [&](const auto& e) { return e.first == key; });
  if (truth != truths_.end()) {
    JoinedFrame joined{std::move(frame), std::move(truth->second)};
    truths_.erase(truth);
    return joined;
  }
  Keep(frames_, std::move(key), std::move(frame));
  return std::nullopt;
}

std::optional<JoinedFrame> FrameJoiner::AddTruth(SimTruth truth) {
  if (!needs_truth_) return std::nullopt;
  Key key{truth.episode_id, truth.step};
  // Its frame is waiting: join and forget both.
  auto frame =
      std::find_if(frames_.begin(), frames_.end(), [&](const auto& e) { return e.first == key; });
  if (frame != frames_.end()) {
    JoinedFrame joined{std::move(frame->second), std::move(truth)};
    frames_.erase(frame);
    return joined;
  }
  Keep(truths_, std::move(key), std::move(truth));
  return std::nullopt;
}

}  // namespace mqa::perception
