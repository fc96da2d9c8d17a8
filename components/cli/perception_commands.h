#pragma once
// The learned perception's command lines (CLI11):
//   mqa train perception --data DIR[,DIR...] --seed S --out MODEL [...]
//   mqa eval perception --data DIR [--data DIR] --model MODEL [--json FILE] [--out DIR]
//   mqa perceive --rgb FILE --depth FILE [--model MODEL] --out DIR
//   mqa bench perception [--model MODEL] [--data DIR] [--frames N] [--dds]
//   mqa tune perception --data VAL_DIR[,DIR] --model MODEL [--out MODEL2]

#include <string>
#include <vector>

namespace mqa::cli {

int RunTrainPerceptionCommand(const std::vector<std::string>& args);
int RunEvalPerceptionCommand(const std::vector<std::string>& args);
int RunPerceiveCommand(const std::vector<std::string>& args);
int RunBenchPerceptionCommand(const std::vector<std::string>& args);
int RunTunePerceptionCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
