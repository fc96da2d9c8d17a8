#include "simulation/questions/answerability.h"

#include <algorithm>
#include <tuple>

namespace mqa::questions {
namespace {

// Objects directly on `lower` (sorted).
std::vector<int> ObjectsAbove(const sim::FrameTruth& truth, int lower) {
  std::set<int> ids;
  for (const sim::RelationTruth& r : truth.relations) {
    if (r.relation == sim::Relation::kAbove && r.dst == lower) ids.insert(r.src);
    if (r.relation == sim::Relation::kBelow && r.src == lower) ids.insert(r.dst);
  }
  return {ids.begin(), ids.end()};
}

const sim::ObjectTruth* FindIn(const sim::FrameTruth& truth, int id) {
  for (const sim::ObjectTruth& o : truth.objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

// Distance the centre of `id` travelled between two frames; negative when absent from either.
double Travel(const sim::FrameTruth& before, const sim::FrameTruth& after, int id) {
  const sim::ObjectTruth* a = FindIn(before, id);
  const sim::ObjectTruth* b = FindIn(after, id);
  if (a == nullptr || b == nullptr) return -1.0;
  return (b->X_WO.translation() - a->X_WO.translation()).norm();
}

bool Moved(const sim::FrameTruth& before, const sim::FrameTruth& after, int id) {
  return Travel(before, after, id) >= kMovedM;
}

bool Stayed(const sim::FrameTruth& before, const sim::FrameTruth& after, int id) {
  const double d = Travel(before, after, id);
  return d >= 0.0 && d < kStayedM;
}

bool Contains(const std::vector<int>& sorted, int id) {
  return std::binary_search(sorted.begin(), sorted.end(), id);
}

void SortUnique(std::vector<int>* v) {
  std::sort(v->begin(), v->end());
  v->erase(std::unique(v->begin(), v->end()), v->end());
}

// Pairs (a, b): a of category A directly under b of category B in T_0.
std::vector<std::pair<int, int>> UnderPairs(const Program& p, const sim::FrameTruth& initial) {
  std::vector<std::pair<int, int>> pairs;
  for (const int a : InstancesOf(initial, p.a)) {
    for (const int b : InstancesOf(initial, p.b)) {
      if (IsUnder(initial, a, b)) pairs.push_back({a, b});
    }
  }
  return pairs;
}

// Objects to uncover so that Underside(upper) can be established.
std::vector<int> UndersideTargets(const sim::FrameTruth& initial, const SeenHistory& seen,
                                  int upper) {
  std::vector<int> out;
  if (!seen.SeenNow(upper)) out.push_back(upper);
  const std::vector<int> under = ObjectsUnder(initial, upper);
  std::vector<int> unobserved;
  for (const int u : under) {
    if (seen.RelationObserved(u, upper)) continue;
    unobserved.push_back(u);
    if (!seen.SeenNow(u)) out.push_back(u);
  }
  if (out.empty()) {
    out = unobserved;
    out.push_back(upper);
  }
  SortUnique(&out);
  return out;
}

// Objects to uncover so that Top(object) can be established.
std::vector<int> TopTargets(const sim::FrameTruth& initial, const SeenHistory& seen, int object) {
  std::vector<int> out;
  if (!seen.SeenNow(object)) out.push_back(object);
  for (const int c : ObjectsAbove(initial, object)) {
    if (!seen.SeenNow(c)) out.push_back(c);
  }
  if (out.empty()) out.push_back(object);
  SortUnique(&out);
  return out;
}

}  // namespace

std::vector<int> SeenInFrame(const sim::FrameTruth& truth, double threshold) {
  std::vector<int> ids;
  for (const sim::ObjectTruth& o : truth.objects) {
    if (o.alone_pixels > 0 && o.visible_fraction >= threshold) ids.push_back(o.id);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

const char* ObservedHowName(ObservedHow how) {
  return how == ObservedHow::kStacked ? "stacked" : "revealed";
}

FrameObservations ObserveFrame(const sim::FrameTruth* previous, const sim::FrameTruth& now,
                               double threshold) {
  FrameObservations f;
  f.seen = SeenInFrame(now, threshold);
  for (const int y : f.seen) {
    const std::vector<int> under = ObjectsUnder(now, y);
    bool all = true;
    for (const int x : under) {
      if (Contains(f.seen, x)) {
        f.relations.push_back({x, y, ObservedHow::kStacked});
      } else {
        all = false;
      }
    }
    if (all) f.undersides.push_back({y, under, ObservedHow::kStacked});
    const std::vector<int> above = ObjectsAbove(now, y);
    if (std::all_of(above.begin(), above.end(), [&](int c) { return Contains(f.seen, c); })) {
      f.tops.push_back({y, above, ObservedHow::kStacked});
    }
  }
  if (previous != nullptr) {
    for (const int y : SeenInFrame(*previous, threshold)) {
      if (!Moved(*previous, now, y)) continue;
      const std::vector<int> under = ObjectsUnder(*previous, y);
      bool all = true;
      for (const int x : under) {
        if (!Stayed(*previous, now, x) || !Contains(f.seen, x)) {
          all = false;
          continue;
        }
        const ObservedRelation stacked{x, y, ObservedHow::kStacked};
        if (std::find(f.relations.begin(), f.relations.end(), stacked) == f.relations.end()) {
          f.relations.push_back({x, y, ObservedHow::kRevealed});
        }
      }
      if (all && !under.empty()) f.undersides.push_back({y, under, ObservedHow::kRevealed});
    }
  }
  auto rel_less = [](const ObservedRelation& a, const ObservedRelation& b) {
    return std::tie(a.upper, a.lower, a.how) < std::tie(b.upper, b.lower, b.how);
  };
  auto content_less = [](const ObservedContent& a, const ObservedContent& b) {
    return std::tie(a.object, a.how, a.ids) < std::tie(b.object, b.how, b.ids);
  };
  std::sort(f.relations.begin(), f.relations.end(), rel_less);
  std::sort(f.undersides.begin(), f.undersides.end(), content_less);
  std::sort(f.tops.begin(), f.tops.end(), content_less);
  return f;
}

void SeenHistory::Add(const sim::FrameTruth& truth) {
  FrameObservations f = ObserveFrame(frames_.empty() ? nullptr : &last_, truth, threshold_);
  for (const int id : f.seen) seen_.insert(id);
  for (const ObservedRelation& r : f.relations) relations_.insert({r.lower, r.upper});
  frames_.push_back(std::move(f));
  last_ = truth;
}

bool SeenHistory::SeenNow(int id) const {
  return !frames_.empty() && Contains(frames_.back().seen, id);
}

bool SeenHistory::RelationObserved(int lower, int upper) const {
  return relations_.count({lower, upper}) != 0;
}

bool SeenHistory::UndersideResolvedWithin(int upper, const std::set<int>& allowed) const {
  for (const FrameObservations& f : frames_) {
    for (const ObservedContent& c : f.undersides) {
      if (c.object != upper) continue;
      if (std::all_of(c.ids.begin(), c.ids.end(), [&](int id) { return allowed.count(id) != 0; }))
        return true;
    }
  }
  return false;
}

bool SeenHistory::TopResolvedAs(int object, const std::vector<int>& content) const {
  for (const FrameObservations& f : frames_) {
    for (const ObservedContent& c : f.tops) {
      if (c.object == object && c.ids == content) return true;
    }
  }
  return false;
}

bool RelationEstablished(const sim::FrameTruth& initial, const SeenHistory& seen, int lower,
                         int upper) {
  return IsUnder(initial, lower, upper) && seen.RelationObserved(lower, upper);
}

bool UndersideEstablished(const sim::FrameTruth& initial, const SeenHistory& seen, int upper) {
  const std::vector<int> under = ObjectsUnder(initial, upper);
  for (const int u : under) {
    if (!seen.RelationObserved(u, upper)) return false;
  }
  return seen.UndersideResolvedWithin(upper, std::set<int>(under.begin(), under.end()));
}

bool TopEstablished(const sim::FrameTruth& initial, const SeenHistory& seen, int object) {
  return seen.TopResolvedAs(object, ObjectsAbove(initial, object));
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
  std::vector<int> out;
  switch (program.type) {
    case QuestionType::kExist: {
      const std::vector<int> inst = InstancesOf(initial, program.a);
      if (std::any_of(inst.begin(), inst.end(), [&](int id) { return seen.Seen(id); })) return {};
      return inst;
    }
    case QuestionType::kCount:
      for (const int id : InstancesOf(initial, program.a)) {
        if (!seen.Seen(id)) out.push_back(id);
      }
      return out;
    case QuestionType::kSpatialYesNo: {
      const std::vector<std::pair<int, int>> pairs = UnderPairs(program, initial);
      if (!pairs.empty()) {  // yes: one observed relation
        for (const auto& [a, b] : pairs) {
          if (seen.RelationObserved(a, b)) return {};
        }
        for (const auto& [a, b] : pairs) {
          if (!seen.SeenNow(a)) out.push_back(a);
          if (!seen.SeenNow(b)) out.push_back(b);
        }
        if (out.empty()) {
          for (const auto& [a, b] : pairs) out.push_back(a);
        }
        SortUnique(&out);
        return out;
      }
      // no: the underside of every B, or the top of every A.
      std::vector<int> under, tops;
      for (const int b : InstancesOf(initial, program.b)) {
        if (UndersideEstablished(initial, seen, b)) continue;
        for (const int id : UndersideTargets(initial, seen, b)) under.push_back(id);
      }
      if (under.empty()) return {};
      for (const int a : InstancesOf(initial, program.a)) {
        if (TopEstablished(initial, seen, a)) continue;
        for (const int id : TopTargets(initial, seen, a)) tops.push_back(id);
      }
      if (tops.empty()) return {};
      SortUnique(&under);
      SortUnique(&tops);
      return tops.size() < under.size() ? tops : under;
    }
    case QuestionType::kSpatialWhat:
      for (const int r : InstancesOf(initial, program.a)) {
        if (UndersideEstablished(initial, seen, r)) continue;
        for (const int id : UndersideTargets(initial, seen, r)) out.push_back(id);
      }
      SortUnique(&out);
      return out;
  }
  return out;
}

bool IsAnswerableSeenOnly(const Program& program, const sim::FrameTruth& initial,
                          const SeenHistory& seen) {
  const Evidence e = RequiredEvidence(program, initial);
  for (const int id : e.ids) {
    if (seen.Seen(id) == e.any_of) return e.any_of;
  }
  return !e.any_of || e.ids.empty();
}

bool IsAnswerable(const Program& program, const sim::FrameTruth& initial, const SeenHistory& seen) {
  return MissingEvidence(program, initial, seen).empty();
}

}  // namespace mqa::questions
