#include "components/qa/core/question_parser.h"

#include <algorithm>
#include <optional>
#include <vector>

namespace mqa::qa {

using questions::Program;
using questions::QuestionType;

namespace {

constexpr size_t kMaxQuestionChars = 500;

// ---- word lists -------------------------------------------------------------------
// Every list is matched on whole words of the normalised text (lower case,
// letters and digits, single spaces); longer phrases are tried first.

// Politeness and embedding openers, stripped from the front until none applies.
const std::vector<std::string> kLeadOpeners = {"please",
                                               "hey",
                                               "hi",
                                               "hello",
                                               "robot",
                                               "ok",
                                               "okay",
                                               "so",
                                               "now",
                                               "and",
                                               "also",
                                               "quick question",
                                               "question",
                                               "excuse me",
                                               "sorry",
                                               "can you please",
                                               "could you please",
                                               "would you please",
                                               "can you tell me",
                                               "could you tell me",
                                               "would you tell me",
                                               "will you tell me",
                                               "can you say",
                                               "tell me",
                                               "i want to know",
                                               "i would like to know",
                                               "i d like to know",
                                               "i need to know",
                                               "i wonder",
                                               "i am wondering",
                                               "i m wondering",
                                               "i was wondering",
                                               "do you know",
                                               "let me know",
                                               "can you find out",
                                               "could you find out",
                                               "find out",
                                               "figure out",
                                               "work out",
                                               "check if",
                                               "check whether",
                                               "can you check if",
                                               "can you check whether",
                                               "could you check if",
                                               "could you check whether",
                                               "verify if",
                                               "verify whether",
                                               "see if",
                                               "see whether",
                                               "determine if",
                                               "determine whether",
                                               "whether or not",
                                               "whether",
                                               "if"};

// Trailing politeness, stripped from the end.
const std::vector<std::string> kTrailers = {
    "please",          "thanks",      "thank you",    "for me",
    "or not",          "right now",   "now",          "at the moment",
    "currently",       "at all",      "if any",       "if anything",
    "by any chance",   "do you know", "do you think", "can you tell",
    "can you tell me", "in total",    "altogether",   "in all",
    "all together",    "overall",     "lying around", "around"};

// Nouns that mean the bin ("in the box", "inside the container").
const std::vector<std::string> kPlaceNouns = {"bin",   "box",     "container", "tray",
                                              "pile",  "clutter", "scene",     "workspace",
                                              "image", "picture", "heap",      "mess"};

// Relations: "under" and its synonyms (A rel B: A is under B) ...
const std::vector<std::string> kUnderPhrases = {"hidden underneath",
                                                "hidden beneath",
                                                "hidden below",
                                                "hidden under",
                                                "hiding underneath",
                                                "hiding beneath",
                                                "hiding below",
                                                "hiding under",
                                                "lying underneath",
                                                "lying beneath",
                                                "lying below",
                                                "lying under",
                                                "lies underneath",
                                                "lies beneath",
                                                "lies below",
                                                "lies under",
                                                "lie beneath",
                                                "lie under",
                                                "sitting under",
                                                "sits under",
                                                "located under",
                                                "located beneath",
                                                "located below",
                                                "placed under",
                                                "buried under",
                                                "buried beneath",
                                                "tucked under",
                                                "stuck under",
                                                "trapped under",
                                                "covered up by",
                                                "covered by",
                                                "concealed by",
                                                "hidden by",
                                                "obscured by",
                                                "underneath",
                                                "beneath",
                                                "below",
                                                "under"};
// ... the inverse (A rel B: B is under A) ...
const std::vector<std::string> kOverPhrases = {"lying on top of",
                                               "sitting on top of",
                                               "resting on top of",
                                               "placed on top of",
                                               "stacked on top of",
                                               "located on top of",
                                               "lying on",
                                               "sitting on",
                                               "resting on",
                                               "placed on",
                                               "stacked on",
                                               "located on",
                                               "lies on",
                                               "sits on",
                                               "rests on",
                                               "lie on",
                                               "sit on",
                                               "rest on",
                                               "on top of",
                                               "on",
                                               "above",
                                               "over",
                                               "atop",
                                               "covering",
                                               "covers",
                                               "cover",
                                               "hiding",
                                               "hides",
                                               "hide",
                                               "concealing",
                                               "conceals",
                                               "conceal"};
// ... and relations we do not answer.
const std::vector<std::string> kOtherRelations = {
    "next to",   "near",     "nearby",      "close to",       "beside",
    "besides",   "behind",   "in front of", "to the left of", "to the right of",
    "left of",   "right of", "between",     "inside",         "in",
    "within",    "around",   "touching",    "against",        "adjacent to",
    "alongside", "beside of"};

// Openers of a yes/no existence question (also stripped from a spatial left side).
std::vector<std::string> MakeExistOpeners() {
  std::vector<std::string> v = {"is there",
                                "are there",
                                "there is",
                                "there are",
                                "do you see",
                                "can you see",
                                "could you see",
                                "can i see",
                                "do you find",
                                "can you find",
                                "could you find",
                                "will you find",
                                "would you find",
                                "will i find",
                                "would i find",
                                "can i find",
                                "can you spot",
                                "do you spot",
                                "can you locate",
                                "could you locate",
                                "can you detect",
                                "do you detect",
                                "do you notice",
                                "do you have",
                                "do we have",
                                "do i have",
                                "have you seen",
                                "have you found",
                                "have you spotted",
                                "did you see",
                                "did you find",
                                "does it contain",
                                "find me",
                                "find",
                                "locate",
                                "look for",
                                "search for",
                                "check for",
                                "spot",
                                "is",
                                "are",
                                "does",
                                "do",
                                "any"};
  for (const std::string& place : kPlaceNouns) {
    for (const char* verb : {"contain", "have", "hold", "include"}) {
      for (const char* det : {"the", "this", "your", "that"}) {
        v.push_back(std::string("does ") + det + " " + place + " " + verb);
      }
    }
  }
  return v;
}
const std::vector<std::string> kExistOpeners = MakeExistOpeners();

// Openers of a count question (the object follows).
const std::vector<std::string> kCountOpeners = {"how many of the",
                                                "how many",
                                                "count how many",
                                                "can you count how many",
                                                "can you count",
                                                "could you count",
                                                "please count",
                                                "count all of the",
                                                "count all the",
                                                "count all",
                                                "count up",
                                                "count",
                                                "what is the total number of",
                                                "what is the number of",
                                                "what is the count of",
                                                "what number of",
                                                "the total number of",
                                                "the number of",
                                                "number of",
                                                "the count of",
                                                "give me the number of",
                                                "give me the count of",
                                                "give the number of",
                                                "tell the number of"};

// Determiners and quantifiers before an object.
const std::vector<std::string> kDeterminers = {
    "at least one", "all of the", "any of the", "one of the", "a",     "an",      "the",  "any",
    "some",         "one",        "single",     "all",        "these", "those",   "this", "that",
    "my",           "your",       "our",        "of",         "other", "another", "more", "still",
    "really",       "actually",   "even",       "perhaps",    "maybe"};

// Words after an object that do not change the question ("pens are there").
const std::vector<std::string> kTailWords = {
    "are",      "is",        "there",    "do",      "does",    "did",    "can",       "could",
    "will",     "would",     "you",      "i",       "we",      "see",    "count",     "find",
    "found",    "seen",      "counted",  "have",    "has",     "be",     "exist",     "exists",
    "existing", "lie",       "lying",    "visible", "present", "spot",   "spotted",   "detect",
    "notice",   "think",     "total",    "left",    "sitting", "hidden", "around",    "located",
    "placed",   "somewhere", "anywhere", "that",    "which",   "to",     "been",      "it",
    "contain",  "contains",  "got",      "resting", "kept",    "stored", "altogether"};

// Words a "what" side may hold ("what object is", "which things are there").
const std::vector<std::string> kWhatWords = {
    "what",       "which",   "is",        "are",       "does",   "do",       "object", "objects",
    "thing",      "things",  "item",      "items",     "kind",   "type",     "sort",   "category",
    "categories", "of",      "exactly",   "there",     "lies",   "lie",      "sits",   "sit",
    "lying",      "sitting", "hidden",    "located",   "placed", "kept",     "stored", "resting",
    "found",      "be",      "can",       "could",     "you",    "see",      "find",   "the",
    "one",        "ones",    "currently", "precisely", "else",   "actually", "right",  "now"};

// An object slot that means "some object" ("is there anything under the clock").
const std::vector<std::string> kAnythingWords = {
    "anything", "something", "object",        "objects",      "thing",      "things",     "item",
    "items",    "stuff",     "other objects", "other things", "any object", "any objects"};

const std::vector<std::string> kNegations = {"not",     "no",      "none",    "never",
                                             "without", "nothing", "nowhere", "neither"};
const std::vector<std::string> kConjunctions = {"and", "or", "nor", "but", "plus", "versus"};
const std::vector<std::string> kNumberWords = {
    "two",     "three", "four",   "five",     "six",    "seven", "eight",
    "nine",    "ten",   "eleven", "twelve",   "twenty", "zero",  "dozen",
    "several", "many",  "few",    "multiple", "couple", "both",  "most"};

// ---- text helpers -----------------------------------------------------------------

std::vector<std::string> ByLengthDesc(std::vector<std::string> v) {
  std::stable_sort(v.begin(), v.end(),
                   [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  return v;
}

bool Contains(const std::vector<std::string>& v, std::string_view s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::vector<std::string> Words(std::string_view s) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < s.size()) {
    const size_t j = std::min(s.find(' ', i), s.size());
    if (j > i) out.emplace_back(s.substr(i, j - i));
    i = j + 1;
  }
  return out;
}

std::string Join(const std::vector<std::string>& words, size_t from, size_t to) {
  std::string out;
  for (size_t i = from; i < to; ++i) out += (out.empty() ? "" : " ") + words[i];
  return out;
}

// True when `s` begins with the whole words of `prefix`; removes them.
bool StripPrefix(std::string& s, std::string_view prefix) {
  if (s.size() < prefix.size() || s.compare(0, prefix.size(), prefix) != 0) return false;
  if (s.size() == prefix.size()) {
    s.clear();
    return true;
  }
  if (s[prefix.size()] != ' ') return false;
  s.erase(0, prefix.size() + 1);
  return true;
}

bool StripSuffix(std::string& s, std::string_view suffix) {
  if (s.size() < suffix.size() || s.compare(s.size() - suffix.size(), suffix.size(), suffix)) {
    return false;
  }
  if (s.size() == suffix.size()) {
    s.clear();
    return true;
  }
  if (s[s.size() - suffix.size() - 1] != ' ') return false;
  s.erase(s.size() - suffix.size() - 1);
  return true;
}

// Strips the first matching prefix of `list` (longest first); returns it or "".
std::string StripAnyPrefix(std::string& s, const std::vector<std::string>& sorted_list) {
  for (const std::string& p : sorted_list) {
    if (StripPrefix(s, p)) return p;
  }
  return "";
}

bool StripAnySuffix(std::string& s, const std::vector<std::string>& sorted_list) {
  for (const std::string& p : sorted_list) {
    if (StripSuffix(s, p)) return true;
  }
  return false;
}

// Removes every whole-word occurrence of `phrase`.
void RemoveAll(std::string& s, std::string_view phrase) {
  std::string padded = " " + s + " ";
  const std::string needle = " " + std::string(phrase) + " ";
  for (size_t pos = padded.find(needle); pos != std::string::npos; pos = padded.find(needle)) {
    padded.replace(pos, needle.size(), " ");
  }
  std::string out;
  for (const std::string& w : Words(padded)) out += (out.empty() ? "" : " ") + w;
  s = out;
}

// A relation phrase found in the text, with what lies left and right of it.
struct RelationMatch {
  enum class Kind { kUnder, kOver, kOther } kind = Kind::kOther;
  std::string phrase, left, right;
};

// The first relation phrase (scanning words left to right, longest phrase at
// each word); nullopt when there is none.
std::optional<RelationMatch> FindRelation(const std::string& s) {
  static const std::vector<std::pair<RelationMatch::Kind, std::vector<std::string>>> lists = {
      {RelationMatch::Kind::kUnder, ByLengthDesc(kUnderPhrases)},
      {RelationMatch::Kind::kOver, ByLengthDesc(kOverPhrases)},
      {RelationMatch::Kind::kOther, ByLengthDesc(kOtherRelations)}};
  std::vector<size_t> starts;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != ' ' && (i == 0 || s[i - 1] == ' ')) starts.push_back(i);
  }
  for (const size_t i : starts) {
    std::optional<RelationMatch> best;
    for (const auto& [kind, phrases] : lists) {
      for (const std::string& p : phrases) {
        if (s.compare(i, p.size(), p) != 0) continue;
        if (i + p.size() != s.size() && s[i + p.size()] != ' ') continue;
        if (!best || p.size() > best->phrase.size()) best = RelationMatch{kind, p, "", ""};
        break;  // the longest of this list at this word
      }
    }
    if (best) {
      best->left = i == 0 ? "" : s.substr(0, i - 1);
      const size_t end = i + best->phrase.size();
      best->right = end >= s.size() ? "" : s.substr(end + 1);
      return best;
    }
  }
  return std::nullopt;
}

// A word of any list above, of the vocabulary, or a common question word.
bool IsEnglishWord(const std::string& word, const Vocabulary& vocabulary) {
  static const std::vector<std::string> words = [] {
    std::vector<std::string> all = {"how",   "many",    "what",  "which",  "where", "who",  "why",
                                    "when",  "it",      "me",    "up",     "top",   "us",   "red",
                                    "big",   "small",   "color", "colour", "bin",   "box",  "tell",
                                    "check", "whether", "find",  "out",    "see",   "count"};
    for (const auto* list :
         {&kLeadOpeners, &kTrailers, &kPlaceNouns, &kUnderPhrases, &kOverPhrases, &kOtherRelations,
          &kExistOpeners, &kCountOpeners, &kDeterminers, &kTailWords, &kWhatWords, &kAnythingWords,
          &kNegations, &kConjunctions, &kNumberWords}) {
      for (const std::string& phrase : *list) {
        for (const std::string& w : Words(phrase)) all.push_back(w);
      }
    }
    std::sort(all.begin(), all.end());
    return all;
  }();
  if (std::binary_search(words.begin(), words.end(), word)) return true;
  for (const auto& [form, category] : vocabulary.forms()) {
    for (const std::string& w : Words(form)) {
      if (w == word) return true;
    }
  }
  return false;
}

bool IsAnything(const std::string& phrase) { return Contains(kAnythingWords, phrase); }

}  // namespace

