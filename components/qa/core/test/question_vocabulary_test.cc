// The vocabulary: names, regular and irregular plurals, aliases, and load
// errors that name the file, the line and the key.

#include "components/qa/core/question_vocabulary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "components/common/config/config.h"
#include "components/common/config/deploy_path.h"

namespace mqa::qa {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kCats = {"pen", "mouse", "scissors", "phone", "box", "battery"};

std::string ErrorOf(const std::string& yaml) {
  try {
    Vocabulary::FromYaml(yaml, "vocab.yaml", kCats);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(QuestionVocabularyTest, RegularPlurals) {
  EXPECT_EQ(RegularPlural("pen"), "pens");
  EXPECT_EQ(RegularPlural("box"), "boxes");
  EXPECT_EQ(RegularPlural("battery"), "batteries");
  EXPECT_EQ(RegularPlural("key"), "keys");
  EXPECT_EQ(RegularPlural("watch"), "watches");
  EXPECT_EQ(RegularPlural("mobile phone"), "mobile phones");
  EXPECT_EQ(RegularPlural("scissors"), "scissors");
}

TEST(QuestionVocabularyTest, NamesPluralsAndAliases) {
  const Vocabulary v = Vocabulary::FromYaml(
      "version: 1\ncategories:\n  mouse: {plural: mice, aliases: [computer mouse]}\n"
      "  scissors: {singular: pair of scissors, plural: pairs of scissors}\n"
      "  phone: {aliases: [cellphone]}\n",
      "vocab.yaml", kCats);
  EXPECT_EQ(v.FindCategory("pens"), "pen");
  EXPECT_EQ(v.FindCategory("boxes"), "box");
  EXPECT_EQ(v.FindCategory("mice"), "mouse");
  EXPECT_EQ(v.FindCategory("computer mice"), std::nullopt);  // irregular: not listed
  EXPECT_EQ(v.FindCategory("computer mouses"), "mouse");
  EXPECT_EQ(v.FindCategory("pair of scissors"), "scissors");
  EXPECT_EQ(v.FindCategory("pairs of scissors"), "scissors");
  EXPECT_EQ(v.FindCategory("cellphones"), "phone");
  EXPECT_EQ(v.FindCategory("banana"), std::nullopt);
  EXPECT_EQ(v.PluralOf("mouse"), "mice");
  EXPECT_EQ(v.PluralOf("pen"), "pens");
  EXPECT_EQ(v.SingularOf("scissors"), "pair of scissors");
  EXPECT_EQ(v.PluralOf("scissors"), "pairs of scissors");
}

TEST(QuestionVocabularyTest, ErrorsNameFileLineAndKey) {
  std::string e = ErrorOf("categories:\n  banana: {aliases: [plantain]}\n");
  EXPECT_THAT(e, HasSubstr("vocab.yaml:2"));
  EXPECT_THAT(e, HasSubstr("categories.banana"));
  EXPECT_THAT(e, HasSubstr("not a catalogue category"));
  e = ErrorOf("categories:\n  pen: {aliases: [Biro]}\n");
  EXPECT_THAT(e, HasSubstr("categories.pen.aliases"));
  EXPECT_THAT(e, HasSubstr("lower-case"));
  e = ErrorOf("categories:\n  pen: {aliases: [biro]}\n  phone:\n    aliases: [biro]\n");
  EXPECT_THAT(e, HasSubstr("vocab.yaml:4"));
  EXPECT_THAT(e, HasSubstr("already names category 'pen'"));
  e = ErrorOf("categories:\n  pen: {aliases: [mice]}\n  mouse: {plural: mice}\n");
  EXPECT_THAT(e, HasSubstr("categories.mouse.plural"));
  e = ErrorOf("categories:\n  pen: {alias: [biro]}\n");
  EXPECT_THAT(e, HasSubstr("categories.pen.alias"));
  e = ErrorOf("version: 2\n");
  EXPECT_THAT(e, HasSubstr("version"));
}

TEST(QuestionVocabularyTest, ShippedFileLoadsForEveryCatalogueCategory) {
  const Vocabulary v =
      LoadVocabulary(DeployPath("question_vocabulary.yaml"), DeployPath("catalogue.yaml"));
  EXPECT_EQ(v.categories().size(), 16u);
  EXPECT_EQ(v.FindCategory("mobile phone"), "phone");
  EXPECT_EQ(v.FindCategory("mugs"), "cup");
  EXPECT_EQ(v.FindCategory("mice"), "mouse");
  EXPECT_THROW(Vocabulary::LoadFile("/nonexistent/vocab.yaml", {"pen"}), ConfigError);
}

}  // namespace
}  // namespace mqa::qa
