# The shipped HP3J meshes are what tools/hp3j_meshes.cpp generates, byte for byte.
#   GENERATOR  the hp3j_meshes binary
#   SHIPPED    robots/hp3j/meshes
#   WORK       a scratch directory
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
execute_process(COMMAND "${GENERATOR}" "${WORK}" RESULT_VARIABLE exit_code)
if(NOT exit_code EQUAL 0)
  message(FATAL_ERROR "hp3j_meshes failed: ${exit_code}")
endif()
file(GLOB shipped RELATIVE "${SHIPPED}" "${SHIPPED}/*.stl")
file(GLOB generated RELATIVE "${WORK}" "${WORK}/*.stl")
if(NOT shipped STREQUAL generated)
  message(FATAL_ERROR "shipped meshes (${shipped}) differ from generated ones (${generated})")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/same_files.cmake)
same_files("${SHIPPED}" "${WORK}" "${shipped}" "the shipped mesh is not what hp3j_meshes generates; rerun it")
