#pragma once
// Detector backends by name, as chosen by `perception.backend` in
// deploy/perception.yaml:
//   ground-truth  GroundTruthDetector (needs the sim's truth topic)
//   learned       the trained RGB-D instance segmenter (learned/learned_detector.h);
//                 needs `perception.model`: MakeDetector refuses a missing or
//                 unloadable model at start-up with an error naming the file.
// A new backend adds a row to the table in backend_registry.cc (or registers
// itself with RegisterDetectorBackend) and implements Detector (detector.h).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "components/perception/core/detector.h"

namespace mqa::perception {

inline constexpr std::string_view kLearnedBackend = "learned";

struct DetectorOptions {
  std::string model_path;  // learned backends: the weights file (absolute or as given)
  int threads = 1;         // learned backends: torch intra-op threads (set explicitly)
  int symmetries = 0;      // learned: test-time views averaged, 1, 2, 4 or 8 (0: the model's)
};

using DetectorFactory = std::function<std::unique_ptr<Detector>(const DetectorOptions&)>;

// The registered names, in registration order ("ground-truth", "learned", ...).
std::vector<std::string> DetectorBackendNames();

// Adds (or replaces) a backend. Throws std::invalid_argument for an empty name
// or factory.
void RegisterDetectorBackend(const std::string& name, DetectorFactory factory);

// Builds the backend `name`. Throws std::invalid_argument for an unknown name
// (listing the known ones) and std::runtime_error when the backend cannot start
// (e.g. its model file is missing; the message names the file).
std::unique_ptr<Detector> MakeDetector(const std::string& name, const DetectorOptions& options);

}  // namespace mqa::perception
