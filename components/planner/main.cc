// mqa-planner-node: decides where to push and when to stop, for one question at a time.
#include "components/planner/planner_node.h"

int main(int argc, char** argv) {
  return mqa::RunComponentMain<mqa::planner::PlannerNode>(argc, argv, "planner-node",
                                                          &mqa::planner::PlannerNodeOptions::Load);
}
