#pragma once
// `mqa eval qa`: the system's cores in one process, closed loop in the simulator,
// over the episodes of a dataset (simulation/dataset/FORMAT.md). For each episode:
// reset the scene of its seed, then frame -> perception -> dynamic scene graph ->
// planner -> push (the dataset's push path, EpisodeWorld::Push) -> ... until the
// planner stops or max_steps pushes were made; then the question text is parsed and
// answered from the final graph and compared with the dataset's answer (computed from
// the whole scene of frame 0, hidden objects included).
//
// Only this evaluation and the `ground-truth` perception backend read the simulator's
// truth; the `graph` planner, the graph and the answerer see detections only. The
// `oracle` planner replays the pushes the dataset's oracle chose (its trials in the
// simulator, oracle.h; it read the truth: the ceiling): the world is deterministic, so the
// same frames follow; with max_steps below its count, the first max_steps of them.
//
// Metrics per question type (README, "Evaluation"): accuracy; precision and recall with
// "yes" as the positive class for EXIST and SPATIAL_YESNO, and macro averages over the
// answer classes present in the truth for COUNT and SPATIAL_WHAT; SPATIAL is the union of
// SPATIAL_YESNO and SPATIAL_WHAT (the paper's column) with the macro average of the two.
// Every figure is also given on the needs-manipulation subset: episodes whose question
// was not answerable at frame 0 by the dataset's rule (frames[0].answerable false).

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "components/graph_store/core/dynamic_graph.h"
#include "components/planner/learned/learned_planner.h"
#include "simulation/oracle/oracle.h"
#include "simulation/questions/question.h"

namespace mqa::eval {

struct QaEvalOptions {
  int max_steps = 5;
  std::string perception = "ground-truth";  // ground-truth | learned (perception/backends)
  std::string model;                        // learned: the model file
  int threads = 1;                          // learned: torch threads
  int symmetries = 0;  // learned perception: test-time views averaged (0: the model's)
  // graph | oracle | none, or a learned encoder (gru, lstm, rnn, transformer: the imitation
  // learner of planner_model, from `planner_model`; it sees the frames and the question text).
  std::string planner = "graph";
  std::string planner_model;  // learned planner: the model file (default models/planner_gru.pt)
  // learned planner: who stops it, its stop class or the graph planner's evidence rule.
  planner::learned::StopRule learned_stop = planner::learned::StopRule::kModel;
  // learned planner: where it may push (the whole grid, or the detected objects' pushes).
  planner::learned::PushChoice learned_push = planner::learned::PushChoice::kGrid;
  graph_store::DynamicGraphOptions graph;
  int limit = 0;           // at most this many episodes (0: all)
  int max_rejections = 8;  // refused pushes per episode before the planner gives up
  // "" = none; else, per episode, <id>.json (each step's push, detections with the node each
  // continues, the truth's objects for comparison, and the final graph) and <id>_step<k>.png
  // (the graph over the frame, with the push that led to it).
  std::string trace_dir;
};

struct EpisodeResult {
  std::string id;
  std::string difficulty;
  std::string type;  // EXIST, COUNT, SPATIAL_YESNO, SPATIAL_WHAT
  std::string text;
  std::string truth;
  std::string answer;  // "" with `error` set when parsing or answering failed
  std::string error;
  bool correct = false;
  int pushes = 0;
  int rejected = 0;
  bool needs_manipulation = false;
  // In one process: whether the question was answerable by the dataset's strict rule from
  // what the camera had shown by the end (the truth's seen history; the closed-loop figure
  // of a planner). Unknown over DDS (the evaluation reads no truth there).
  std::optional<bool> answerable;
  std::vector<int> evidence;
  // In one process, for a wrong answer: why (answer_errors.h, AnswerErrorName: the first stage
  // that lost the evidence, judged from the truth). "" when right, or over DDS (no truth).
  std::string error_cause;
};

struct Scores {
  int episodes = 0;
  double accuracy = 0;
  double precision = 0;
  double recall = 0;
  double mean_pushes = 0;
  double median_pushes = 0;
  double answerable_rate = -1;  // over the episodes where it is known; -1: none known
};

struct QaEvalReport {
  QaEvalOptions options;
  std::string data_dir;
  std::string difficulty;
  std::vector<EpisodeResult> episodes;
  // Keyed by type name, plus "SPATIAL" (union) and "ALL".
  std::map<std::string, Scores> by_type;
  std::map<std::string, Scores> by_type_needs_manipulation;
  // Not empty when the episodes went through launched components over DDS (`--over-dds`):
  // what ran them (the launch file, or the domain of a running system). Perception and
  // planner are then the launched ones, not options.perception and options.planner.
  std::string over_dds;
};

// Progress: (episodes done, total).
using Progress = std::function<void(int, int)>;

// One episode of a dataset as the evaluation asks it: the scene, the question, the truth.
struct QaEpisodeSpec {
  std::string id;
  std::string difficulty;  // easy | hard
  uint64_t scene_seed = 0;
  questions::Question question;  // text, program (the graph planner's) and answer
  bool needs_manipulation = false;
  // The dataset oracle's accepted pushes, in order (episode.json `actions` without the stop):
  // what the `oracle` planner replays.
  std::vector<oracle::PushAction> oracle_pushes;
};

// The first `limit` episodes (0: all) of a complete dataset, in the manifest's order; the
// difficulty of the split in *difficulty. Throws std::invalid_argument for a directory that
// is not a complete dataset.
std::vector<QaEpisodeSpec> ReadQaEpisodes(const std::string& data_dir, int limit,
                                          std::string* difficulty = nullptr);

// An EpisodeResult of `spec` before it is answered (id, type, text, truth, the subset).
EpisodeResult ResultOf(const QaEpisodeSpec& spec);

// Wrong answers per question type (and "ALL") and cause (EpisodeResult::error_cause).
std::map<std::string, std::map<std::string, int>> ErrorCausesByType(
    const std::vector<EpisodeResult>& results);

// Markdown cells of the cause tables: the header " wrong | not_uncovered | ... |" with its
// separator "---|---|...|" (without the leading columns), and a row of counts for `type` of
// ErrorCausesByType: " <wrong> | <count per cause, AnswerErrorCauses() order> |".
std::string ErrorCauseHeaderCells();
std::string ErrorCauseSeparatorCells();
std::string ErrorCauseCells(const std::map<std::string, std::map<std::string, int>>& causes,
                            const std::string& type);

// Fills by_type and by_type_needs_manipulation from report.episodes.
void ScoreReport(QaEvalReport& report);

// Throws std::invalid_argument for an unknown planner/perception or a directory that is
// not a complete dataset.
QaEvalReport RunQaEval(const std::string& data_dir, const QaEvalOptions& options,
                       const Progress& progress = {});

// The scores of a set of results (exposed for tests).
std::map<std::string, Scores> ScoreByType(const std::vector<EpisodeResult>& results);

// JSON (stable key order, no timestamps: the same run gives the same bytes).
std::string ToJson(const QaEvalReport& report);
// A Markdown table of the scores (all episodes and the needs-manipulation subset).
std::string ToMarkdown(const QaEvalReport& report);

}  // namespace mqa::eval
