// The parser on a table of phrasings written by hand (not from
// deploy/question_templates.yaml), on rejections (each a ParseError that names
// what is supported), and on the canonical text.

#include "components/qa/core/question_parser.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "components/common/config/deploy_path.h"
#include "simulation/questions/question_templates.h"

namespace mqa::qa {
namespace {

using questions::Program;
using questions::QuestionType;
using ::testing::HasSubstr;

const QuestionParser& Parser() {
  static const QuestionParser* parser = new QuestionParser(
      LoadVocabulary(DeployPath("question_vocabulary.yaml"), DeployPath("catalogue.yaml")));
  return *parser;
}

Program Exist(const std::string& a) { return {QuestionType::kExist, a, ""}; }
Program Count(const std::string& a) { return {QuestionType::kCount, a, ""}; }
Program Under(const std::string& a, const std::string& b) {
  return {QuestionType::kSpatialYesNo, a, b};
}
Program What(const std::string& a) { return {QuestionType::kSpatialWhat, a, ""}; }

struct Phrasing {
  const char* text;
  Program program;
};

// ---- accepted phrasings -------------------------------------------------------------

const Phrasing kPhrasings[] = {
    // EXIST: openers, articles, case, punctuation, plurals, aliases, places.
    {"is there a key", Exist("key")},
    {"IS THERE A KEY IN THE BIN???", Exist("key")},
    {"Are there any pens in the box?", Exist("pen")},
    {"Do you see a wallet?", Exist("wallet")},
    {"Can you find an eraser in the container", Exist("eraser")},
    {"Tell me whether there's a calculator in the bin.", Exist("calculator")},
    {"Check if there is a bottle here", Exist("bottle")},
    {"Is a phone present?", Exist("phone")},
    {"Do you see a cellphone?", Exist("phone")},
    {"is there a mobile phone anywhere in the tray", Exist("phone")},
    {"Are there any mice?", Exist("mouse")},
    {"Is there a computer mouse?", Exist("mouse")},
    {"Is there a pair of scissors in the bin?", Exist("scissors")},
    {"Are there scissors?", Exist("scissors")},
    {"Please look for a screwdriver.", Exist("screwdriver")},
    {"Does the bin contain a mug?", Exist("cup")},
    {"Could you tell me if there are any books", Exist("book")},
    {"Any notebooks in the box?", Exist("notebook")},
    {"Have you seen a clock?", Exist("clock")},
    {"Is there at least one can?", Exist("can")},
    {"Can you spot a keyboard in the pile", Exist("keyboard")},
    {"  is   there a    KEY ", Exist("key")},
    {"Is there a key in there, please?", Exist("key")},
    {"I want to know whether or not there is a rubber in the bin", Exist("eraser")},
    {"Find a notepad", Exist("notebook")},
    {"Does a wallet exist in the box?", Exist("wallet")},
    // COUNT: openers, imperatives, irregular and phrase plurals.
    {"How many pens are in the bin?", Count("pen")},
    {"how many pens", Count("pen")},
    {"How many mice are there?", Count("mouse")},
    {"Count the pens", Count("pen")},
    {"Count the cups in the container.", Count("cup")},
    {"How many pairs of scissors are there?", Count("scissors")},
    {"Tell me how many keys there are", Count("key")},
    {"What's the number of books in the box", Count("book")},
    {"How many cans can you see?", Count("can")},
    {"How many bottles do you count?", Count("bottle")},
    {"Could you count the erasers please", Count("eraser")},
    {"what is the total number of phones here", Count("phone")},
    {"How many smartphones are in the bin", Count("phone")},
    {"Count how many calculators there are.", Count("calculator")},
    {"HOW MANY WALLETS ARE THERE IN THE BOX", Count("wallet")},
    {"How many screwdrivers are in the bin altogether?", Count("screwdriver")},
    // SPATIAL_YESNO: under and its synonyms, reference first or last.
    {"Is there a pen under the notebook?", Under("pen", "notebook")},
    {"is there a pen below the notebook", Under("pen", "notebook")},
    {"Is a key beneath the wallet?", Under("key", "wallet")},
    {"Is there a phone underneath the book", Under("phone", "book")},
    {"Is the pen covered by the notebook?", Under("pen", "notebook")},
    {"Is there a key hidden under the cup?", Under("key", "cup")},
    {"Is the notebook on top of a pen?", Under("pen", "notebook")},
    {"Is the book lying on a calculator?", Under("calculator", "book")},
    {"Does the keyboard cover a mouse?", Under("mouse", "keyboard")},
    {"Is the mug sitting on top of the eraser", Under("eraser", "cup")},
    {"Check if the phone is resting on a wallet.", Under("wallet", "phone")},
    {"Do you see any scissors under the keyboard?", Under("scissors", "keyboard")},
    {"Tell me whether a cellphone is hidden beneath the notebook", Under("phone", "notebook")},
    {"Is there a pen in the bin under the clock?", Under("pen", "clock")},
    {"Is the book covering the calculator?", Under("calculator", "book")},
    {"Is there a key lying under the book?", Under("key", "book")},
    // SPATIAL_WHAT: what/which, imperative, reference first or last, "anything".
    {"What is under the clock?", What("clock")},
    {"what's under the clock", What("clock")},
    {"What lies beneath the clock?", What("clock")},
    {"Find out what is under the clock", What("clock")},
    {"Which object is hidden under the keyboard?", What("keyboard")},
    {"What is the clock on top of?", What("clock")},
    {"What does the book cover?", What("book")},
    {"What is covered by the notebook?", What("notebook")},
    {"Is there anything under the mug?", What("cup")},
    {"Is anything hidden below the wallet?", What("wallet")},
    {"Tell me what is underneath the mobile phone", What("phone")},
    {"What is the book resting on?", What("book")},
    {"Is the calculator on top of anything?", What("calculator")},
    {"What\xE2\x80\x99s below the pair of scissors?", What("scissors")},
    {"whats under the clock", What("clock")},
    {"Are there any pens lying around?", Exist("pen")},
    {"Is there still a key somewhere in the tray?", Exist("key")},
    {"On top of which object is the pen?", What("pen")},
    {"Under the clock, what is there?", What("clock")},
    {"Beneath the book, is there a key?", Under("key", "book")},
    {"On top of the pen, is there a notebook?", Under("pen", "notebook")},
};

TEST(QuestionParserTest, PhrasingTable) {
  EXPECT_GE(std::size(kPhrasings), 60u);
  for (const Phrasing& p : kPhrasings) {
    try {
      EXPECT_EQ(Parser().Parse(p.text).Key(), p.program.Key()) << p.text;
    } catch (const ParseError& e) {
      ADD_FAILURE() << p.text << ": " << e.what();
    }
  }
}

// ---- rejections -----------------------------------------------------------------

struct Rejection {
  const char* text;
  ParseError::Kind kind;
  const char* problem;  // a substring of ParseError::problem()
};

const Rejection kRejections[] = {
    {"", ParseError::Kind::kEmpty, "empty"},
    {"  ?!  ", ParseError::Kind::kEmpty, "empty"},
    {"Is there a banana in the bin?", ParseError::Kind::kUnknownObject, "'banana'"},
    {"How many staplers are there?", ParseError::Kind::kUnknownObject, "'staplers'"},
    {"Is there a red pen?", ParseError::Kind::kUnknownObject, "name the object alone"},
    {"What is on top of the clock?", ParseError::Kind::kUnsupported, "on top of"},
    {"What is above the clock?", ParseError::Kind::kUnsupported, "above"},
    {"Is there a pen next to the cup?", ParseError::Kind::kUnsupported, "'next to'"},
    {"Is there a key in the cup?", ParseError::Kind::kUnsupported, "'in'"},
    {"How many pens are under the book?", ParseError::Kind::kUnsupported, "counting"},
    {"Is there no key in the bin?", ParseError::Kind::kUnsupported, "negated"},
    {"Isn't there a key?", ParseError::Kind::kUnsupported, "negated"},
    {"Is there a pen and a key?", ParseError::Kind::kUnsupported, "one object"},
    {"Are there three pens?", ParseError::Kind::kUnsupported, "given number"},
    {"Where is the pen?", ParseError::Kind::kUnsupported, "not one of the supported"},
    {"What is in the bin?", ParseError::Kind::kUnsupported, "not one of the supported"},
    {"pen", ParseError::Kind::kUnsupported, "not one of the supported"},
    {"How many?", ParseError::Kind::kMalformed, "no object"},
    {"Is there?", ParseError::Kind::kMalformed, "no object"},
    {"Is there a pen under?", ParseError::Kind::kMalformed, "needs an object on each side"},
    {"Hay un boligrafo en la caja?", ParseError::Kind::kNotEnglish, "English"},
    {"Gibt es einen Stift in der Kiste?", ParseError::Kind::kNotEnglish, "English"},
    {"Y a-t-il un stylo sous le cahier ?", ParseError::Kind::kNotEnglish, "English"},
    {"Gibt es einen Schl\xC3\xBC"
     "ssel?",
     ParseError::Kind::kNotEnglish, "English"},
    {"What is the pen hidden under?", ParseError::Kind::kUnsupported, "on top of"},
    {"Is the key under the book or the cup?", ParseError::Kind::kUnsupported, "one object"},
    {"Is the cup upside down?", ParseError::Kind::kUnknownObject, "'cup upside down'"},
    {"Under the clock, what is on it?", ParseError::Kind::kMalformed, "cannot read"},
    {"Under which object is the pen?", ParseError::Kind::kUnsupported, "on top of"},
    {"How many objects are in the bin?", ParseError::Kind::kUnsupported, "any object"},
    {"What's under it?", ParseError::Kind::kMalformed, "no object"},
};

TEST(QuestionParserTest, RejectionsNameTheProblemAndWhatIsSupported) {
  EXPECT_GE(std::size(kRejections), 15u);
  for (const Rejection& r : kRejections) {
    try {
      const Program p = Parser().Parse(r.text);
      ADD_FAILURE() << "'" << r.text << "' parsed as " << p.Key();
    } catch (const ParseError& e) {
      EXPECT_EQ(ParseErrorKindName(e.kind()), ParseErrorKindName(r.kind))
          << r.text << ": " << e.what();
      EXPECT_THAT(e.problem(), HasSubstr(r.problem)) << r.text;
      // Every message names the four forms and the categories.
      EXPECT_THAT(std::string(e.what()), HasSubstr("SPATIAL_WHAT")) << r.text;
      EXPECT_THAT(std::string(e.what()), HasSubstr("screwdriver")) << r.text;
    }
  }
}

TEST(QuestionParserTest, TooLongIsMalformed) {
  const std::string text = "Is there a " + std::string(600, 'x') + "?";
  try {
    Parser().Parse(text);
    ADD_FAILURE() << "parsed";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.kind(), ParseError::Kind::kMalformed);
  }
}

// ---- canonical text ------------------------------------------------------------

TEST(QuestionParserTest, CanonicalTextParsesBack) {
  EXPECT_EQ(Parser().CanonicalText(Count("mouse")), "How many mice are in the bin?");
  EXPECT_EQ(Parser().CanonicalText(Exist("eraser")), "Is there an eraser in the bin?");
  EXPECT_EQ(Parser().CanonicalText(Under("key", "scissors")),
            "Is there a key under the pair of scissors?");
  for (const std::string& c : Parser().vocabulary().categories()) {
    for (const Program& p : {Exist(c), Count(c), Under(c, "book"), What(c)}) {
      EXPECT_EQ(Parser().Parse(Parser().CanonicalText(p)).Key(), p.Key()) << c;
    }
  }
}

// The generator's own phrasings parse too (a check, not the table above).
TEST(QuestionParserTest, GeneratorTemplatesParse) {
  const auto templates = questions::QuestionTemplates::Load(DeployPath("question_templates.yaml"));
  for (const std::string& c : templates.Categories()) {
    for (const questions::Template& t : templates.templates()) {
      for (size_t i = 0; i < t.phrasings.size(); ++i) {
        Program p{t.type, c, t.type == QuestionType::kSpatialYesNo ? "clock" : ""};
        if (c == "clock" && !p.b.empty()) p.b = "book";
        const std::string text = templates.Render(p, static_cast<int>(i));
        try {
          EXPECT_EQ(Parser().Parse(text).Key(), p.Key()) << text;
        } catch (const ParseError& e) {
          ADD_FAILURE() << text << ": " << e.what();
        }
      }
    }
  }
}

}  // namespace
}  // namespace mqa::qa
