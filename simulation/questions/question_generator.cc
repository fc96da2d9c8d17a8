#include "simulation/questions/question_generator.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <set>

#include "simulation/questions/answerability.h"

namespace mqa::questions {

std::vector<std::pair<std::string, std::string>> BalanceState::Keys(const Question& q) {
  const Program& p = q.program;
  const std::string type(TypeName(p.type));
  const std::string ref = q.reference_at_frame0.empty() ? "unknown" : q.reference_at_frame0;
  switch (p.type) {
    case QuestionType::kExist:
      return {{type, q.answer}, {type + ":" + p.a, q.answer}};
    case QuestionType::kCount:
      return {{type, q.answer}, {type + ":" + p.a, q.answer}};
    case QuestionType::kSpatialYesNo:
      return {{type, q.answer}, {type + ":" + p.a, q.answer}, {type + "|ref:" + ref, q.answer}};
    case QuestionType::kSpatialWhat:
      return {{type, q.answer},
              {type + "|ref:" + ref, q.answer == kAnswerNothing ? "nothing" : "something"}};
  }
  return {{type, q.answer}};
}

bool BalanceState::IsBinaryFamily(const std::string& f) {
  return f.rfind("EXIST", 0) == 0 || f.rfind("SPATIAL_YESNO", 0) == 0 ||
         f.rfind("SPATIAL_WHAT|", 0) == 0;
}

void BalanceState::Add(const Question& q) {
  for (const auto& [f, answer] : Keys(q)) {
    ++counts_[f][answer];
    ++totals_[f];
  }
}

std::string SpatialNegativeKind(const Program& p, const sim::FrameTruth& truth) {
  if (p.type != QuestionType::kSpatialYesNo) return "";
  const std::vector<int> as = InstancesOf(truth, p.a), bs = InstancesOf(truth, p.b);
  if (as.empty()) return "absent";
  for (const int a : as) {
    for (const int b : bs) {
      if (IsUnder(truth, a, b)) return "";  // a yes
    }
  }
  for (const int a : as) {
    for (const int b : bs) {
      if (IsUnder(truth, b, a)) return "on_top";
    }
  }
  for (const int a : as) {
    if (std::any_of(truth.relations.begin(), truth.relations.end(),
                    [&](const sim::RelationTruth& r) {
                      return (r.relation == sim::Relation::kBelow && r.src == a) ||
                             (r.relation == sim::Relation::kAbove && r.dst == a);
                    })) {
      return "under_other";
    }
  }
  return "apart";
}

int BalanceState::Count(const std::string& family, const std::string& answer) const {
  const auto it = counts_.find(family);
  if (it == counts_.end()) return 0;
  const auto jt = it->second.find(answer);
  return jt == it->second.end() ? 0 : jt->second;
}

int BalanceState::Total(const std::string& family) const {
  const auto it = totals_.find(family);
  return it == totals_.end() ? 0 : it->second;
}

bool AllInstancesHidden(const sim::FrameTruth& truth, const std::string& a, double seen_threshold) {
  const std::vector<int> ids = InstancesOf(truth, a);
  if (ids.empty()) return false;
  for (const sim::ObjectTruth& o : truth.objects) {
    if (o.category == a && o.alone_pixels > 0 && o.visible_fraction >= seen_threshold) return false;
  }
  return true;
}

int EvidenceLayersAbove(const Program& program, const sim::FrameTruth& truth,
                        double seen_threshold) {
  SeenHistory seen(seen_threshold);
  seen.Add(truth);
  const std::vector<int> missing = MissingEvidence(program, truth, seen);
  if (missing.empty()) return 0;
  const bool any_of = RequiredEvidence(program, truth).any_of;
  int out = any_of ? std::numeric_limits<int>::max() : 0;
  for (const int id : missing) {
    const int layers = LayersAbove(truth, id);
    out = any_of ? std::min(out, layers) : std::max(out, layers);
  }
  return out;
}

std::vector<Question> CandidateQuestions(const sim::FrameTruth& truth,
                                         const QuestionTemplates& templates,
                                         double seen_threshold) {
  const std::vector<std::string> categories = templates.Categories();
  std::vector<Program> programs;
  for (const std::string& a : categories) {
    programs.push_back({QuestionType::kExist, a, ""});
    programs.push_back({QuestionType::kCount, a, ""});
    programs.push_back({QuestionType::kSpatialWhat, a, ""});
    for (const std::string& b : categories) programs.push_back({QuestionType::kSpatialYesNo, a, b});
  }
  std::vector<Question> out;
  for (const Program& p : programs) {
    if (!IsWellPosed(p, truth)) continue;
    Question q;
    q.program = p;
    q.template_id = templates.TemplateFor(p.type).id;
    q.phrasing = 0;
    q.text = templates.Render(p, 0);
    q.answer = ComputeAnswer(p, truth);
    q.evidence_layers_above = EvidenceLayersAbove(p, truth, seen_threshold);
    if (p.type == QuestionType::kSpatialYesNo || p.type == QuestionType::kSpatialWhat) {
      const std::string& ref = p.type == QuestionType::kSpatialYesNo ? p.b : p.a;
      q.reference_at_frame0 =
          InstancesOf(truth, ref).empty() || AllInstancesHidden(truth, ref, seen_threshold)
              ? "hidden"
              : "seen";
    }
    out.push_back(q);
  }
  return out;
}

namespace {

// Largest share an answer would reach in its families once q is added.
bool Rejected(const Question& q, const BalanceState& b, const GeneratorOptions& o) {
  for (const auto& [f, answer] : BalanceState::Keys(q)) {
    const int total = b.Total(f);
    if (total < o.min_family_count) continue;
    // COUNT:<A> is tracked but not capped: a category's count is what it is. The |ref:seen
    // families act through the weights only: capped, they starved the spatial types on real
    // scenes (one "something" under a unique reference is rare: 10 SPATIAL_WHAT of 200 easy).
    // |ref:hidden is capped (cap_hidden_reference): the reach bound leaves few buried "yes".
    if (f.rfind("COUNT:", 0) == 0) continue;
    if (f.find("|ref:") != std::string::npos &&
        !(o.cap_hidden_reference && f.find("|ref:hidden") != std::string::npos)) {
      continue;
    }
    const double cap = BalanceState::IsBinaryFamily(f) ? o.max_share_yesno : o.max_share_open;
    const double share = (b.Count(f, answer) + 1.0) / (total + 1.0);
    if (share <= cap) continue;
    // Only the strictly leading answer is capped: with ties every answer of a small family
    // could exceed the cap at once (3 yes, 3 no: 4/7 > 0.55) and the family would never grow.
    bool leading = true;
    for (const auto& [other, n] : b.counts().at(f)) {
      if (other != answer && n >= b.Count(f, answer)) leading = false;
    }
    if (leading) return true;
  }
  return false;
}

double Weight(const Question& q, const BalanceState& b) {
  double w = 1.0;
  for (const auto& [f, answer] : BalanceState::Keys(q)) {
    const double n = b.Count(f, answer);
    w /= (1.0 + n) * (1.0 + n);
  }
  return w;
}

// Share excess used to rank candidates when every one is rejected.
double Excess(const Question& q, const BalanceState& b) {
  double worst = 0.0;
  for (const auto& [f, answer] : BalanceState::Keys(q)) {
    worst = std::max(worst, (b.Count(f, answer) + 1.0) / (b.Total(f) + 1.0));
  }
  return worst;
}

const Question* Draw(const std::vector<const Question*>& pool, const BalanceState& b, Rng& rng) {
  double total = 0.0;
  for (const Question* q : pool) total += Weight(*q, b);
  double r = rng.Uniform() * total;
  for (const Question* q : pool) {
    r -= Weight(*q, b);
    if (r < 0.0) return q;
  }
  return pool.back();
}

}  // namespace

std::vector<Question> GenerateQuestions(const sim::FrameTruth& truth,
                                        const QuestionTemplates& templates,
                                        const BalanceState& balance, int count, Rng& rng,
                                        const GeneratorOptions& options) {
  // The candidates within reach (max_layers_above).
  std::vector<Question> candidates;
  for (Question& q : CandidateQuestions(truth, templates, options.seen_threshold)) {
    if (options.max_layers_above < 0 || q.evidence_layers_above <= options.max_layers_above) {
      candidates.push_back(std::move(q));
    }
  }
  BalanceState state = balance;
  std::set<std::string> asked;
  std::vector<Question> out;
  constexpr int kTypes = 4;
  const int offset = static_cast<int>(rng.UniformInt(0, kTypes - 1));
  for (int i = 0; i < count; ++i) {
    const Question* chosen = nullptr;
    for (int t = 0; t < kTypes && chosen == nullptr; ++t) {
      const QuestionType type = kAllQuestionTypes[(offset + i + t) % kTypes];
      std::vector<const Question*> pool;
      for (const Question& q : candidates) {
        if (q.program.type == type && asked.count(q.program.Key()) == 0 &&
            !Rejected(q, state, options)) {
          pool.push_back(&q);
        }
      }
      if (!pool.empty()) chosen = Draw(pool, state, rng);
      if (chosen != nullptr && type == QuestionType::kExist && chosen->answer == "yes") {
        std::vector<const Question*> hidden;
        for (const Question* q : pool) {
          if (q->answer == "yes" && AllInstancesHidden(truth, q->program.a, options.seen_threshold))
            hidden.push_back(q);
        }
        const double r = rng.Uniform();
        if (!hidden.empty() && r < options.hidden_exist_share) chosen = Draw(hidden, state, rng);
      }
      if (chosen != nullptr && type == QuestionType::kSpatialYesNo && chosen->answer == "no") {
        std::map<std::string, std::vector<const Question*>> by_kind;
        for (const Question* q : pool) {
          const std::string kind = SpatialNegativeKind(q->program, truth);
          if (!kind.empty() && kind != "absent") by_kind[kind].push_back(q);
        }
        const double r = rng.Uniform();
        if (!by_kind.empty() && r < options.hard_negative_share) {
          auto it = by_kind.begin();
          std::advance(it, rng.UniformInt(0, static_cast<int64_t>(by_kind.size()) - 1));
          chosen = Draw(it->second, state, rng);
        }
      }
    }
    if (chosen == nullptr) {
      // Every candidate is rejected: take the least unbalanced one.
      for (const Question& q : candidates) {
        if (asked.count(q.program.Key()) != 0) continue;
        if (chosen == nullptr || Excess(q, state) < Excess(*chosen, state)) chosen = &q;
      }
    }
    if (chosen == nullptr) break;  // scene exhausted
    Question q = *chosen;
    const int phrasings = static_cast<int>(templates.TemplateFor(q.program.type).phrasings.size());
    q.phrasing = static_cast<int>(rng.UniformInt(0, phrasings - 1));
    q.text = templates.Render(q.program, q.phrasing);
    asked.insert(q.program.Key());
    state.Add(q);
    out.push_back(q);
  }
  return out;
}

}  // namespace mqa::questions
