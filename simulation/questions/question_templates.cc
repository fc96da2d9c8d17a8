#include "simulation/questions/question_templates.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace mqa::questions {
namespace {

[[noreturn]] void Fail(const std::string& key, const std::string& what) {
  throw std::invalid_argument("question templates: '" + key + "': " + what);
}

void CheckKeys(const YAML::Node& node, const std::string& where,
               const std::set<std::string>& allowed) {
  if (!node.IsMap()) Fail(where, "must be a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (allowed.count(key) == 0) Fail(where + "." + key, "unknown key");
  }
}

std::string GetString(const YAML::Node& node, const std::string& key, const std::string& where) {
  const YAML::Node v = node[key];
  if (!v) Fail(where + "." + key, "missing");
  if (!v.IsScalar() || v.as<std::string>().empty())
    Fail(where + "." + key, "must be a non-empty string");
  return v.as<std::string>();
}

// Lower case, runs of space collapsed, trailing '?', '.' and spaces removed.
std::string Normalize(std::string_view text) {
  std::string out;
  bool space = false;
  for (const char c : text) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  while (!out.empty() && (out.back() == '?' || out.back() == '.' || out.back() == ' '))
    out.pop_back();
  return out;
}

// Lower case with runs of white space collapsed to one space (ends kept).
std::string CollapseLower(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (out.empty() || out.back() != ' ') out += ' ';
      continue;
    }
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

// A phrasing split into literal text and placeholders.
struct Piece {
  bool is_slot = false;
  std::string text;  // literal, or slot name: "a A", "A", "A+", "a B", "B", "B+"
};

std::vector<Piece> Split(const std::string& phrasing, const std::string& where) {
  std::vector<Piece> pieces;
  size_t i = 0;
  while (i < phrasing.size()) {
    const size_t open = phrasing.find('{', i);
    if (open == std::string::npos) {
      pieces.push_back({false, phrasing.substr(i)});
      break;
    }
    if (open > i) pieces.push_back({false, phrasing.substr(i, open - i)});
    const size_t close = phrasing.find('}', open);
    if (close == std::string::npos) Fail(where, "unclosed '{' in \"" + phrasing + "\"");
    const std::string slot = phrasing.substr(open + 1, close - open - 1);
    static const std::set<std::string> kSlots = {"a A", "A", "A+", "a B", "B", "B+"};
    if (kSlots.count(slot) == 0) Fail(where, "unknown placeholder {" + slot + "}");
    pieces.push_back({true, slot});
    i = close + 1;
  }
  return pieces;
}

char SlotObject(const std::string& slot) {
  return slot.back() == '+' ? slot[slot.size() - 2] : slot.back();
}

}  // namespace

