# Installs the build into a temporary prefix and uses it as a user would: another CMake
# project finds the package, links halfdr::pipeline and halfdr::sim and loads the installed
# rig and scene; the installed halfdr, run from a directory outside the source tree with
# HALFDR_DATA_DIR unset, finds its libraries and data relative to itself (also once the
# prefix is moved) and renders as the build tree's does.
#   SOURCE      the source tree (nothing here may run inside it)
#   BUILD       the build directory to install
#   BUILD_EXE   the build tree's halfdr, which renders the same frames of SCENE, the
#               source tree's paper scene
#   CONSUMER    the consumer project's source directory
#   VERSION     the version the consumer asks find_package for (halfdr's MAJOR.MINOR)
#   TMP         where the temporary directory goes (WORK: the prefix WORK/prefix, the
#               consumer's build, the outputs); removed when the test passes
#   GENERATOR, CXX_COMPILER, BUILD_TYPE   for the consumer's build
#   BINDIR, LIBDIR, DATADIR, CMAKEDIR     the install directories, relative to the prefix
#   OPENNI2_DIR when set: the private OpenNI2 layout (also runs the live path from it)
#   SANITIZE    ON for a sanitizer build (the consumer is built with the same flags)
foreach(variable IN ITEMS SOURCE BUILD BUILD_EXE SCENE CONSUMER TMP GENERATOR BINDIR LIBDIR DATADIR CMAKEDIR)
  if("${${variable}}" STREQUAL "")
    message(FATAL_ERROR "install_test.cmake: ${variable} is not set; expected -D${variable}=... (see the top of the file)")
  endif()
