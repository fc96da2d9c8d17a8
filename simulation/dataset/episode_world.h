#pragma once
// The world a dataset episode runs in: a seeded scene that can be settled,
// saved, restored, observed (images + ground truth) and pushed. Implemented by
// SimEpisodeWorld ("sim", the default: simulation/world + render + ground_truth +
// robot/world_push) and ToyWorld ("toy-test", a fast 2.5-D test backend).
// MakeEpisodeWorld (make_episode_world.h) builds one by name.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "components/common/setup/difficulty.h"
#include "simulation/oracle/oracle.h"

namespace mqa::dataset {

using mqa::Difficulty;  // components/common/setup/difficulty.h
using mqa::DifficultyName;
using mqa::ParseDifficulty;

struct Frame {
  cv::Mat rgb;      // CV_8UC3, RGB order, 224 x 224
  cv::Mat depth_m;  // CV_32FC1, metres along the optical axis; 0 = no return
  cv::Mat ids;      // CV_16UC1, instance id, 0 = background
};

class EpisodeWorld : public oracle::OracleEnv {
 public:
  // Builds and settles the scene of `seed`.
  virtual void Reset(uint64_t seed, Difficulty difficulty) = 0;
  virtual void SaveState() = 0;
  virtual void RestoreState() = 0;
  // Images of the latest Observe().
  virtual const Frame& LastFrame() const = 0;
  // Recorded in the manifest ("sim", "toy-test").
  virtual std::string BackendName() const = 0;
};

}  // namespace mqa::dataset
