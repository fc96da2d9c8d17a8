// mqa-ur-driver-node: turns pushes into UR5 motion (sim trajectories or URScript).
#include "components/ur_driver/ur_driver_node.h"

int main(int argc, char** argv) {
  return mqa::RunComponentMain<mqa::ur_driver::UrDriverNode>(
      argc, argv, "ur-driver-node", &mqa::ur_driver::UrDriverNodeOptions::Load);
}
