#include "components/common/questions/program.h"

#include <stdexcept>

namespace mqa::questions {

std::string_view TypeName(QuestionType type) {
  switch (type) {
    case QuestionType::kExist:
      return "EXIST";
    case QuestionType::kCount:
      return "COUNT";
    case QuestionType::kSpatialYesNo:
      return "SPATIAL_YESNO";
    case QuestionType::kSpatialWhat:
      return "SPATIAL_WHAT";
  }
  return "EXIST";
}

QuestionType ParseTypeName(std::string_view name) {
  for (const QuestionType t : kAllQuestionTypes) {
    if (TypeName(t) == name) return t;
  }
  throw std::invalid_argument("unknown question type '" + std::string(name) +
                              "' (expected EXIST, COUNT, SPATIAL_YESNO or SPATIAL_WHAT)");
}

int ArgumentCount(QuestionType type) { return type == QuestionType::kSpatialYesNo ? 2 : 1; }

std::string Program::Key() const {
  std::string key(TypeName(type));
  key += "(" + a;
  if (!b.empty()) key += "," + b;
  key += ")";
  return key;
}

}  // namespace mqa::questions
