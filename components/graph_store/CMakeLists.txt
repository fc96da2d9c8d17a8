# graph_store component: core library (pure C++, no DDS), the DDS node and its main.
add_subdirectory(core)
