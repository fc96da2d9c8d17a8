#include "components/cli/parse_command.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "components/cli/cli11_parse.h"
#include "components/common/catalogue/catalogue.h"
#include "components/common/config/deploy_path.h"
#include "components/qa/core/question_parser.h"

namespace mqa::cli {

int RunParseCommand(const std::vector<std::string>& raw) {
  // Arguments and data files: errors here are usage/configuration errors (exit 2).
  std::optional<qa::QuestionParser> parser;
  std::string text;
  bool json = false;
  CLI::App app{"mqa parse: the question program the QA service would run (no DDS)", "mqa parse"};
  std::string vocabulary, catalogue;  // default: deploy/question_vocabulary.yaml, the catalogue
  app.add_option("QUESTION", text, "the question, quoted")->required();
  app.add_flag("--json", json, "print the program (or the error) as JSON");
  app.add_option("--vocabulary", vocabulary, "question vocabulary YAML");
  app.add_option("--catalogue", catalogue, "object catalogue YAML");
  if (const auto rc = ParseCommandLine(app, raw)) return *rc;
  try {
    parser.emplace(
        qa::LoadVocabulary(vocabulary.empty() ? DeployPath("question_vocabulary.yaml") : vocabulary,
                           catalogue.empty() ? sim::DefaultCataloguePath() : catalogue));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mqa parse: %s\n", e.what());
    return 2;
  }

  // The question itself: a parse error is exit 1, printed as text or JSON.
  try {
    const questions::Program p = parser->Parse(text);
    const std::string type(questions::TypeName(p.type));
    const std::string canonical = parser->CanonicalText(p);
    if (json) {
      nlohmann::json out = {{"ok", true},
                            {"text", text},
                            {"program", {{"type", type}, {"a", p.a}, {"b", p.b}}},
                            {"key", p.Key()},
                            {"canonical", canonical}};
      std::printf("%s\n", out.dump().c_str());
    } else {
      std::printf("program:   %s\ntype:      %s\na:         %s\n", p.Key().c_str(), type.c_str(),
                  p.a.c_str());
      if (!p.b.empty()) std::printf("b:         %s\n", p.b.c_str());
      std::printf("canonical: %s\n", canonical.c_str());
    }
    return 0;
  } catch (const qa::ParseError& e) {
    if (json) {
      nlohmann::json out = {{"ok", false},
                            {"text", text},
                            {"error",
                             {{"kind", std::string(qa::ParseErrorKindName(e.kind()))},
                              {"problem", e.problem()},
                              {"message", e.what()}}}};
      // Invalid UTF-8 in the input is replaced, never a throw.
      std::printf("%s\n",
                  out.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    } else {
      std::fprintf(stderr, "mqa parse: %s\n", e.what());
    }
    return 1;
  }
}

}  // namespace mqa::cli
