#pragma once
// Question templates as data (deploy/question_templates.yaml): noun phrases per
// category and several phrasings per program type. Renders a Program to text
// and parses text back to a Program (for the QA service). The format is
// documented at the top of the YAML file.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "simulation/questions/question.h"

namespace mqa::questions {

struct Noun {
  std::string singular;              // "pair of scissors"
  std::string plural;                // "pairs of scissors"
  std::string article;               // "a" | "an"
  std::vector<std::string> aliases;  // extra singular forms accepted by the parser
};

struct Template {
  std::string id;
  QuestionType type = QuestionType::kExist;
  std::vector<std::string> phrasings;
};

struct ParsedQuestion {
  Program program;
  std::string template_id;
  int phrasing = 0;
};

class QuestionTemplates {
 public:
  // Throw std::invalid_argument naming the bad key (and the file for Load).
  static QuestionTemplates Load(const std::string& path);
  static QuestionTemplates FromYamlString(const std::string& yaml);

  const std::map<std::string, Noun>& nouns() const { return nouns_; }
  const std::vector<Template>& templates() const { return templates_; }
  // Categories that questions may name, sorted.
  std::vector<std::string> Categories() const;
  // The template for a type (exactly one per type is required at load).
  const Template& TemplateFor(QuestionType type) const;
  // A stable fingerprint of the content (FNV-1a of a canonical dump), recorded
  // in dataset manifests.
  std::string Fingerprint() const;

  // Text of `program` with phrasing `phrasing` (mod the number of phrasings).
  // Throws std::invalid_argument for a category without a noun.
  std::string Render(const Program& program, int phrasing) const;

  // Parses user text (case, spacing and the final '?' are forgiven). Throws
  // std::invalid_argument with a message saying what is wrong: an unknown
  // object name, or no template matching (with an example question).
  ParsedQuestion Parse(std::string_view text) const;

 private:
  const Noun& NounFor(const std::string& category) const;

  std::map<std::string, Noun> nouns_;
  std::vector<Template> templates_;
};

}  // namespace mqa::questions
