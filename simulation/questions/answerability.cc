#include "simulation/questions/answerability.h"

#include <algorithm>

namespace mqa::questions {

std::vector<int> SeenInFrame(const sim::FrameTruth& truth, double threshold) {
  std::vector<int> ids;
  for (const sim::ObjectTruth& o : truth.objects) {
    if (o.alone_pixels > 0 && o.visible_fraction >= threshold) ids.push_back(o.id);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

void SeenHistory::Add(const sim::FrameTruth& truth) {
  for (const int id : SeenInFrame(truth, threshold_)) seen_.insert(id);
}

Evidence RequiredEvidence(const Program& program, const sim::FrameTruth& initial) {
  Evidence e;
  std::set<int> ids;
  switch (program.type) {
    case QuestionType::kExist:
      for (const int id : InstancesOf(initial, program.a)) ids.insert(id);
      e.any_of = !ids.empty();
      break;
    case QuestionType::kCount:
      for (const int id : InstancesOf(initial, program.a)) ids.insert(id);
      break;
    case QuestionType::kSpatialYesNo: {
      const std::vector<int> refs = InstancesOf(initial, program.b);
      for (const int r : refs) ids.insert(r);
      for (const int a : InstancesOf(initial, program.a)) {
        for (const int r : refs) {
          if (AreStacked(initial, a, r)) ids.insert(a);
        }
      }
      break;
    }
    case QuestionType::kSpatialWhat:
      for (const int r : InstancesOf(initial, program.a)) {
        ids.insert(r);
        for (const int u : ObjectsUnder(initial, r)) ids.insert(u);
      }
      break;
  }
  e.ids.assign(ids.begin(), ids.end());
  return e;
}

std::vector<int> MissingEvidence(const Program& program, const sim::FrameTruth& initial,
                                 const SeenHistory& seen) {
  const Evidence e = RequiredEvidence(program, initial);
  std::vector<int> missing;
  for (const int id : e.ids) {
    if (seen.Seen(id)) {
      if (e.any_of) return {};
    } else {
      missing.push_back(id);
    }
  }
  return missing;
}

bool IsAnswerable(const Program& program, const sim::FrameTruth& initial, const SeenHistory& seen) {
  return MissingEvidence(program, initial, seen).empty();
}

}  // namespace mqa::questions
