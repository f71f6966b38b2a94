# libFuzzer targets of halfdr's input parsers (HALFDR_FUZZ=ON, clang only; the root
# CMakeLists.txt compiles all of halfdr with coverage instrumentation for them). Each target
# writes the fuzz input to a file and calls the real loader: bad input must end in
# InputError, anything else is a finding (fuzz_support.h).
#
#   ninja -j1 halfdr_fuzz                       # all targets, into <build>/bin
#   bin/fuzz_rig -dict=tests/fuzz/yaml.dict NEW_CORPUS tests/fuzz/corpus/fuzz_rig
#   ctest -L fuzz                               # each target for a few seconds

add_library(halfdr_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(halfdr_fuzz_support PUBLIC halfdr_testbench PRIVATE halfdr_warnings)

# The dataset input is YAML and CSV: its dictionary is both.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/yaml.dict yaml_dict)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/csv.dict csv_dict)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/dataset.dict "${yaml_dict}${csv_dict}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/yaml.dict ${CMAKE_CURRENT_SOURCE_DIR}/csv.dict)

# How long each ctest run fuzzes (seconds); longer runs are for people (see above).
set(HALFDR_FUZZ_SECONDS 5 CACHE STRING "Seconds each fuzz.<target> test runs its fuzzer")

add_custom_target(halfdr_fuzz)

# halfdr_fuzz_target(name dictionary libraries...): tests/fuzz/<name>.cpp, its seed corpus
# tests/fuzz/corpus/<name>, and the ctest fuzz.<name>.
function(halfdr_fuzz_target name dictionary)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE halfdr_fuzz_support halfdr_warnings ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(${name} PRIVATE HALFDR_SOURCE_DIR="${HALFDR_SOURCE_DIR}")
  add_dependencies(halfdr_fuzz ${name})
  add_test(NAME fuzz.${name}
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}> -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   -DDICTIONARY=${dictionary} -DSECONDS=${HALFDR_FUZZ_SECONDS}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${name}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  # Leaks that third-party libraries keep are suppressed as in the sanitizer build.
  math(EXPR timeout "${HALFDR_FUZZ_SECONDS} + 300")
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout}
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${HALFDR_SOURCE_DIR}/tests/lsan_suppressions.txt:print_suppressions=0")
endfunction()

set(dictionaries ${CMAKE_CURRENT_SOURCE_DIR})
halfdr_fuzz_target(fuzz_rig ${dictionaries}/yaml.dict)
halfdr_fuzz_target(fuzz_orbit ${dictionaries}/yaml.dict)
halfdr_fuzz_target(fuzz_scene ${dictionaries}/yaml.dict halfdr_sim)
halfdr_fuzz_target(fuzz_urdf ${dictionaries}/urdf.dict)
halfdr_fuzz_target(fuzz_dataset ${CMAKE_CURRENT_BINARY_DIR}/dataset.dict)
halfdr_fuzz_target(fuzz_joint_stream ${dictionaries}/csv.dict)
halfdr_fuzz_target(fuzz_oni ${dictionaries}/oni.dict)
