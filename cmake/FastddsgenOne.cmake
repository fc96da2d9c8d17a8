# Runs fastddsgen on ONE idl file and keeps only that file's four outputs.
# fastddsgen 2.3 regenerates every included IDL beside the output as well, which
# would race under parallel builds; so it writes into a private scratch folder
# and we copy the files that belong to IDL_FILE into OUT_DIR.
# Inputs: FASTDDSGEN, INCLUDE_ROOTS ("|"-separated folders), IDL_FILE (absolute), OUT_DIR,
# SCRATCH.
get_filename_component(stem "${IDL_FILE}" NAME_WE)
string(REPLACE "|" ";" roots "${INCLUDE_ROOTS}")
set(include_args)
foreach(root ${roots})
  list(APPEND include_args -I "${root}")
endforeach()
file(REMOVE_RECURSE "${SCRATCH}")
file(MAKE_DIRECTORY "${SCRATCH}/tmp" "${OUT_DIR}")
execute_process(
  COMMAND "${FASTDDSGEN}" -typeros2 -replace ${include_args} -d "${SCRATCH}" -t "${SCRATCH}/tmp" "${IDL_FILE}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS "${SCRATCH}/${stem}.h")
  message(FATAL_ERROR "fastddsgen failed on ${IDL_FILE} (rc=${rc}):\n${out}\n${err}")
endif()
foreach(ext .h .cxx PubSubTypes.h PubSubTypes.cxx)
  file(COPY_FILE "${SCRATCH}/${stem}${ext}" "${OUT_DIR}/${stem}${ext}" ONLY_IF_DIFFERENT)
endforeach()
file(REMOVE_RECURSE "${SCRATCH}")
