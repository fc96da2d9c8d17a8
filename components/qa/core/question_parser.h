#pragma once
// Natural-language question -> questions::Program, for the QA service and
// `mqa parse`. Pure C++ (no DDS).
//
// Robust to how people ask, not only to deploy/question_templates.yaml: case,
// punctuation, a missing "?", curly apostrophes and contractions ("what's"),
// plurals (regular and irregular, e.g. "mice"), articles and quantifiers
// ("a", "any", "at least one"), the vocabulary's aliases ("cellphone" -> phone,
// "pair of scissors" -> scissors), openers ("Are there any", "Do you see",
// "Can you find", "Tell me whether", "Check if", "Please"), imperatives
// ("Count the pens", "Find out what is under the clock", "Look for a key"),
// synonyms of "under" (below, beneath, underneath, covered by, hidden under,
// ...) and of "in the bin" (in the box, in the container, here, ...), and the
// reference object named first or last:
//   "Is the notebook on top of a pen?"  -> SPATIAL_YESNO(pen, notebook)
//   "Does the book cover a key?"        -> SPATIAL_YESNO(key, book)
//   "What lies beneath the clock?"      -> SPATIAL_WHAT(clock)
//   "What is the clock resting on?"     -> SPATIAL_WHAT(clock)
//
// It never guesses: an unknown object ("red pen", "banana"), an unsupported
// question ("What is on top of the clock?", "Is there a pen next to the cup?",
// "How many pens are under the book?", negations, several objects at once, a
// specific number), a malformed one or another language throws ParseError,
// whose message says what is wrong and what is supported (the four question
// forms and the categories).

#include <stdexcept>
#include <string>
#include <string_view>

#include "components/common/questions/program.h"
#include "components/qa/core/question_vocabulary.h"

namespace mqa::qa {

class ParseError : public std::invalid_argument {
 public:
  enum class Kind {
    kEmpty,          // nothing but spaces or punctuation
    kNotEnglish,     // non-ASCII letters
    kUnknownObject,  // an object slot names no category
    kUnsupported,    // a question outside the four forms
    kMalformed,      // a form without its objects, or too long
  };
  // `problem` is the short reason; what() is the problem plus `supported`.
  ParseError(Kind kind, const std::string& problem, const std::string& supported);
  Kind kind() const { return kind_; }
  const std::string& problem() const { return problem_; }

 private:
  Kind kind_;
  std::string problem_;
};

// "empty", "not_english", "unknown_object", "unsupported", "malformed".
std::string_view ParseErrorKindName(ParseError::Kind kind);

class QuestionParser {
 public:
  explicit QuestionParser(Vocabulary vocabulary);

  // Throws ParseError.
  questions::Program Parse(std::string_view text) const;

  // The program in our own words: "How many pens are in the bin?".
  std::string CanonicalText(const questions::Program& program) const;
  // "supported questions: 'Is there a <object> in the bin?' (EXIST), ...; objects: book, ...".
  std::string SupportedSummary() const;

  const Vocabulary& vocabulary() const { return vocabulary_; }

 private:
  Vocabulary vocabulary_;
};

}  // namespace mqa::qa
