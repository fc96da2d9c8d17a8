#pragma once
// `mqa dataset stats` and `mqa dataset show`.

#include <nlohmann/json.hpp>
#include <string>

namespace mqa::dataset {

// Distributions of question types, answers per type, objects per scene,
// first-frame visible fractions (10 bins), oracle pushes (median, Q1, Q3,
// overall and per type) and, when `train_dir` is given, the blind baseline:
// the most frequent answer per question program on train (falling back to
// the most frequent answer of the question type), scored on `dir`.
// Throws std::runtime_error for a missing or corrupt dataset.
nlohmann::json ComputeStats(const std::string& dir, const std::string& train_dir = "");
// Human-readable rendering of ComputeStats.
std::string FormatStats(const nlohmann::json& stats);

// Writes a picture strip of the episode (one RGB frame per step, each push
// drawn as an arrow on the frame it was planned on) to `out_png`.
void ShowEpisode(const std::string& dir, const std::string& episode_id, const std::string& out_png);

}  // namespace mqa::dataset
