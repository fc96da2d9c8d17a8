#include "components/qa/core/question_vocabulary.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "components/common/catalogue/catalogue.h"
#include "components/common/config/config.h"

namespace mqa::qa {

namespace {

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

bool IsVowel(char c) { return c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u'; }

// Lower-case letters and single spaces, no leading or trailing space.
bool IsCleanPhrase(std::string_view s) {
  if (s.empty() || s.front() == ' ' || s.back() == ' ') return false;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == ' ') {
      if (s[i - 1] == ' ') return false;
    } else if (c < 'a' || c > 'z') {
      return false;
    }
  }
  return true;
}

}  // namespace

std::string RegularPlural(std::string_view phrase) {
  std::string s(phrase);
  if (s.empty() || EndsWith(s, "s")) return s;
  if (EndsWith(s, "x") || EndsWith(s, "z") || EndsWith(s, "ch") || EndsWith(s, "sh")) {
    return s + "es";
  }
  if (s.size() >= 2 && s.back() == 'y' && !IsVowel(s[s.size() - 2])) {
    return s.substr(0, s.size() - 1) + "ies";
  }
  return s + "s";
}

// ---- construction -----------------------------------------------------------------

void Vocabulary::AddForm(const std::string& phrase, const std::string& category) {
  forms_.emplace(phrase, category);
}

Vocabulary Vocabulary::FromCategories(const std::vector<std::string>& categories) {
  Vocabulary v;
  v.categories_ = categories;
  std::sort(v.categories_.begin(), v.categories_.end());
  v.categories_.erase(std::unique(v.categories_.begin(), v.categories_.end()), v.categories_.end());
  for (const std::string& c : v.categories_) {
    if (!IsCleanPhrase(c)) {
      throw std::invalid_argument("vocabulary: category '" + c +
                                  "' is not lower-case letters and single spaces");
    }
    v.AddForm(c, c);
  }
  // Regular plurals after every name, so a name always wins over a plural.
  for (const std::string& c : v.categories_) v.AddForm(RegularPlural(c), c);
  return v;
}

Vocabulary Vocabulary::FromYaml(const std::string& yaml_text, const std::string& source_name,
                                const std::vector<std::string>& categories) {
  Vocabulary v = FromCategories(categories);
  ConfigReader root = ConfigReader::Parse(yaml_text, source_name);
  root.GetInt("version", 1, 1, 1);
  ConfigReader cats = root.Child("categories");
  // Check one extra phrase: clean, and not already another category's word.
  auto add_checked = [&](ConfigReader& r, const std::string& key, const std::string& phrase,
                         const std::string& category) {
    if (!IsCleanPhrase(phrase)) {
      r.Fail(key, "'" + phrase + "' must be lower-case letters and single spaces");
    }
    const auto it = v.forms_.find(phrase);
    if (it != v.forms_.end() && it->second != category) {
      r.Fail(key, "'" + phrase + "' already names category '" + it->second + "'");
    }
    v.AddForm(phrase, category);
  };
  for (const std::string& name : cats.Keys()) {
    if (!std::binary_search(v.categories_.begin(), v.categories_.end(), name)) {
      std::string known;
      for (const std::string& c : v.categories_) known += (known.empty() ? "" : ", ") + c;
      cats.Fail(name, "not a catalogue category (known: " + known + ")");
    }
    ConfigReader entry = cats.Child(name);
    const std::string singular = entry.GetString("singular", "");
    const std::string plural = entry.GetString("plural", "");
    const std::vector<std::string> aliases =
        entry.GetStringList("aliases", std::vector<std::string>{});
    if (!singular.empty()) {
      add_checked(entry, "singular", singular, name);
      add_checked(entry, "singular", RegularPlural(singular), name);
      v.singular_[name] = singular;
    }
    if (!plural.empty()) {
      add_checked(entry, "plural", plural, name);
      v.plural_[name] = plural;
    }
    for (const std::string& alias : aliases) {
      add_checked(entry, "aliases", alias, name);
      add_checked(entry, "aliases", RegularPlural(alias), name);
    }
    entry.Finish();
  }
  cats.Finish();
  root.Finish();
  return v;
}

Vocabulary Vocabulary::LoadFile(const std::string& path,
                                const std::vector<std::string>& categories) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot read the question vocabulary");
  std::ostringstream text;
  text << in.rdbuf();
  return FromYaml(text.str(), path, categories);
}

// ---- lookup -------------------------------------------------------------------

std::optional<std::string> Vocabulary::FindCategory(std::string_view phrase) const {
  const auto it = forms_.find(std::string(phrase));
  if (it == forms_.end()) return std::nullopt;
  return it->second;
}

std::string Vocabulary::PluralOf(const std::string& category) const {
  const auto it = plural_.find(category);
  if (it != plural_.end()) return it->second;
  return RegularPlural(SingularOf(category));
}

std::string Vocabulary::SingularOf(const std::string& category) const {
  const auto it = singular_.find(category);
  return it != singular_.end() ? it->second : category;
}

Vocabulary LoadVocabulary(const std::string& vocabulary_path, const std::string& catalogue_path) {
  const sim::Catalogue catalogue = sim::Catalogue::LoadFile(catalogue_path);
  std::vector<std::string> names;
  for (const sim::CategorySpec& c : catalogue.categories()) names.push_back(c.name);
  return Vocabulary::LoadFile(vocabulary_path, names);
}

}  // namespace mqa::qa
