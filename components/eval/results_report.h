#pragma once
// `mqa eval all --out docs/results`: every QA table of the paper regenerated from our own
// runs, into docs/results.md with its pictures in docs/results/*.png and the figures as JSON
// (docs/results/results.json, no per-episode lists):
//   Table I   per type (EXIST, COUNT, SPATIAL = SPATIAL_YESNO + SPATIAL_WHAT, and both parts),
//             precision / recall / accuracy at max steps 5, easy and hard, paper beside ours;
//   Table II  accuracy at max steps 0, 1 and 5, paper beside ours;
//   ablation  where the error comes from: ground-truth perception with the oracle planner (the
//             ceiling), with our graph planner (the shipped system today), with no pushes;
//   causes    why the wrong answers of each ablation row at max steps 5 are wrong
//             (answer_errors.h), counted per cause;
//   blind     the answer a guesser gives knowing only the question type (the most frequent
//             answer of that type in the same split: an upper bound of any blind baseline);
// and every table also on the needs-manipulation subset (not answerable at frame 0).
// With `learned` the ablation adds the learned parts (deploy/models/ or the given files):
// learned perception with the oracle and with our graph planner, ground-truth perception with
// the GRU planner, and both learned parts together, per type.

#include <string>

#include "components/eval/qa_eval.h"

namespace mqa::eval {

struct ResultsOptions {
  std::string easy_dir;          // dataset test split, easy ("" to skip)
  std::string hard_dir;          // dataset test split, hard ("" to skip)
  std::string out_dir;           // docs/results: writes docs/results.md and docs/results/*
  int limit = 0;                 // episodes per run (0: all)
  bool learned = true;           // also run the learned detector and the GRU planner
  std::string perception_model;  // "" = deploy/models/perception.pt
  std::string planner_model;     // "" = deploy/models/planner_gru.pt
  int threads = 2;               // torch threads of the learned parts
  // Who stops the GRU: the shipped system's rule (deploy/planner.yaml, planner.learned_stop).
  planner::learned::StopRule learned_stop = planner::learned::StopRule::kGraph;
  graph_store::DynamicGraphOptions graph;
  bool progress = true;
};

// Runs every configuration and writes OUT.md, OUT/results.json and the pictures.
// Returns the Markdown. Throws std::invalid_argument for a missing dataset.
std::string RunAllEvaluations(const ResultsOptions& options);

// The blind baseline of a set of results: per type, the accuracy of always answering the
// most frequent true answer of that type (ties: the smaller string).
std::map<std::string, double> BlindTypeMajority(const std::vector<EpisodeResult>& results);

}  // namespace mqa::eval
