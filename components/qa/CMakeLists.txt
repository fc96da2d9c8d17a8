# QA service: core libraries (pure C++, no DDS) in core/, the DDS node and its main.
add_subdirectory(core)
