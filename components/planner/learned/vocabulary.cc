#include "components/planner/learned/vocabulary.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>

namespace mqa::planner::learned {

std::vector<std::string> Tokenize(const std::string& text) {
  std::vector<std::string> out;
  std::string word;
  for (char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (std::isalnum(c)) {
      word.push_back(static_cast<char>(std::tolower(c)));
      continue;
    }
    if (!word.empty()) out.push_back(std::move(word)), word.clear();
    if (std::isgraph(c)) out.push_back(std::string(1, ch));
  }
  if (!word.empty()) out.push_back(std::move(word));
  return out;
}

Vocabulary::Vocabulary() : words_{"<pad>", "<unk>"} {}

Vocabulary Vocabulary::Build(const std::vector<std::string>& texts) {
  std::set<std::string> all;
  for (const std::string& t : texts)
    for (std::string& w : Tokenize(t)) all.insert(std::move(w));
  Vocabulary v;
  v.words_.insert(v.words_.end(), all.begin(), all.end());
  return v;
}

Vocabulary Vocabulary::FromWords(std::vector<std::string> words) {
  if (words.size() < 2 || words[0] != "<pad>" || words[1] != "<unk>")
    throw std::invalid_argument("vocabulary: must start with <pad>, <unk>");
  if (!std::is_sorted(words.begin() + 2, words.end()) ||
      std::adjacent_find(words.begin() + 2, words.end()) != words.end())
    throw std::invalid_argument("vocabulary: words must be sorted and unique");
  Vocabulary v;
  v.words_ = std::move(words);
  return v;
}

int Vocabulary::Id(const std::string& token) const {
  const auto it = std::lower_bound(words_.begin() + 2, words_.end(), token);
  if (it == words_.end() || *it != token) return kUnknown;
  return static_cast<int>(it - words_.begin());
}

std::vector<int> Vocabulary::Encode(const std::string& text) const {
  std::vector<int> ids;
  for (const std::string& t : Tokenize(text)) ids.push_back(Id(t));
  if (ids.empty()) ids.push_back(kUnknown);
  return ids;
}

}  // namespace mqa::planner::learned