// ---- errors -------------------------------------------------------------------

ParseError::ParseError(Kind kind, const std::string& problem, const std::string& supported)
    : std::invalid_argument(problem + ". " + supported), kind_(kind), problem_(problem) {}

std::string_view ParseErrorKindName(ParseError::Kind kind) {
  switch (kind) {
    case ParseError::Kind::kEmpty:
      return "empty";
    case ParseError::Kind::kNotEnglish:
      return "not_english";
    case ParseError::Kind::kUnknownObject:
      return "unknown_object";
    case ParseError::Kind::kUnsupported:
      return "unsupported";
    case ParseError::Kind::kMalformed:
      return "malformed";
  }
  return "unknown";
}

// ---- the parser ---------------------------------------------------------------------

QuestionParser::QuestionParser(Vocabulary vocabulary) : vocabulary_(std::move(vocabulary)) {}

std::string QuestionParser::SupportedSummary() const {
  std::string cats;
  for (const std::string& c : vocabulary_.categories()) cats += (cats.empty() ? "" : ", ") + c;
  return "Supported questions (in English): 'Is there a <object> in the bin?' (EXIST), "
         "'How many <objects> are in the bin?' (COUNT), 'Is there a <object> under the "
         "<object>?' (SPATIAL_YESNO), 'What is under the <object>?' (SPATIAL_WHAT); objects: " +
         cats;
}

