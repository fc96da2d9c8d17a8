#pragma once
// A question as a program over the scene: a type and its object arguments
// (catalogue category names). Shared by the question generator (simulation/),
// the QA service's parser and answerer, and the planners.
//
// Programs:
//   EXIST(A)            "Is there a <A> in the bin?"        -> "yes" | "no"
//   COUNT(A)            "How many <A>s are in the bin?"     -> "0", "1", ...
//   SPATIAL_YESNO(A, B) "Is there a <A> under the <B>?"     -> "yes" | "no"
//   SPATIAL_WHAT(A)     "What is under the <A>?"            -> category | "nothing"

#include <string>
#include <string_view>

namespace mqa::questions {

enum class QuestionType { kExist, kCount, kSpatialYesNo, kSpatialWhat };

inline constexpr QuestionType kAllQuestionTypes[] = {QuestionType::kExist, QuestionType::kCount,
                                                     QuestionType::kSpatialYesNo,
                                                     QuestionType::kSpatialWhat};

// "EXIST", "COUNT", "SPATIAL_YESNO", "SPATIAL_WHAT" (as in idl/mqa/msg/Answer.idl).
std::string_view TypeName(QuestionType type);
// Throws std::invalid_argument naming the bad value.
QuestionType ParseTypeName(std::string_view name);
// Number of object arguments: 2 for SPATIAL_YESNO, 1 otherwise.
int ArgumentCount(QuestionType type);

struct Program {
  QuestionType type = QuestionType::kExist;
  std::string a;  // first object argument (category)
  std::string b;  // second argument, SPATIAL_YESNO only ("the <B>"); empty otherwise

  // "EXIST(pen)", "SPATIAL_YESNO(pen,notebook)": the key of the blind baseline.
  std::string Key() const;
  bool operator==(const Program&) const = default;
};

inline constexpr std::string_view kAnswerYes = "yes";
inline constexpr std::string_view kAnswerNo = "no";
inline constexpr std::string_view kAnswerNothing = "nothing";

}  // namespace mqa::questions
