#pragma once
// A generated question (components/common/questions/program.h is its program)
// and its ground-truth answer, computed from the WHOLE scene (hidden objects
// count), never from what is visible.
//
// "Under" is the 3-D ground-truth relation: x is under y when the truth lists
// (x kBelow y) or (y kAbove x). SPATIAL questions name their B (resp. A) with
// "the", so the generator only asks them when that category has exactly one
// instance; ComputeAnswer itself accepts any instance.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "components/common/questions/program.h"
#include "simulation/ground_truth/ground_truth.h"

namespace mqa::questions {

struct Question {
  Program program;
  std::string template_id;  // id in deploy/question_templates.yaml
  int phrasing = 0;         // index into that template's phrasings
  std::string text;         // rendered natural language
  std::string answer;       // ground truth from the whole scene
  // SPATIAL questions: whether the reference object (B of SPATIAL_YESNO, A of SPATIAL_WHAT) is
  // seen in frame 0 ("seen" / "hidden", questions::kDefaultSeenThreshold); "" otherwise. The
  // balancer balances the answer given it, so frame-0 visibility does not give the answer away.
  std::string reference_at_frame0;
  // How deep the evidence is buried at frame 0 (questions::EvidenceLayersAbove, set by the
  // generator; -1 when unknown: datasets before version 5).
  int evidence_layers_above = -1;
  bool operator==(const Question&) const = default;
};

// Scene queries on ground truth.
std::vector<int> InstancesOf(const sim::FrameTruth& truth, std::string_view category);
// True when object `lower` is directly under object `upper`.
bool IsUnder(const sim::FrameTruth& truth, int lower, int upper);
// True when the two objects are above/below one another, either way.
bool AreStacked(const sim::FrameTruth& truth, int x, int y);
// Ids directly under `upper`, sorted.
std::vector<int> ObjectsUnder(const sim::FrameTruth& truth, int upper);
// The longest chain of objects stacked over `id` in `truth` (x1 above x2 above ... above id, by
// the truth's above/below relations; 0 when nothing lies over it). A cycle (two objects each
// partly over the other) is cut where it closes.
int LayersAbove(const sim::FrameTruth& truth, int id);

// The ground-truth answer of `program` on `truth` (all objects, hidden or not).
// SPATIAL_WHAT with objects of several categories under A answers with the
// category name of the lowest id (the generator never asks such a question,
// see IsWellPosed). Throws std::invalid_argument if a SPATIAL question's
// reference object (B, resp. A) is absent from the scene.
std::string ComputeAnswer(const Program& program, const sim::FrameTruth& truth);

// Whether the question reads naturally and has one answer on this scene:
// the "the <X>" object exists exactly once, A != B, and for SPATIAL_WHAT the
// objects under A are of at most one category.
bool IsWellPosed(const Program& program, const sim::FrameTruth& truth);

}  // namespace mqa::questions
