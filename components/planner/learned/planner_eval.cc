#include "components/planner/learned/planner_eval.h"

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

namespace mqa::planner::learned {

PlannerSample MakeSample(const PlannerEpisode& episode, const PlannerModelConfig& config) {
  PlannerSample s;
  s.tokens = config.vocabulary.Encode(episode.question_text);
  s.actions = episode.actions;
  for (size_t k = 0; k < episode.rgb_paths.size(); ++k) {
    std::vector<float> f =
        LoadFrameFeatures(episode.rgb_paths[k], episode.depth_paths[k], config.image_size);
    if (config.question_channels > 0) {
      const std::vector<float> q = QuestionChannels(
          k < episode.boxes.size() ? episode.boxes[k] : std::vector<SeenBox>{}, episode.question_a,
          episode.question_b, kCameraImagePx, config.image_size);
      f.insert(f.end(), q.begin(), q.end());
    }
    s.frames.push_back(std::move(f));
  }
  return s;
}

std::vector<PlannerSample> MakeSamples(const std::vector<PlannerEpisode>& episodes,
                                       const PlannerModelConfig& config,
                                       const ProgressFn& progress) {
  std::vector<PlannerSample> out;
  out.reserve(episodes.size());
  for (size_t i = 0; i < episodes.size(); ++i) {
    out.push_back(MakeSample(episodes[i], config));
    if (progress && ((i + 1) % 50 == 0 || i + 1 == episodes.size()))
      progress(static_cast<int>(i + 1), static_cast<int>(episodes.size()));
  }
  return out;
}

ImitationMetrics EvaluateImitation(const PlannerModel& model,
                                   const std::vector<const PlannerSample*>& samples,
                                   int batch_size) {
  ImitationMetrics m;
  for (size_t i = 0; i < samples.size(); i += batch_size) {
    const std::vector<const PlannerSample*> batch(
        samples.begin() + i, samples.begin() + std::min(samples.size(), i + batch_size));
    const auto preds = model.PredictBatch(batch);
    for (size_t b = 0; b < batch.size(); ++b) {
      ++m.episodes;
      for (size_t t = 0; t < preds[b].size(); ++t) {
        const StepPrediction& p = preds[b][t];
        m.Add(batch[b]->actions[t], p.BestX(), p.BestY(), p.BestDirection(), p.Stop());
      }
    }
  }
  return m;
}

ImitationMetrics EvaluateImitation(const PlannerModel& model,
                                   const std::vector<PlannerSample>& samples, int batch_size) {
  std::vector<const PlannerSample*> ptrs;
  for (const auto& s : samples) ptrs.push_back(&s);
  return EvaluateImitation(model, ptrs, batch_size);
}

PlannerEvalReport EvaluatePlannerOnDir(const PlannerModel& model, const std::string& data_dir,
                                       const ProgressFn& progress) {
  const auto episodes = ReadPlannerEpisodes(data_dir);
  PlannerEvalReport r;
  r.data_dir = data_dir;
  r.encoder = model.config().encoder;
  ImitationMetrics centre;
  const int chunk = 32;
  for (size_t i = 0; i < episodes.size(); i += chunk) {
    const std::vector<PlannerEpisode> part(episodes.begin() + i,
                                           episodes.begin() + std::min(episodes.size(), i + chunk));
    const auto samples = MakeSamples(part, model.config());
    r.metrics.Merge(EvaluateImitation(model, samples));
    for (const auto& s : samples)
      for (const auto& a : s.actions) centre.Add(a, 13, 13, 0, true);
    if (progress)
      progress(static_cast<int>(std::min(episodes.size(), i + chunk)),
               static_cast<int>(episodes.size()));
  }
  r.centre_dis_e = centre.dis_e();
  return r;
}

namespace {
nlohmann::json MetricsJson(const PlannerEvalReport& r) {
  const ImitationMetrics& m = r.metrics;
  return {{"data", r.data_dir},
          {"model", r.model_path},
          {"encoder", r.encoder},
          {"episodes", m.episodes},
          {"steps", m.steps},
          {"push_steps", m.push_steps},
          {"dis_e", m.dis_e()},
          {"a_e", m.a_e()},
          {"stop_accuracy", m.stop_accuracy()},
          {"direction_accuracy", m.direction_accuracy()},
          {"cell_accuracy", m.cell_accuracy()},
          {"centre_cell_dis_e", r.centre_dis_e},
          {"random_direction_a_e", 0.5}};
}

struct PaperRow {
  double easy_dis, easy_a, hard_dis, hard_a;
};
const std::map<std::string, PaperRow>& Paper() {
  static const std::map<std::string, PaperRow> p = {
      {"transformer", {0.3158, 0.3533, 0.3556, 0.3935}},
      {"rnn", {0.30535, 0.3234, 0.3722, 0.3681}},
      {"lstm", {0.2968, 0.3223, 0.3521, 0.3741}},
      {"gru", {0.2748, 0.3234, 0.3339, 0.3482}}};
  return p;
}
std::string Name(const std::string& e) {
  if (e == "gru") return "GRU";
  if (e == "lstm") return "LSTM";
  if (e == "rnn") return "RNN";
  return "Transformer";
}
std::string F(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}
std::string P(double v) {  // the paper's figures as printed there
  char b[32];
  std::snprintf(b, sizeof b, "%.5g", v);
  return b;
}
}  // namespace

std::string ToJson(const PlannerEvalReport& r) { return MetricsJson(r).dump(2); }

std::string ToMarkdown(const PlannerEvalReport& r) {
  const ImitationMetrics& m = r.metrics;
  std::string s = "planner " + r.encoder + " on " + r.data_dir + " (teacher-forced)\n\n";
  s += "| episodes | steps | push steps | dis_e | a_e | stop acc | direction acc | cell acc |\n";
  s += "|---|---|---|---|---|---|---|---|\n";
  s += "| " + std::to_string(m.episodes) + " | " + std::to_string(m.steps) + " | " +
       std::to_string(m.push_steps) + " | " + F(m.dis_e()) + " | " + F(m.a_e()) + " | " +
       F(m.stop_accuracy()) + " | " + F(m.direction_accuracy()) + " | " + F(m.cell_accuracy()) +
       " |\n\n";
  s += "references on the same push steps: centre cell dis_e " + F(r.centre_dis_e) +
       ", uniformly random direction a_e 0.5000\n";
  return s;
}

std::string AblationToMarkdown(const std::vector<AblationRow>& rows) {
  std::string s =
      "Table III: imitation errors, teacher-forced (paper | ours; lower is better)\n\n"
      "| encoder | easy dis_e | easy a_e | hard dis_e | hard a_e | easy stop acc | hard stop "
      "acc |\n|---|---|---|---|---|---|---|\n";
  for (const AblationRow& r : rows) {
    const auto it = Paper().find(r.encoder);
    const PaperRow p = it == Paper().end() ? PaperRow{0, 0, 0, 0} : it->second;
    s += "| " + Name(r.encoder) + " | " + P(p.easy_dis) + " \\| " + F(r.easy.metrics.dis_e()) +
         " | " + P(p.easy_a) + " \\| " + F(r.easy.metrics.a_e()) + " | " + P(p.hard_dis) + " \\| " +
         F(r.hard.metrics.dis_e()) + " | " + P(p.hard_a) + " \\| " + F(r.hard.metrics.a_e()) +
         " | " + F(r.easy.metrics.stop_accuracy()) + " | " + F(r.hard.metrics.stop_accuracy()) +
         " |\n";
  }
  if (!rows.empty()) {
    s += "| centre cell / random direction | - \\| " + F(rows[0].easy.centre_dis_e) +
         " | - \\| 0.5000 | - \\| " + F(rows[0].hard.centre_dis_e) + " | - \\| 0.5000 | | |\n";
    s += "\npush steps scored: easy " + std::to_string(rows[0].easy.metrics.push_steps) + " of " +
         std::to_string(rows[0].easy.metrics.steps) + " steps (" +
         std::to_string(rows[0].easy.metrics.episodes) + " episodes), hard " +
         std::to_string(rows[0].hard.metrics.push_steps) + " of " +
         std::to_string(rows[0].hard.metrics.steps) + " steps (" +
         std::to_string(rows[0].hard.metrics.episodes) + " episodes)\n";
  }
  return s;
}

std::string AblationToJson(const std::vector<AblationRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const AblationRow& r : rows) {
    nlohmann::json row = {
        {"encoder", r.encoder}, {"easy", MetricsJson(r.easy)}, {"hard", MetricsJson(r.hard)}};
    const auto it = Paper().find(r.encoder);
    if (it != Paper().end())
      row["paper"] = {{"easy_dis_e", it->second.easy_dis},
                      {"easy_a_e", it->second.easy_a},
                      {"hard_dis_e", it->second.hard_dis},
                      {"hard_a_e", it->second.hard_a}};
    j.push_back(row);
  }
  return j.dump(2);
}

}  // namespace mqa::planner::learned
