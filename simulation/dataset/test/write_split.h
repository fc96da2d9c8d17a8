#pragma once
// Test support: a dataset split written by the dataset tool in-process, as
// `mqa dataset generate --split S --difficulty D --scenes N --questions-per-scene Q --seed X
// --backend B --oracle-trials T --out DIR` writes it (the toy-test backend by default: the fast
// 2.5-D stand-in). Link mqa_dataset_generator, mqa_question_templates and mqa_deploy_path.

#include <cstdint>
#include <string>

#include "components/common/config/deploy_path.h"
#include "simulation/dataset/dataset_generator.h"
#include "simulation/questions/question_templates.h"

namespace mqa::dataset::testing {

// The number of episodes of the split.
inline int WriteSplit(const std::string& dir, Split split, Difficulty difficulty, int scenes,
                      int questions_per_scene, uint64_t seed,
                      const std::string& backend = "toy-test", int oracle_trials = 8) {
  const auto templates = questions::QuestionTemplates::Load(DeployPath("question_templates.yaml"));
  GenerateOptions o;
  o.config.split = split;
  o.config.difficulty = difficulty;
  o.config.scenes = scenes;
  o.config.questions_per_scene = questions_per_scene;
  o.config.seed = seed;
  o.config.backend = backend;
  o.config.oracle_trials = oracle_trials;
  o.config.templates_fingerprint = templates.Fingerprint();
  o.out_dir = dir;
  o.progress = false;
  return Generate(o, templates).episodes_total;
}

}  // namespace mqa::dataset::testing
