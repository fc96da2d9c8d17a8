#include "components/cli/parse_command.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "components/cli/cli_args.h"
#include "components/common/catalogue/catalogue.h"
#include "components/common/config/deploy_path.h"
#include "components/qa/core/question_parser.h"

namespace mqa::cli {

int RunParseCommand(const std::vector<std::string>& raw) {
  // Arguments and data files: errors here are usage/configuration errors (exit 2).
  std::optional<qa::QuestionParser> parser;
  std::string text;
  bool json = false;
  try {
    const CliArgs args(raw, {"--vocabulary", "--catalogue"}, {"--json"});
    if (args.positional().size() != 1) {
      throw std::invalid_argument(
          "usage: mqa parse \"QUESTION\" [--json] [--vocabulary FILE] [--catalogue FILE] "
          "(exactly one quoted question)");
    }
    text = args.positional()[0];
    json = args.Has("--json");
    parser.emplace(
        qa::LoadVocabulary(args.Get("--vocabulary", DeployPath("question_vocabulary.yaml")),
                           args.Get("--catalogue", sim::DefaultCataloguePath())));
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
