#pragma once
// The words a question may use for each catalogue category: its name, its
// plural (regular, or irregular from the data) and aliases from
// deploy/question_vocabulary.yaml ("cellphone" -> phone, "mice" -> mouse,
// "pair of scissors" -> scissors). Pure data, validated at load: every error
// names the file, the line and the key.
//
//   Vocabulary v = LoadVocabulary(DeployPath("question_vocabulary.yaml"),
//                                 sim::DefaultCataloguePath());
//   v.FindCategory("mobile phones")  // -> "phone"

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mqa::qa {

// The regular English plural of the last word: pen -> pens, box -> boxes,
// battery -> batteries, "pair of scissors" -> "pair of scissorses" is NOT made:
// phrases already ending in "s" are returned as they are.
std::string RegularPlural(std::string_view phrase);

class Vocabulary {
 public:
  // Only the category names and their regular plurals.
  static Vocabulary FromCategories(const std::vector<std::string>& categories);
  // `categories` are the catalogue's; the YAML may only name those. Throws
  // mqa::ConfigError ("FILE:LINE: key 'categories.phone.aliases': ...").
  static Vocabulary FromYaml(const std::string& yaml_text, const std::string& source_name,
                             const std::vector<std::string>& categories);
  static Vocabulary LoadFile(const std::string& path, const std::vector<std::string>& categories);

  // Category names, sorted.
  const std::vector<std::string>& categories() const { return categories_; }
  // Every accepted phrase -> its category.
  const std::map<std::string, std::string>& forms() const { return forms_; }
  // The category a lower-case, single-spaced phrase names; nullopt when none.
  std::optional<std::string> FindCategory(std::string_view phrase) const;
  // "pens", "mice", "pairs of scissors" (for rendering).
  std::string PluralOf(const std::string& category) const;
  // "pen", "pair of scissors" (for rendering).
  std::string SingularOf(const std::string& category) const;

 private:
  void AddForm(const std::string& phrase, const std::string& category);

  std::vector<std::string> categories_;
  std::map<std::string, std::string> forms_;
  std::map<std::string, std::string> plural_;    // irregular or phrase plurals
  std::map<std::string, std::string> singular_;  // display singular when not the name
};

// The catalogue's categories (catalogue_path) with the aliases of vocabulary_path.
// Throws std::invalid_argument / std::runtime_error naming the file.
Vocabulary LoadVocabulary(const std::string& vocabulary_path, const std::string& catalogue_path);

}  // namespace mqa::qa
