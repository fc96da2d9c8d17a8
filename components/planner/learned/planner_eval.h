#pragma once
// Teacher-forced imitation evaluation of a PlannerModel (the paper's Table III errors and
// stop accuracy; imitation_metrics.h defines them), and turning episodes into samples.

#include <functional>
#include <string>
#include <vector>

#include "components/planner/learned/episode_reader.h"
#include "components/planner/learned/imitation_metrics.h"
#include "components/planner/learned/planner_model.h"

namespace mqa::planner::learned {

using ProgressFn = std::function<void(int done, int total)>;

// The episode's question tokens, frames (FrameFeatures of its PNGs) and oracle actions.
PlannerSample MakeSample(const PlannerEpisode& episode, const PlannerModelConfig& config);
std::vector<PlannerSample> MakeSamples(const std::vector<PlannerEpisode>& episodes,
                                       const PlannerModelConfig& config,
                                       const ProgressFn& progress = {});

// Teacher-forced: step t sees the oracle's actions before t as its last actions.
ImitationMetrics EvaluateImitation(const PlannerModel& model,
                                   const std::vector<const PlannerSample*>& samples,
                                   int batch_size = 32);
ImitationMetrics EvaluateImitation(const PlannerModel& model,
                                   const std::vector<PlannerSample>& samples, int batch_size = 32);

struct PlannerEvalReport {
  std::string data_dir;
  std::string model_path;
  std::string encoder;
  ImitationMetrics metrics;
  // References on the same steps: always the image centre cell (13, 13), and the expected
  // a_e of a uniformly random direction (0.5).
  double centre_dis_e = 0;
};
// Every episode of `data_dir`.
PlannerEvalReport EvaluatePlannerOnDir(const PlannerModel& model, const std::string& data_dir,
                                       const ProgressFn& progress = {});
std::string ToJson(const PlannerEvalReport& report);
std::string ToMarkdown(const PlannerEvalReport& report);

// Table III: the paper's figures beside ours. `ours[encoder]` holds {easy, hard}.
struct AblationRow {
  std::string encoder;
  PlannerEvalReport easy, hard;
};
std::string AblationToMarkdown(const std::vector<AblationRow>& rows);
std::string AblationToJson(const std::vector<AblationRow>& rows);

}  // namespace mqa::planner::learned
