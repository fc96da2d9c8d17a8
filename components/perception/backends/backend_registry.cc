#include "components/perception/backends/backend_registry.h"

#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "components/common/torch/torch_threads.h"
#include "components/perception/core/ground_truth_detector.h"
#include "components/perception/learned/learned_detector.h"

namespace mqa::perception {

namespace {

// The learned backend: the model file must exist and load; both errors name it.
std::unique_ptr<Detector> MakeLearned(const DetectorOptions& options) {
  if (options.model_path.empty()) {
    throw std::runtime_error(
        "perception.model: the learned backend needs a model file (none configured)");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(options.model_path, ec)) {
    throw std::runtime_error("perception.model: model file '" + options.model_path +
                             "' not found (train one with `mqa train perception`, or use "
                             "backend: ground-truth)");
  }
  try {
    SetTorchThreads(options.threads);
    auto detector = std::make_unique<LearnedDetector>(options.model_path);
    detector->set_symmetries(options.symmetries);
    return detector;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("perception.model: ") + e.what());
  }
}

struct Registry {
  std::mutex mutex;
  std::vector<std::pair<std::string, DetectorFactory>> backends{
      {std::string(kGroundTruthBackend),
       [](const DetectorOptions&) -> std::unique_ptr<Detector> {
         return std::make_unique<GroundTruthDetector>();
       }},
      {std::string(kLearnedBackend), &MakeLearned},
  };
};

Registry& GetRegistry() {
  static Registry registry;
  return registry;
}

}  // namespace

std::vector<std::string> DetectorBackendNames() {
  Registry& r = GetRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, factory] : r.backends) names.push_back(name);
  return names;
}

void RegisterDetectorBackend(const std::string& name, DetectorFactory factory) {
  if (name.empty()) throw std::invalid_argument("detector backend: empty name");
  if (!factory) throw std::invalid_argument("detector backend '" + name + "': no factory");
  Registry& r = GetRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (auto& [n, f] : r.backends) {
    if (n == name) {
      f = std::move(factory);
      return;
    }
  }
  r.backends.emplace_back(name, std::move(factory));
}

std::unique_ptr<Detector> MakeDetector(const std::string& name, const DetectorOptions& options) {
  // Find the factory under the lock, run it outside (it may be slow).
  DetectorFactory factory;
  std::string known;
  {
    Registry& r = GetRegistry();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& [n, f] : r.backends) {
      if (n == name) factory = f;
      known += (known.empty() ? "" : ", ") + n;
    }
  }
  if (!factory) {
    throw std::invalid_argument("perception.backend: unknown backend '" + name +
                                "' (known: " + known + ")");
  }
  std::unique_ptr<Detector> detector = factory(options);
  if (detector == nullptr) {
    throw std::runtime_error("perception.backend: backend '" + name + "' built no detector");
  }
  return detector;
}

}  // namespace mqa::perception
