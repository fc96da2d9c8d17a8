#pragma once
// The on-disk dataset format, version 2 (documented in FORMAT.md): JSON
// records and the PNG frames of each episode, seeds of the splits.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "simulation/dataset/episode_world.h"
#include "simulation/ground_truth/ground_truth.h"
#include "simulation/ground_truth/ground_truth_json.h"
#include "simulation/oracle/oracle.h"
#include "simulation/questions/answerability.h"
#include "simulation/questions/question.h"
#include "simulation/questions/question_generator.h"

namespace mqa::dataset {

// Version written; readers accept kOldestReadableVersion..kFormatVersion (FORMAT.md: version 2
// only adds fields; version 3 writes a frame's object poses as "X_WO" {"p", "q_wxyz"}, the one
// pose spelling, and adds "occluder_pixels"; version 4 renders the catalogue's undersides and
// records "catalogue_fingerprint" in the manifest; version 5 asks only questions within reach,
// "max_layers_above" in the manifest, "evidence_layers_above" per question).
inline constexpr int kFormatVersion = 5;
inline constexpr int kOldestReadableVersion = 1;

enum class Split { kTrain = 0, kVal = 1, kTest = 2 };
std::string_view SplitName(Split s);
Split ParseSplit(std::string_view name);  // throws std::invalid_argument

// Scene seed of (split, base seed, scene index): SplitMix64 of the packed
// (base_seed << 40 | index << 2 | split). SplitMix64 is a bijection, so seeds
// of different (split, base seed, index) never coincide: the splits are
// disjoint. Requires base_seed < 2^24 and index < 2^38.
uint64_t SceneSeed(Split split, uint64_t base_seed, uint64_t index);
inline constexpr uint64_t kMaxBaseSeed = (1ULL << 24) - 1;

std::string SceneId(int scene_index);                        // "s000012"
std::string EpisodeId(int scene_index, int question_index);  // "s000012_q3"

struct GenerateConfig {
  Split split = Split::kTrain;
  Difficulty difficulty = Difficulty::kEasy;
  int scenes = 0;
  int questions_per_scene = 0;
  uint64_t seed = 0;
  int max_steps = 5;
  // Pushes the oracle tries in the simulator per step (OracleOptions::trials_per_step; recorded
  // since version 4; 8 until 2026-12-23, 32 since): 0 plans geometrically only, many times
  // faster, for frames where the demonstrations do not matter (perception training).
  int oracle_trials = 32;
  double seen_threshold = questions::kDefaultSeenThreshold;
  // Questions only about evidence under at most this many layers at frame 0
  // (questions::GeneratorOptions::max_layers_above; version 5; -1, no bound, before).
  int max_layers_above = questions::GeneratorOptions{}.max_layers_above;
  std::string backend = "sim";  // make_episode_world.h
  std::string templates_fingerprint;
  // Of the catalogue the frames were rendered from (sim::Catalogue::Fingerprint; version 4; ""
  // when read from an older manifest).
  std::string catalogue_fingerprint;
  // Balancing granularity, part of the format: the balancer state of scene s is the questions of
  // every scene before s's block. Version 2 writes 1 (every earlier scene; the questions are
  // planned in one sequential pass before the episodes, dataset_generator.h); version 1 used 8.
  int block_scenes = 1;
};

// manifest.json
struct Manifest {
  int version = kFormatVersion;  // as read (1..5); written as kFormatVersion
  GenerateConfig config;
  bool complete = false;
  std::vector<std::string> episodes;  // sorted ids, when complete
};
nlohmann::json ToJson(const Manifest& m);
// Throws std::runtime_error naming the field for a corrupt manifest.
Manifest ManifestFromJson(const nlohmann::json& j);
Manifest ReadManifest(const std::string& dir);
// Field name of the first difference, or "" when equal.
std::string ConfigDifference(const GenerateConfig& a, const GenerateConfig& b);

// Ground truth <-> JSON (poses as p_WO [m] and q_WO [w, x, y, z]).
// frames[].truth: the one frame-truth codec (simulation/ground_truth/ground_truth_json.h).
nlohmann::json ToJson(const sim::FrameTruth& t);
using sim::FrameTruthFromJson;
nlohmann::json ToJson(const questions::Question& q);
// frames[].observed (version 2): {"relations": [[lower, upper, how]], "undersides":
// [[object, [ids], how]], "tops": [[object, [ids]]]}, how "stacked" | "revealed".
nlohmann::json ToJson(const questions::FrameObservations& f);
questions::Question QuestionFromJson(const nlohmann::json& j);

// Reads any JSON file; std::runtime_error naming the file when unreadable or corrupt.
nlohmann::json ReadJsonFile(const std::string& path);
// Writes `j` (2-space indent, trailing newline) to `path` via a temp file + rename.
void WriteJsonFileAtomic(const std::string& path, const nlohmann::json& j);

// Depth (metres, float) <-> 16-bit PNG in millimetres (0 = no return).
cv::Mat DepthToMillimetres(const cv::Mat& depth_m);
cv::Mat DepthFromMillimetres(const cv::Mat& depth_mm);

}  // namespace mqa::dataset
