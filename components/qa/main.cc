// mqa-qa-node: answers questions (rt/mqa/question -> rt/mqa/answer) by asking the
// planner to explore and reading the dynamic scene graph.
#include "components/qa/qa_node.h"

int main(int argc, char** argv) {
  return mqa::RunComponentMain<mqa::qa::QaNode>(argc, argv, "qa-node",
                                                &mqa::qa::QaNodeOptions::Load);
}