QuestionTemplates QuestionTemplates::Load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("question templates: cannot read '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return FromYamlString(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

QuestionTemplates QuestionTemplates::FromYamlString(const std::string& yaml) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("question templates: YAML syntax: ") + e.what());
  }
  CheckKeys(root, "(root)", {"version", "nouns", "templates"});
  if (!root["version"] || root["version"].as<std::string>() != "1") Fail("version", "must be 1");
  QuestionTemplates t;
  const YAML::Node nouns = root["nouns"];
  if (!nouns || !nouns.IsMap() || nouns.size() == 0) Fail("nouns", "must be a non-empty mapping");
  for (const auto& kv : nouns) {
    const std::string category = kv.first.as<std::string>();
    const std::string where = "nouns." + category;
    CheckKeys(kv.second, where, {"singular", "plural", "article", "aliases"});
    Noun n;
    n.singular = GetString(kv.second, "singular", where);
    n.plural = GetString(kv.second, "plural", where);
    n.article = kv.second["article"] ? GetString(kv.second, "article", where) : "a";
    if (n.article != "a" && n.article != "an") Fail(where + ".article", "must be 'a' or 'an'");
    if (const YAML::Node aliases = kv.second["aliases"]) {
      if (!aliases.IsSequence()) Fail(where + ".aliases", "must be a list");
      for (const auto& a : aliases) n.aliases.push_back(Normalize(a.as<std::string>()));
    }
    t.nouns_[category] = n;
  }
  // Noun phrases must be unambiguous for the parser.
  std::map<std::string, std::string> phrase_owner;
  for (const auto& [category, n] : t.nouns_) {
    std::vector<std::string> forms = n.aliases;
    forms.push_back(Normalize(n.singular));
    forms.push_back(Normalize(n.plural));
    for (const std::string& f : forms) {
      const auto [it, inserted] = phrase_owner.emplace(f, category);
      if (!inserted && it->second != category) {
        Fail("nouns." + category, "phrase '" + f + "' is also used by '" + it->second + "'");
      }
    }
  }
  const YAML::Node templates = root["templates"];
  if (!templates || !templates.IsSequence()) Fail("templates", "must be a list");
  std::set<std::string> ids;
  std::set<QuestionType> types;
  for (size_t i = 0; i < templates.size(); ++i) {
    const std::string where = "templates[" + std::to_string(i) + "]";
    CheckKeys(templates[i], where, {"id", "type", "phrasings"});
    Template tpl;
    tpl.id = GetString(templates[i], "id", where);
    if (!ids.insert(tpl.id).second) Fail(where + ".id", "duplicate id '" + tpl.id + "'");
    try {
      tpl.type = ParseTypeName(GetString(templates[i], "type", where));
    } catch (const std::invalid_argument& e) {
      Fail(where + ".type", e.what());
    }
    if (!types.insert(tpl.type).second) Fail(where + ".type", "second template for this type");
    const YAML::Node phrasings = templates[i]["phrasings"];
    if (!phrasings || !phrasings.IsSequence() || phrasings.size() == 0) {
      Fail(where + ".phrasings", "must be a non-empty list");
    }
    for (size_t j = 0; j < phrasings.size(); ++j) {
      const std::string pw = where + ".phrasings[" + std::to_string(j) + "]";
      const std::string p = phrasings[j].as<std::string>();
      std::set<char> used;
      for (const Piece& piece : Split(p, pw)) {
        if (piece.is_slot) used.insert(SlotObject(piece.text));
      }
      const std::set<char> want =
          ArgumentCount(tpl.type) == 2 ? std::set<char>{'A', 'B'} : std::set<char>{'A'};
      if (used != want) {
        Fail(pw, std::string("placeholders must name ") +
                     (want.size() == 2 ? "A and B" : "A only") + " for " +
                     std::string(TypeName(tpl.type)));
      }
      tpl.phrasings.push_back(p);
    }
    t.templates_.push_back(tpl);
  }
  for (const QuestionType type : kAllQuestionTypes) {
    if (types.count(type) == 0)
      Fail("templates", "no template of type " + std::string(TypeName(type)));
  }
  return t;
}

std::vector<std::string> QuestionTemplates::Categories() const {
  std::vector<std::string> out;
  for (const auto& kv : nouns_) out.push_back(kv.first);
  return out;
}

const Template& QuestionTemplates::TemplateFor(QuestionType type) const {
  for (const Template& t : templates_) {
    if (t.type == type) return t;
  }
  throw std::logic_error("no template for type");  // impossible after load
}

const Noun& QuestionTemplates::NounFor(const std::string& category) const {
  const auto it = nouns_.find(category);
  if (it == nouns_.end()) {
    throw std::invalid_argument("question templates: no noun for category '" + category +
                                "' (add it under nouns:)");
  }
  return it->second;
}

