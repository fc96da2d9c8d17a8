#pragma once
// `mqa dataset generate`: seeded scenes, balanced questions, oracle episodes.
//
// First the questions: one process resets every scene in order, draws its questions with the
// balancer state of all earlier scenes (config.block_scenes 1; a block of b scenes would share
// the state of the scenes before the block) and writes plan/<scene>.json, so a split of any
// size is balanced and the questions do not depend on how the work is shared out. Then the
// scenes are dealt to W worker processes (fork; each dies with the parent). A worker settles
// a scene once, saves its state, and for each of the plan's questions restores it, runs the
// oracle and writes the episode to episodes/.tmp-<id>-<pid>/ before renaming it to
// episodes/<id>/: an episode directory is whole or absent. When all of a scene's episodes are
// written, scenes/<scene>.json records its questions; a rerun skips finished plans, scenes
// and episodes and removes stale temp dirs, so an interrupted run resumes. The output is
// byte-identical whatever W; timings go to log/generate.log only.
//
// Each worker builds its own EpisodeWorld after the fork. Do not call Generate from a
// process that already made an OSMesa context (a sim::Renderer): llvmpipe's threads do not
// survive fork() and the workers' renderers would hang.

#include <functional>
#include <string>

#include "simulation/dataset/dataset_format.h"
#include "simulation/questions/question_templates.h"

namespace mqa::dataset {

struct GenerateOptions {
  GenerateConfig config;
  std::string out_dir;
  int workers = 1;
  bool progress = true;  // progress bar with ETA on stderr
};

struct GenerateSummary {
  int episodes_total = 0;
  int episodes_written = 0;  // by this run (the rest existed)
  double wall_s = 0.0;
};

// Throws std::invalid_argument / std::runtime_error with a clear message for
// bad options, an unwritable directory, a manifest of another dataset, or a
// failed worker.
GenerateSummary Generate(const GenerateOptions& options,
                         const questions::QuestionTemplates& templates);

}  // namespace mqa::dataset
