// mqa-graph-store-node: the dynamic scene graph of each episode, stored in SQLite and
// published on rt/mqa/scene_graph.
#include "components/graph_store/graph_store_node.h"

int main(int argc, char** argv) {
  return mqa::RunComponentMain<mqa::graph_store::GraphStoreNode>(
      argc, argv, "graph-store-node", &mqa::graph_store::GraphStoreNodeOptions::Load);
}
