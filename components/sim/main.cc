// mqa-sim-node: the Simbody simulation with its OSMesa camera, as a DDS component.
#include "components/sim/sim_node.h"

int main(int argc, char** argv) {
  return mqa::RunComponentMain<mqa::sim_node::SimNode>(argc, argv, "sim-node",
                                                       &mqa::sim_node::SimNodeOptions::Load);
}