endforeach()
file(MAKE_DIRECTORY "${TMP}")
execute_process(COMMAND mktemp -d "${TMP}/halfdr-install.XXXXXX" OUTPUT_VARIABLE WORK
                OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
file(REAL_PATH "${WORK}" WORK)
file(REAL_PATH "${SOURCE}" source_real)
cmake_path(IS_PREFIX source_real "${WORK}" NORMALIZE inside)
if(inside)
  message(FATAL_ERROR "TMP ${TMP}: the temporary directory ${WORK} is inside the source tree ${source_real}; "
                      "expected a directory outside it")
endif()
message("temporary directory: ${WORK} (kept if the test fails)")
file(MAKE_DIRECTORY "${WORK}/run")
set(prefix "${WORK}/prefix")
set(exe "${prefix}/${BINDIR}/halfdr")
set(data "${prefix}/${DATADIR}")
include(${CMAKE_CURRENT_LIST_DIR}/../tools/same_files.cmake)

# run(NAME [ENV VAR=VALUE...] COMMAND ...): runs in WORK/run with HALFDR_DATA_DIR unset
# (unless given), fails on a non-zero exit; NAME_out and NAME_err hold the output.
function(run name)
  cmake_parse_arguments(ARG "MAY_FAIL" "" "ENV;COMMAND" ${ARGN})
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env --unset=HALFDR_DATA_DIR ${ARG_ENV} ${ARG_COMMAND}
                  WORKING_DIRECTORY "${WORK}/run"
                  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT ARG_MAY_FAIL AND NOT code EQUAL 0)
    string(REPLACE ";" " " line "${ARG_COMMAND}")
    message(FATAL_ERROR "${name}: ${line}\nexited with ${code}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  set(${name}_code "${code}" PARENT_SCOPE)
  set(${name}_out "${out}" PARENT_SCOPE)
  set(${name}_err "${err}" PARENT_SCOPE)
endfunction()

run(install COMMAND "${CMAKE_COMMAND}" --install "${BUILD}" --prefix "${prefix}")

set(halfdr_libraries common geometry robot input method eval display report server sim)
set(expected ${BINDIR}/halfdr include/halfdr/geometry/rig.h include/halfdr/eval/metrics.h include/halfdr/sim/scene/scene.h
    ${CMAKEDIR}/halfdrConfig.cmake ${CMAKEDIR}/halfdrConfigVersion.cmake ${CMAKEDIR}/halfdrTargets.cmake
    ${DATADIR}/robots/hp3j/hp3j.urdf ${DATADIR}/scenes/paper_debris.yaml ${DATADIR}/scenes/rigs/paper_rig.yaml)
foreach(library IN LISTS halfdr_libraries)
  list(APPEND expected ${LIBDIR}/libhalfdr_${library}.so)
endforeach()
if(OPENNI2_DIR)
  list(APPEND expected ${OPENNI2_DIR}/libOpenNI2.so.0 ${OPENNI2_DIR}/OpenNI2/Drivers/libHalfdrSimDevice.so.0)
endif()
foreach(file IN LISTS expected)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()

# The installed binary loads halfdr's libraries (and OpenNI2) from the prefix, not the build.
set(CMAKE_GET_RUNTIME_DEPENDENCIES_PLATFORM linux+elf)
file(GET_RUNTIME_DEPENDENCIES EXECUTABLES "${exe}"
     PRE_INCLUDE_REGEXES "halfdr" "OpenNI2" PRE_EXCLUDE_REGEXES ".*"
     RESOLVED_DEPENDENCIES_VAR resolved UNRESOLVED_DEPENDENCIES_VAR unresolved)
if(unresolved)
  message(FATAL_ERROR "the installed halfdr does not find: ${unresolved}")
endif()
set(loaded "")
foreach(library IN LISTS resolved)
  cmake_path(NORMAL_PATH library)
  list(APPEND loaded "${library}")
endforeach()
set(wanted "")
foreach(library IN LISTS halfdr_libraries)
  list(APPEND wanted "${prefix}/${LIBDIR}/libhalfdr_${library}.so")
endforeach()
if(OPENNI2_DIR)
  list(APPEND wanted "${prefix}/${OPENNI2_DIR}/libOpenNI2.so.0")
endif()
foreach(library IN LISTS wanted)
  list(FIND loaded "${library}" index)
  if(index EQUAL -1)
    message(FATAL_ERROR "the installed halfdr does not load ${library}; it loads: ${loaded}")
  endif()
endforeach()

# The consumer: find_package(halfdr) from the prefix, built and run.
set(consumer_flags "")
if(SANITIZE)
  set(consumer_flags "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -fno-omit-frame-pointer"
                     "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
run(consumer_configure COMMAND "${CMAKE_COMMAND}" -S "${CONSUMER}" -B "${WORK}/consumer" -G "${GENERATOR}"
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}" "-DCMAKE_PREFIX_PATH=${prefix}"
    "-DHALFDR_VERSION_WANTED=${VERSION}"
    ${consumer_flags})
file(STRINGS "${WORK}/consumer/CMakeCache.txt" halfdr_dir REGEX "^halfdr_DIR:")
if(NOT halfdr_dir STREQUAL "halfdr_DIR:PATH=${prefix}/${CMAKEDIR}")
  message(FATAL_ERROR "the consumer found another halfdr: ${halfdr_dir}")
endif()
run(consumer_build COMMAND "${CMAKE_COMMAND}" --build "${WORK}/consumer")
run(consumer COMMAND "${WORK}/consumer/consumer")
message("consumer:\n${consumer_out}")

# halfdr_DATA_DIR is the installed data.
string(FIND "${consumer_out}" "data ${data}\n" found)
if(NOT found EQUAL 0)
  message(FATAL_ERROR "the consumer's halfdr_DATA_DIR is not ${data}")
endif()
# The center camera's fx as the rig file gives it.
file(READ "${data}/scenes/rigs/paper_rig.yaml" rig_text)
string(FIND "${rig_text}" "\n  center:\n" center_at)
string(SUBSTRING "${rig_text}" ${center_at} -1 center_text)
if(NOT center_text MATCHES "\n    fx: ([0-9.]+)\n")
  message(FATAL_ERROR "no fx for the center camera in ${data}/scenes/rigs/paper_rig.yaml")
endif()
if(NOT consumer_out MATCHES "\ncenter fx ${CMAKE_MATCH_1}\n")
  message(FATAL_ERROR "the consumer's center fx is not the rig file's ${CMAKE_MATCH_1}")
endif()
# The robot's links and joints as the installed halfdr's robot check counts them.
run(robot_check COMMAND "${exe}" robot check)
if(NOT robot_check_out MATCHES "\n([0-9]+) links, ([0-9]+) joints")
  message(FATAL_ERROR "halfdr robot check gives no counts:\n${robot_check_out}")
endif()
if(NOT consumer_out MATCHES "\nrobot motoman_hp3j, ${CMAKE_MATCH_1} links, ${CMAKE_MATCH_2} joints\n")
  message(FATAL_ERROR "the consumer's robot is not robot check's (${CMAKE_MATCH_1} links, ${CMAKE_MATCH_2} joints)")
endif()
# The consumer linked the pipeline alone: none of the test-bench or the simulator.
file(GET_RUNTIME_DEPENDENCIES EXECUTABLES "${WORK}/consumer/consumer"
     PRE_INCLUDE_REGEXES "halfdr" PRE_EXCLUDE_REGEXES ".*" RESOLVED_DEPENDENCIES_VAR consumer_libraries)
foreach(library IN LISTS consumer_libraries)
  if(library MATCHES "libhalfdr_(eval|display|sim)")
    message(FATAL_ERROR "the consumer of halfdr::pipeline loads ${library}")
  endif()
endforeach()

# Defaults come from the installed data, and HALFDR_DATA_DIR overrides it.
run(rig_check COMMAND "${exe}" rig check)
string(FIND "${rig_check_out}" "rig ${data}/scenes/rigs/paper_rig.yaml\n" found)
if(NOT found EQUAL 0)
  message(FATAL_ERROR "the installed halfdr's default rig is not the installed one:\n${rig_check_out}")
endif()
run(rig_check_env MAY_FAIL ENV "HALFDR_DATA_DIR=${WORK}/no_data" COMMAND "${exe}" rig check)
string(FIND "${rig_check_env_err}" "${WORK}/no_data/scenes/rigs/paper_rig.yaml" named)
if(rig_check_env_code EQUAL 0 OR named EQUAL -1)
  message(FATAL_ERROR "HALFDR_DATA_DIR=${WORK}/no_data: expected an error naming the missing rig; "
                      "exit ${rig_check_env_code}:\n${rig_check_env_out}${rig_check_env_err}")
endif()

# The default robot: the installed URDF and its meshes.
run(help COMMAND "${exe}" --help)
if(NOT help_out MATCHES "robot")
  message(FATAL_ERROR "halfdr --help does not list the robot command:\n${help_out}")
endif()
run(robot_check COMMAND "${exe}" robot check)
if(NOT robot_check_out MATCHES "6 movable")
  message(FATAL_ERROR "the installed halfdr's robot check does not find the HP3J's 6 movable joints:\n${robot_check_out}")
endif()

# The installed halfdr renders the installed scene as the build tree's renders the source's.
run(render COMMAND "${exe}" render --scene "${data}/scenes/paper_debris.yaml" --frames 0:1 --out "${WORK}/ds")
run(render_build COMMAND "${BUILD_EXE}" render --scene "${SCENE}" --frames 0:1 --out "${WORK}/ds_build")
file(GLOB_RECURSE images RELATIVE "${WORK}/ds_build" "${WORK}/ds_build/*.png")
list(LENGTH images count)
if(count EQUAL 0)
  message(FATAL_ERROR "the build tree's render wrote no images")
endif()
same_files("${WORK}/ds" "${WORK}/ds_build" "${images}" "differs between the installed and the build tree's render")
message("installed render: ${count} images as the build tree's")

# The live path from the prefix: OpenNI2 loads the installed simulated-sensor driver.
if(OPENNI2_DIR)
  run(live ENV "HALFDR_SIM_SCENE=${data}/scenes/paper_debris.yaml" HALFDR_SIM_FRAMES=100:104 HALFDR_SIM_FPS=10
      COMMAND "${exe}" run --driver openni2 --uris halfdr-sim://left,halfdr-sim://center,halfdr-sim://right
              --rig "${data}/scenes/rigs/paper_rig.yaml" --joints "${data}/robots/hp3j/debris_removal_orbit.yaml"
              --out "${WORK}/live")
  file(GLOB live_images "${WORK}/live/*_half_dr.png")
  list(LENGTH live_images count)
  if(count EQUAL 0)
    message(FATAL_ERROR "the installed halfdr's live run wrote no half-DR image:\n${live_err}")
  endif()
  message("installed live run (OpenNI2, simulated sensors): ${count} half-DR images")
endif()

# The prefix moved elsewhere: the relative RUNPATHs and data lookup still hold.
set(moved "${WORK}/moved")
file(RENAME "${prefix}" "${moved}")
run(moved_rig_check COMMAND "${moved}/${BINDIR}/halfdr" rig check)
string(FIND "${moved_rig_check_out}" "rig ${moved}/${DATADIR}/scenes/rigs/paper_rig.yaml\n" found)
if(NOT found EQUAL 0)
  message(FATAL_ERROR "the moved halfdr's default rig is not the moved one:\n${moved_rig_check_out}")
endif()
message("moved prefix: halfdr still finds its libraries and data")

file(REMOVE_RECURSE "${WORK}")
