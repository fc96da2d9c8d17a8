#include "simulation/ground_truth/ground_truth.h"

namespace mqa::sim {

const ObjectTruth* FrameTruth::FindObject(int id) const {
  for (const ObjectTruth& object : objects) {
    if (object.id == id) return &object;
  }
  return nullptr;
}

}  // namespace mqa::sim
