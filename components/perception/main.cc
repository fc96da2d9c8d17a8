// mqa-perception-node: RGB-D observations in, detections out (rt/mqa/detections).
#include "components/perception/perception_node.h"

int main(int argc, char** argv) {
  return mqa::RunComponentMain<mqa::perception::PerceptionNode>(
      argc, argv, "perception-node", &mqa::perception::PerceptionNodeOptions::Load);
}
