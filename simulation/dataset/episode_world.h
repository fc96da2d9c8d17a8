#pragma once
// The world a dataset episode runs in: a seeded scene that can be settled,
// saved, restored, observed (images + ground truth) and pushed. Implemented by
// ToyWorld (a fast 2.5-D stand-in, for tests and until the Simbody world is
// wired in) and, later, by an adapter over simulation/world + render +
// ground_truth + robot/sim_push.

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "simulation/oracle/oracle.h"

namespace mqa::dataset {

enum class Difficulty { kEasy, kHard };
std::string_view DifficultyName(Difficulty d);
// Throws std::invalid_argument naming the value.
Difficulty ParseDifficulty(std::string_view name);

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
  // Recorded in the manifest ("toy", "sim").
  virtual std::string BackendName() const = 0;
};

// "toy" (always); "sim" once the Simbody world is linked in. Throws
// std::invalid_argument for an unknown or unavailable backend.
std::unique_ptr<EpisodeWorld> MakeEpisodeWorld(std::string_view backend,
                                               const std::vector<std::string>& categories);

}  // namespace mqa::dataset
