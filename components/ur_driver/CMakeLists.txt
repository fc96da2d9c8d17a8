# UR driver: core library (pure C++, no DDS); the DDS node and main.cc come with the lead's
# DDS layer.
add_subdirectory(core)
