#pragma once
// `mqa dataset generate|stats|show|bench ...` (args after `dataset`).
//
//   generate --split train|val|test --difficulty easy|hard --scenes N
//            --questions-per-scene K --seed S [--workers W] --out DIR
//            [--max-steps 5] [--backend sim|toy-test] [--templates deploy/question_templates.yaml]
//            [--no-progress]
//   stats DIR [--train TRAIN_DIR] [--json]
//   show DIR EPISODE [--out strip.png]
//   bench [--backend sim] [--difficulty easy|hard] [--scenes N] [--questions-per-scene K]
//         [--workers W] [--out DIR]   episodes per minute (easy and hard unless --difficulty)

#include <string>
#include <vector>

namespace mqa::cli {

// Prints to stdout/stderr, returns the exit code (2 = bad usage), throws nothing.
int RunDatasetCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
