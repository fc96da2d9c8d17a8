#pragma once
// The question vocabulary of the learned planner: lower-case word tokens, built from the
// training questions and stored in the model file. Id 0 pads, id 1 is an unknown word.

#include <string>
#include <vector>

namespace mqa::planner::learned {

// "Is there a pen under the notebook?" -> {"is", "there", "a", "pen", "under", "the",
// "notebook", "?"}: runs of letters/digits lower-cased; other visible characters one token each.
std::vector<std::string> Tokenize(const std::string& text);

class Vocabulary {
 public:
  static constexpr int kPad = 0;
  static constexpr int kUnknown = 1;

  Vocabulary();
  // Every token of `texts`, sorted (deterministic), after <pad> and <unk>.
  static Vocabulary Build(const std::vector<std::string>& texts);
  // From a stored word list; throws std::invalid_argument unless it starts <pad>, <unk>
  // and has no duplicate.
  static Vocabulary FromWords(std::vector<std::string> words);

  int Id(const std::string& token) const;
  // Token ids of `text`; at least one id (an empty text gives {kUnknown}).
  std::vector<int> Encode(const std::string& text) const;
  int size() const { return static_cast<int>(words_.size()); }
  const std::vector<std::string>& words() const { return words_; }

 private:
  std::vector<std::string> words_;  // sorted after the first two
};

}  // namespace mqa::planner::learned
