#include "simulation/questions/question.h"

#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

namespace mqa::questions {

std::vector<int> InstancesOf(const sim::FrameTruth& truth, std::string_view category) {
  std::vector<int> ids;
  for (const sim::ObjectTruth& o : truth.objects) {
    if (o.category == category) ids.push_back(o.id);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

bool IsUnder(const sim::FrameTruth& truth, int lower, int upper) {
  for (const sim::RelationTruth& r : truth.relations) {
    if (r.relation == sim::Relation::kBelow && r.src == lower && r.dst == upper) return true;
    if (r.relation == sim::Relation::kAbove && r.src == upper && r.dst == lower) return true;
  }
  return false;
}

bool AreStacked(const sim::FrameTruth& truth, int x, int y) {
  return IsUnder(truth, x, y) || IsUnder(truth, y, x);
}

std::vector<int> ObjectsUnder(const sim::FrameTruth& truth, int upper) {
  std::set<int> ids;
  for (const sim::RelationTruth& r : truth.relations) {
    if (r.relation == sim::Relation::kBelow && r.dst == upper) ids.insert(r.src);
    if (r.relation == sim::Relation::kAbove && r.src == upper) ids.insert(r.dst);
  }
  return {ids.begin(), ids.end()};
}

int LayersAbove(const sim::FrameTruth& truth, int id) {
  // Objects over each object (src above dst, dst below src).
  std::map<int, std::set<int>> over;
  for (const sim::RelationTruth& r : truth.relations) {
    if (r.relation == sim::Relation::kAbove) over[r.dst].insert(r.src);
    if (r.relation == sim::Relation::kBelow) over[r.src].insert(r.dst);
  }
  // Depth-first longest path; `open` cuts cycles, `memo` keeps finished objects.
  std::map<int, int> memo;
  std::set<int> open;
  std::function<int(int)> depth = [&](int x) -> int {
    if (const auto it = memo.find(x); it != memo.end()) return it->second;
    open.insert(x);
    int best = 0;
    if (const auto it = over.find(x); it != over.end()) {
      for (const int y : it->second) {
        if (open.count(y) == 0) best = std::max(best, 1 + depth(y));
      }
    }
    open.erase(x);
    memo[x] = best;
    return best;
  };
  return depth(id);
}

namespace {
const sim::ObjectTruth* Find(const sim::FrameTruth& truth, int id) {
  for (const sim::ObjectTruth& o : truth.objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

std::vector<int> ReferenceInstances(const sim::FrameTruth& truth, const std::string& category,
                                    const Program& program) {
  std::vector<int> ids = InstancesOf(truth, category);
  if (ids.empty()) {
    throw std::invalid_argument("question " + program.Key() + " refers to 'the " + category +
                                "' but the scene has none");
  }
  return ids;
}
}  // namespace

std::string ComputeAnswer(const Program& program, const sim::FrameTruth& truth) {
  switch (program.type) {
    case QuestionType::kExist:
      return std::string(InstancesOf(truth, program.a).empty() ? kAnswerNo : kAnswerYes);
    case QuestionType::kCount:
      return std::to_string(InstancesOf(truth, program.a).size());
    case QuestionType::kSpatialYesNo: {
      const std::vector<int> uppers = ReferenceInstances(truth, program.b, program);
      for (const int lower : InstancesOf(truth, program.a)) {
        for (const int upper : uppers) {
          if (IsUnder(truth, lower, upper)) return std::string(kAnswerYes);
        }
      }
      return std::string(kAnswerNo);
    }
    case QuestionType::kSpatialWhat: {
      std::vector<int> under;
      for (const int upper : ReferenceInstances(truth, program.a, program)) {
        for (const int id : ObjectsUnder(truth, upper)) under.push_back(id);
      }
      if (under.empty()) return std::string(kAnswerNothing);
      const sim::ObjectTruth* o = Find(truth, *std::min_element(under.begin(), under.end()));
      return o != nullptr ? o->category : std::string(kAnswerNothing);
    }
  }
  return "";
}

bool IsWellPosed(const Program& program, const sim::FrameTruth& truth) {
  switch (program.type) {
    case QuestionType::kExist:
    case QuestionType::kCount:
      return !program.a.empty() && program.b.empty();
    case QuestionType::kSpatialYesNo:
      return !program.a.empty() && program.a != program.b &&
             InstancesOf(truth, program.b).size() == 1;
    case QuestionType::kSpatialWhat: {
      const std::vector<int> refs = InstancesOf(truth, program.a);
      if (refs.size() != 1 || !program.b.empty()) return false;
      std::set<std::string> categories;
      for (const int id : ObjectsUnder(truth, refs[0])) {
        if (const sim::ObjectTruth* o = Find(truth, id)) categories.insert(o->category);
      }
      return categories.size() <= 1;
    }
  }
  return false;
}

}  // namespace mqa::questions