std::string QuestionTemplates::Fingerprint() const {
  std::string dump;
  for (const auto& [c, n] : nouns_) {
    dump += c + "|" + n.singular + "|" + n.plural + "|" + n.article;
    for (const auto& a : n.aliases) dump += "|" + a;
    dump += "\n";
  }
  for (const Template& t : templates_) {
    dump += t.id + "|" + std::string(TypeName(t.type));
    for (const auto& p : t.phrasings) dump += "|" + p;
    dump += "\n";
  }
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : dump) {
    h ^= static_cast<uint8_t>(c);
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string QuestionTemplates::Render(const Program& program, int phrasing) const {
  const Template& tpl = TemplateFor(program.type);
  const int n = static_cast<int>(tpl.phrasings.size());
  const std::string& p = tpl.phrasings[static_cast<size_t>(((phrasing % n) + n) % n)];
  std::string out;
  for (const Piece& piece : Split(p, tpl.id)) {
    if (!piece.is_slot) {
      out += piece.text;
      continue;
    }
    const Noun& noun = NounFor(SlotObject(piece.text) == 'A' ? program.a : program.b);
    if (piece.text.back() == '+') {
      out += noun.plural;
    } else if (piece.text.rfind("a ", 0) == 0) {
      out += noun.article + " " + noun.singular;
    } else {
      out += noun.singular;
    }
  }
  if (!out.empty()) out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  return out;
}

namespace {

// Matches normalized pieces against normalized text; slots capture text.
bool MatchPieces(const std::vector<Piece>& pieces, size_t k, std::string_view text,
                 std::vector<std::pair<std::string, std::string>>& captures) {
  if (k == pieces.size()) return text.empty();
  const Piece& piece = pieces[k];
  if (!piece.is_slot) {
    if (text.substr(0, piece.text.size()) != piece.text) return false;
    return MatchPieces(pieces, k + 1, text.substr(piece.text.size()), captures);
  }
  for (size_t len = 1; len <= text.size(); ++len) {
    captures.emplace_back(piece.text, std::string(text.substr(0, len)));
    if (MatchPieces(pieces, k + 1, text.substr(len), captures)) return true;
    captures.pop_back();
  }
  return false;
}

}  // namespace

ParsedQuestion QuestionTemplates::Parse(std::string_view raw) const {
  const std::string text = Normalize(raw);
  if (text.empty()) throw std::invalid_argument("cannot parse question: the text is empty");
  std::string noun_error;
  for (const Template& tpl : templates_) {
    for (size_t j = 0; j < tpl.phrasings.size(); ++j) {
      std::vector<Piece> pieces = Split(tpl.phrasings[j], tpl.id);
      for (Piece& piece : pieces) {
        if (!piece.is_slot) piece.text = CollapseLower(piece.text);
      }
      if (!pieces.empty() && !pieces.front().is_slot) {
        std::string& s = pieces.front().text;
        s.erase(
            0, s.find_first_not_of(' ') == std::string::npos ? s.size() : s.find_first_not_of(' '));
      }
      // Normalize() trims a final '?', so trim trailing literal punctuation alike.
      while (!pieces.empty() && !pieces.back().is_slot) {
        std::string& s = pieces.back().text;
        while (!s.empty() && (s.back() == '?' || s.back() == '.' || s.back() == ' ')) s.pop_back();
        if (!s.empty()) break;
        pieces.pop_back();
      }
      std::vector<std::pair<std::string, std::string>> captures;
      if (!MatchPieces(pieces, 0, text, captures)) continue;
      Program program;
      program.type = tpl.type;
      bool ok = true;
      for (const auto& [slot, phrase] : captures) {
        const bool plural = slot.back() == '+';
        const bool with_article = slot.rfind("a ", 0) == 0;
        std::string noun_phrase = phrase;
        if (with_article) {
          const size_t sp = phrase.find(' ');
          const std::string article = phrase.substr(0, sp);
          if (sp == std::string::npos || (article != "a" && article != "an" && article != "one")) {
            ok = false;
            noun_error = "expected 'a' or 'an' before '" + phrase + "'";
            break;
          }
          noun_phrase = phrase.substr(sp + 1);
        }
        std::string category;
        for (const auto& [c, n] : nouns_) {
          bool hit =
              plural ? Normalize(n.plural) == noun_phrase : Normalize(n.singular) == noun_phrase;
          for (const auto& a : n.aliases) hit = hit || a == noun_phrase;
          // Forgive singular/plural mix-ups ("how many pen").
          hit = hit || Normalize(n.plural) == noun_phrase || Normalize(n.singular) == noun_phrase;
          if (hit) category = c;
        }
        if (category.empty()) {
          ok = false;
          noun_error = "unknown object '" + noun_phrase + "' (known: ";
          bool first = true;
          for (const auto& kv : nouns_) noun_error += (first ? "" : ", ") + kv.first, first = false;
          noun_error += ")";
          break;
        }
        (SlotObject(slot) == 'A' ? program.a : program.b) = category;
      }
      if (!ok) continue;
      if (program.type == QuestionType::kSpatialYesNo && program.a == program.b) {
        noun_error = "the two objects must differ";
        continue;
      }
      return {program, tpl.id, static_cast<int>(j)};
    }
  }
  if (!noun_error.empty()) {
    throw std::invalid_argument("cannot parse question '" + std::string(raw) + "': " + noun_error);
  }
  throw std::invalid_argument(
      "cannot parse question '" + std::string(raw) + "': it matches no template; ask e.g. '" +
      Render({QuestionType::kExist, nouns_.begin()->first, ""}, 0) + "' or '" +
      Render({QuestionType::kCount, nouns_.begin()->first, ""}, 0) + "'");
}

}  // namespace mqa::questions
