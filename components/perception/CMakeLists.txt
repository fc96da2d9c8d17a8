# Perception: core (detector interface and backends, pure C++), the DDS node and its main.
add_subdirectory(core)