std::string QuestionParser::CanonicalText(const Program& program) const {
  auto with_article = [&](const std::string& category) {
    const std::string one = vocabulary_.SingularOf(category);
    const bool vowel = !one.empty() && std::string_view("aeiou").find(one[0]) != std::string::npos;
    return std::string(vowel ? "an " : "a ") + one;
  };
  switch (program.type) {
    case QuestionType::kExist:
      return "Is there " + with_article(program.a) + " in the bin?";
    case QuestionType::kCount:
      return "How many " + vocabulary_.PluralOf(program.a) + " are in the bin?";
    case QuestionType::kSpatialYesNo:
      return "Is there " + with_article(program.a) + " under the " +
             vocabulary_.SingularOf(program.b) + "?";
    case QuestionType::kSpatialWhat:
      return "What is under the " + vocabulary_.SingularOf(program.a) + "?";
  }
  return "";
}

Program QuestionParser::Parse(std::string_view raw) const {
  const std::string supported = SupportedSummary();
  auto fail = [&](ParseError::Kind kind, const std::string& problem) -> ParseError {
    return ParseError(kind, problem, supported);
  };
  if (raw.size() > kMaxQuestionChars) {
    throw fail(ParseError::Kind::kMalformed,
               "the question is too long (" + std::to_string(raw.size()) + " characters, at most " +
                   std::to_string(kMaxQuestionChars) + ")");
  }

  // Normalise: typographic quotes to ASCII, non-ASCII rejected, lower case,
  // contractions expanded, punctuation to spaces, single spaces.
  std::string text(raw);
  for (const char* quote : {"\xE2\x80\x98", "\xE2\x80\x99", "\xE2\x80\x9C", "\xE2\x80\x9D"}) {
    for (size_t p = text.find(quote); p != std::string::npos; p = text.find(quote)) {
      text.replace(p, 3, "'");
    }
  }
  for (size_t p = text.find("\xC2\xA0"); p != std::string::npos; p = text.find("\xC2\xA0")) {
    text.replace(p, 2, " ");
  }
  for (const char c : text) {
    if (static_cast<unsigned char>(c) >= 0x80) {
      throw fail(ParseError::Kind::kNotEnglish, "the question has non-English letters ('" +
                                                    std::string(raw) +
                                                    "'); only English questions are supported");
    }
  }
  std::string s;
  for (const char c : text) {
    const char l = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    const bool word = (l >= 'a' && l <= 'z') || (l >= '0' && l <= '9') || l == '\'';
    s += word ? l : ' ';
  }
  {
    // Contractions: "what's" -> "what is", "isn't" -> "is not", "i'd" -> "i d".
    std::string out;
    for (std::string w : Words(s)) {
      // Without the apostrophe, as people type: "whats", "theres", "isnt".
      static const std::vector<std::pair<std::string, std::string>> bare = {
          {"whats", "what is"},   {"theres", "there is"}, {"wheres", "where is"},
          {"isnt", "is not"},     {"arent", "are not"},   {"dont", "do not"},
          {"doesnt", "does not"}, {"cant", "can not"},    {"whatre", "what are"}};
      for (const auto& [from, to] : bare) {
        if (w == from) w = to;
      }
      if (w.size() > 3 && w.compare(w.size() - 3, 3, "n't") == 0) {
        w = (w == "can't" ? "can" : w == "won't" ? "will" : w.substr(0, w.size() - 3)) + " not";
      } else if (w.size() > 2 && w.compare(w.size() - 2, 2, "'s") == 0) {
        w = w.substr(0, w.size() - 2) + " is";
      } else if (w.size() > 3 && w.compare(w.size() - 3, 3, "'re") == 0) {
        w = w.substr(0, w.size() - 3) + " are";
      }
      for (char& c : w) {
        if (c == '\'') c = ' ';
      }
      out += " " + w;
    }
    s.clear();
    for (const std::string& w : Words(out)) s += (s.empty() ? "" : " ") + w;
  }
  if (s.empty()) {
    throw fail(ParseError::Kind::kEmpty, "the question is empty");
  }
  const std::string normalised = s;

  // Another language in ASCII ("hay un boligrafo en la caja"): most words unknown.
  {
    size_t known = 0;
    const std::vector<std::string> words = Words(s);
    for (const std::string& w : words) known += IsEnglishWord(w, vocabulary_) ? 1 : 0;
    if (2 * known < words.size()) {
      throw fail(ParseError::Kind::kNotEnglish,
                 "'" + normalised +
                     "' does not read as English; only English questions are "
                     "supported");
    }
  }

  // Openers and trailers, then every way of saying "in the bin".
  static const std::vector<std::string> lead = ByLengthDesc(kLeadOpeners);
  static const std::vector<std::string> trail = ByLengthDesc(kTrailers);
  for (bool changed = true; changed;) {
    changed = !StripAnyPrefix(s, lead).empty();
    changed = StripAnySuffix(s, trail) || changed;
  }
  for (const std::string& place : kPlaceNouns) {
    for (const char* prep : {"in", "inside", "within", "among", "from", "of", "into"}) {
      for (const char* det :
           {"the whole ", "the entire ", "the ", "this ", "that ", "your ", "my ", "our ", ""}) {
        RemoveAll(s, std::string(prep) + " " + det + place);
      }
    }
  }
  for (const char* place : {"in there", "in here", "here", "anywhere", "somewhere", "in it"}) {
    RemoveAll(s, place);
  }
  for (bool changed = true; changed;) {
    changed = !StripAnyPrefix(s, lead).empty();
    changed = StripAnySuffix(s, trail) || changed;
  }
  if (s.empty()) {
    throw fail(ParseError::Kind::kMalformed, "'" + normalised + "' asks nothing about an object");
  }

  // Negations and several objects at once are refused, never half-answered.
  for (const std::string& w : Words(s)) {
    if (Contains(kNegations, w)) {
      throw fail(ParseError::Kind::kUnsupported,
                 "negated questions ('" + w + "' in '" + normalised + "') are not supported");
    }
    if (Contains(kConjunctions, w)) {
      throw fail(ParseError::Kind::kUnsupported,
                 "one question about one object (or one pair) at a time: '" + w + "' in '" +
                     normalised + "'");
    }
  }

  // An object slot -> category, or ParseError naming the words.
  static const std::vector<std::string> dets = ByLengthDesc(kDeterminers);
  auto resolve_or_anything = [&](std::string phrase, bool allow_anything) -> std::string {
    for (;;) {
      if (const auto c = vocabulary_.FindCategory(phrase)) return *c;
      if (allow_anything && IsAnything(phrase)) return "";
      if (!StripAnyPrefix(phrase, dets).empty()) continue;
      const std::vector<std::string> w = Words(phrase);
      if (!w.empty() && Contains(kTailWords, w.back())) {
        phrase = Join(w, 0, w.size() - 1);
        continue;
      }
      break;
    }
    if (phrase.empty()) {
      throw fail(ParseError::Kind::kMalformed, "no object named in '" + normalised + "'");
    }
    if (IsAnything(phrase)) {
      throw fail(ParseError::Kind::kUnsupported,
                 "asking about any object at all ('" + phrase +
                     "') is not supported here; name one of the objects");
    }
    const std::vector<std::string> w = Words(phrase);
    const bool digits = w[0].find_first_not_of("0123456789") == std::string::npos;
    if (digits || Contains(kNumberWords, w[0])) {
      throw fail(ParseError::Kind::kUnsupported, "questions about a given number of objects ('" +
                                                     phrase +
                                                     "') are not supported; ask 'How many ...?'");
    }
    for (size_t i = 1; i < w.size(); ++i) {
      if (const auto c = vocabulary_.FindCategory(Join(w, i, w.size()))) {
        throw fail(ParseError::Kind::kUnknownObject,
                   "unknown object '" + phrase +
                       "': descriptions (colour, size, owner) are not supported; name the "
                       "object alone, e.g. '" +
                       Join(w, i, w.size()) + "'");
      }
    }
    throw fail(ParseError::Kind::kUnknownObject, "unknown object '" + phrase + "'");
  };
  auto resolve = [&](const std::string& phrase) { return resolve_or_anything(phrase, false); };
  auto starts_with_what = [](const std::string& t) {
    std::string c = t;
    return StripPrefix(c, "what") || StripPrefix(c, "which");
  };
  auto is_count = [](const std::string& t) {
    static const std::vector<std::string> openers = ByLengthDesc(kCountOpeners);
    std::string c = t;
    return !StripAnyPrefix(c, openers).empty();
  };
  const std::string above_refusal =
      "questions about what is on top of (above) an object are not supported; ask what is "
      "under it";

  // Spatial questions: a relation splits the text into two sides.
  if (const std::optional<RelationMatch> rel = FindRelation(s)) {
    if (rel->kind == RelationMatch::Kind::kOther) {
      throw fail(ParseError::Kind::kUnsupported,
                 "the relation '" + rel->phrase +
                     "' is not supported (only 'under' and its "
                     "synonyms, or 'on top of' with the objects swapped)");
    }
    if (is_count(rel->left)) {
      throw fail(ParseError::Kind::kUnsupported,
                 "counting objects " + rel->phrase +
                     " another is not supported; ask 'What is "
                     "under the <object>?' or 'How many <objects> are in the bin?'");
    }
    const bool under = rel->kind == RelationMatch::Kind::kUnder;
    static const std::vector<std::string> what_words = ByLengthDesc(kWhatWords);
    static const std::vector<std::string> exist = ByLengthDesc(kExistOpeners);
    // Fronted: "Under which object is the pen?" asks what is above the pen.
    if (rel->left.empty() && starts_with_what(rel->right)) {
      if (under) throw fail(ParseError::Kind::kUnsupported, above_refusal);
      std::string subject = rel->right;
      while (!vocabulary_.FindCategory(subject) && !StripAnyPrefix(subject, what_words).empty()) {
      }
      return Program{QuestionType::kSpatialWhat, resolve(subject), ""};
    }
    // Fronted: "Under the clock, what is there?", "Beneath the book, is there a key?".
    if (rel->left.empty()) {
      const std::vector<std::string> w = Words(rel->right);
      for (size_t k = 1; k < w.size(); ++k) {
        if (!Contains({"what", "which", "is", "are", "do", "does", "can", "could"}, w[k])) {
          continue;
        }
        const std::string reference = resolve(Join(w, 0, k));
        std::string rest = Join(w, k, w.size());
        if (starts_with_what(rest)) {
          while (!StripAnyPrefix(rest, what_words).empty()) {
          }
          if (!rest.empty()) {
            throw fail(ParseError::Kind::kMalformed,
                       "cannot read '" + rest + "' in '" + normalised + "'");
          }
          if (!under) throw fail(ParseError::Kind::kUnsupported, above_refusal);
          return Program{QuestionType::kSpatialWhat, reference, ""};
        }
        StripAnyPrefix(rest, exist);
        const std::string other = resolve_or_anything(rest, true);
        if (!under) {
          // "On top of the pen, is there a book?": the pen is under the book.
          if (other.empty()) throw fail(ParseError::Kind::kUnsupported, above_refusal);
          return Program{QuestionType::kSpatialYesNo, reference, other};
        }
        if (other.empty()) return Program{QuestionType::kSpatialWhat, reference, ""};
        return Program{QuestionType::kSpatialYesNo, other, reference};
      }
    }
    // "What ... under X?" / "What is X on top of?" / "What does X cover?"
    if (starts_with_what(rel->left)) {
      if (!rel->right.empty()) {
        if (!under) throw fail(ParseError::Kind::kUnsupported, above_refusal);
        std::string rest = rel->left;
        while (!StripAnyPrefix(rest, what_words).empty()) {
        }
        if (!rest.empty()) {
          throw fail(ParseError::Kind::kMalformed,
                     "cannot read '" + rest + "' in '" + normalised + "'");
        }
        return Program{QuestionType::kSpatialWhat, resolve(rel->right), ""};
      }
      if (under) throw fail(ParseError::Kind::kUnsupported, above_refusal);
      std::string subject = rel->left;
      for (;;) {
        if (vocabulary_.FindCategory(subject)) break;
        if (StripAnyPrefix(subject, what_words).empty()) break;
      }
      return Program{QuestionType::kSpatialWhat, resolve(subject), ""};
    }
    // Yes/no: "Is there a pen under the book?", "Is the book on top of a pen?".
    std::string left = rel->left;
    StripAnyPrefix(left, exist);
    if (left.empty() || rel->right.empty()) {
      throw fail(ParseError::Kind::kMalformed,
                 "'" + rel->phrase + "' needs an object on each side in '" + normalised + "'");
    }
    const std::string l = resolve_or_anything(left, true);
    const std::string r = resolve_or_anything(rel->right, true);
    if (l.empty() && r.empty()) {
      throw fail(ParseError::Kind::kMalformed, "no object named in '" + normalised + "'");
    }
    if (under) {
      if (r.empty()) throw fail(ParseError::Kind::kUnsupported, above_refusal);
      if (l.empty()) return Program{QuestionType::kSpatialWhat, r, ""};
      return Program{QuestionType::kSpatialYesNo, l, r};
    }
    if (l.empty()) throw fail(ParseError::Kind::kUnsupported, above_refusal);
    if (r.empty()) return Program{QuestionType::kSpatialWhat, l, ""};
    return Program{QuestionType::kSpatialYesNo, r, l};
  }

  // Counting: "How many pens are there?", "Count the pens", "the number of pens".
  {
    static const std::vector<std::string> openers = ByLengthDesc(kCountOpeners);
    std::string rest = s;
    if (!StripAnyPrefix(rest, openers).empty()) {
      return Program{QuestionType::kCount, resolve(rest), ""};
    }
  }
  if (starts_with_what(s)) {
    throw fail(ParseError::Kind::kUnsupported,
               "'" + normalised +
                   "' is not one of the supported questions (listing what is in "
                   "the bin is not supported)");
  }
  // Existence: "Is there a key?", "Do you see any mice?", "Look for a wallet".
  {
    static const std::vector<std::string> openers = ByLengthDesc(kExistOpeners);
    std::string rest = s;
    if (!StripAnyPrefix(rest, openers).empty()) {
      if (rest.empty()) {
        throw fail(ParseError::Kind::kMalformed, "no object named in '" + normalised + "'");
      }
      return Program{QuestionType::kExist, resolve(rest), ""};
    }
  }
  throw fail(ParseError::Kind::kUnsupported,
             "'" + normalised + "' is not one of the supported questions");
}

}  // namespace mqa::qa
