#include "simulation/questions/question_templates.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

namespace mqa::questions {
namespace {

using ::testing::HasSubstr;

QuestionTemplates LoadDeployed() {
  const char* src = std::getenv("MQA_SOURCE_DIR");
  return QuestionTemplates::Load(std::string(src ? src : ".") + "/deploy/question_templates.yaml");
}

std::string Error(const std::string& yaml) {
  try {
    QuestionTemplates::FromYamlString(yaml);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(QuestionTemplatesTest, RendersArticlesAndPlurals) {
  const QuestionTemplates t = LoadDeployed();
  EXPECT_EQ(t.Render({QuestionType::kExist, "key", ""}, 0), "Is there a key in the bin?");
  EXPECT_EQ(t.Render({QuestionType::kExist, "eraser", ""}, 0), "Is there an eraser in the bin?");
  EXPECT_EQ(t.Render({QuestionType::kExist, "scissors", ""}, 0),
            "Is there a pair of scissors in the bin?");
  EXPECT_EQ(t.Render({QuestionType::kCount, "pen", ""}, 0), "How many pens are there in the bin?");
  EXPECT_EQ(t.Render({QuestionType::kCount, "mouse", ""}, 0),
            "How many mice are there in the bin?");
  EXPECT_EQ(t.Render({QuestionType::kCount, "scissors", ""}, 1),
            "How many pairs of scissors are in the bin?");
  EXPECT_EQ(t.Render({QuestionType::kSpatialYesNo, "pen", "notebook"}, 0),
            "Is there a pen under the notebook?");
  EXPECT_EQ(t.Render({QuestionType::kSpatialWhat, "clock", ""}, 0), "What is under the clock?");
}

TEST(QuestionTemplatesTest, EveryPhrasingRoundTrips) {
  const QuestionTemplates t = LoadDeployed();
  int n = 0;
  for (const Template& tpl : t.templates()) {
    for (size_t j = 0; j < tpl.phrasings.size(); ++j) {
      for (const std::string& a : t.Categories()) {
        for (const std::string& b : t.Categories()) {
          if (ArgumentCount(tpl.type) == 1 && b != a) continue;
          if (ArgumentCount(tpl.type) == 2 && b == a) continue;
          const Program p{tpl.type, a, ArgumentCount(tpl.type) == 2 ? b : ""};
          const std::string text = t.Render(p, static_cast<int>(j));
          const ParsedQuestion parsed = t.Parse(text);
          ASSERT_EQ(parsed.program, p) << text;
          EXPECT_EQ(parsed.template_id, tpl.id);
          EXPECT_EQ(parsed.phrasing, static_cast<int>(j)) << text;
          ++n;
        }
      }
    }
  }
  EXPECT_GT(n, 400);
}

TEST(QuestionTemplatesTest, ParseForgivesCaseSpacingAndAliases) {
  const QuestionTemplates t = LoadDeployed();
  EXPECT_EQ(t.Parse("  is there A KEY in   the bin ").program,
            (Program{QuestionType::kExist, "key", ""}));
  EXPECT_EQ(t.Parse("Is there a scissors under the clock?").program,
            (Program{QuestionType::kSpatialYesNo, "scissors", "clock"}));
  EXPECT_EQ(t.Parse("How many scissors are in the bin?").program.a, "scissors");
}

TEST(QuestionTemplatesTest, MalformedQuestionsGiveClearErrors) {
  const QuestionTemplates t = LoadDeployed();
  try {
    t.Parse("Is there a banana in the bin?");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown object 'banana'"));
  }
  try {
    t.Parse("Where is my key?");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("matches no template"));
  }
  EXPECT_THROW(t.Parse(""), std::invalid_argument);
  EXPECT_THROW(t.Parse("Is there a pen under the pen?"), std::invalid_argument);
}

constexpr const char* kGood = R"(
version: 1
nouns:
  pen: {singular: pen, plural: pens}
templates:
  - {id: e, type: EXIST, phrasings: ["Is there {a A} in the bin?"]}
  - {id: c, type: COUNT, phrasings: ["How many {A+} are in the bin?"]}
  - {id: s, type: SPATIAL_YESNO, phrasings: ["Is there {a A} under the {B}?"]}
  - {id: w, type: SPATIAL_WHAT, phrasings: ["What is under the {A}?"]}
)";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

TEST(QuestionTemplatesTest, ValidationNamesTheBadKey) {
  EXPECT_EQ(Error(kGood), "");
  EXPECT_THAT(Error(Replace(kGood, "plural: pens", "plurl: pens")), HasSubstr("nouns.pen.plurl"));
  EXPECT_THAT(Error(Replace(kGood, "type: COUNT", "type: HOWMANY")),
              HasSubstr("templates[1].type"));
  EXPECT_THAT(Error(Replace(kGood, "under the {B}", "under the {C}")),
              HasSubstr("templates[2].phrasings[0]"));
  EXPECT_THAT(Error(Replace(kGood, "under the {B}", "under the table")), HasSubstr("A and B"));
  EXPECT_THAT(Error(Replace(kGood, "version: 1", "version: 2")), HasSubstr("'version'"));
  EXPECT_THAT(Error(Replace(kGood, "version: 1", "version: 1\ncolour: red")), HasSubstr("colour"));
  EXPECT_THAT(Error(Replace(kGood, "{singular: pen, plural: pens}",
                            "{singular: pen, plural: pens, article: the}")),
              HasSubstr("nouns.pen.article"));
  EXPECT_THAT(
      Error(Replace(
          kGood, "  - {id: w, type: SPATIAL_WHAT, phrasings: [\"What is under the {A}?\"]}\n", "")),
      HasSubstr("SPATIAL_WHAT"));
  EXPECT_THAT(Error("version: [1"), HasSubstr("YAML"));
  EXPECT_THROW(QuestionTemplates::Load("/nonexistent/q.yaml"), std::invalid_argument);
}

TEST(QuestionTemplatesTest, FingerprintIsStable) {
  const QuestionTemplates a = QuestionTemplates::FromYamlString(kGood);
  const QuestionTemplates b = QuestionTemplates::FromYamlString(kGood);
  EXPECT_EQ(a.Fingerprint(), b.Fingerprint());
  EXPECT_NE(a.Fingerprint(), LoadDeployed().Fingerprint());
}

}  // namespace
}  // namespace mqa::questions
