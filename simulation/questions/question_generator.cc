#include "simulation/questions/question_generator.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace mqa::questions {

std::vector<std::string> BalanceState::Families(const Program& p) {
  const std::string type(TypeName(p.type));
  switch (p.type) {
    case QuestionType::kExist:
      return {type + ":" + p.a};
    case QuestionType::kSpatialYesNo:
      return {type, type + ":" + p.a};  // "yes" is rare: cap the type as a whole too
    case QuestionType::kCount:
      return {type, type + ":" + p.a};
    case QuestionType::kSpatialWhat:
      return {type};
  }
  return {type};
}

void BalanceState::Add(const Question& q) {
  for (const std::string& f : Families(q.program)) {
    ++counts_[f][q.answer];
    ++totals_[f];
  }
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

std::vector<Question> CandidateQuestions(const sim::FrameTruth& truth,
                                         const QuestionTemplates& templates) {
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
    out.push_back(q);
  }
  return out;
}

namespace {

bool IsYesNo(QuestionType t) {
  return t == QuestionType::kExist || t == QuestionType::kSpatialYesNo;
}

// Largest share an answer would reach in its families once q is added.
bool Rejected(const Question& q, const BalanceState& b, const GeneratorOptions& o) {
  for (const std::string& f : BalanceState::Families(q.program)) {
    const int total = b.Total(f);
    if (total < o.min_family_count) continue;
    // COUNT:<A> is tracked but not capped: a category's count is what it is.
    if (q.program.type == QuestionType::kCount && f != "COUNT") continue;
    const double cap = IsYesNo(q.program.type) ? o.max_share_yesno : o.max_share_open;
    const double share = (b.Count(f, q.answer) + 1.0) / (total + 1.0);
    if (share > cap) return true;
  }
  return false;
}

double Weight(const Question& q, const BalanceState& b) {
  double w = 1.0;
  for (const std::string& f : BalanceState::Families(q.program)) {
    const double n = b.Count(f, q.answer);
    w /= (1.0 + n) * (1.0 + n);
  }
  return w;
}

// Share excess used to rank candidates when every one is rejected.
double Excess(const Question& q, const BalanceState& b) {
  double worst = 0.0;
  for (const std::string& f : BalanceState::Families(q.program)) {
    worst = std::max(worst, (b.Count(f, q.answer) + 1.0) / (b.Total(f) + 1.0));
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
  const std::vector<Question> candidates = CandidateQuestions(truth, templates);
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
