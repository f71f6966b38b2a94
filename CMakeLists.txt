cmake_minimum_required(VERSION 3.25)
project(halfdr VERSION 0.2.0 LANGUAGES C CXX)

# halfdr: half-diminished reality for robot teleoperation with three RGB-D sensors.
# Layout and dependency direction: tools -> sim -> testbench -> pipeline (docs/layout.md).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HALFDR_WITH_OPENNI2 "Build the live OpenNI2 (Xtion) frame source" ON)
option(HALFDR_WITH_OSMESA "Build the OSMesa offscreen arm rasterizer" ON)
option(HALFDR_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(HALFDR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HALFDR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(HALFDR_FUZZ "Build the libFuzzer targets of the input parsers (tests/fuzz; needs clang)" OFF)

# Everything the command line needs ends up in <build>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Installed layout (GNUInstallDirs): bin/halfdr, lib/libhalfdr_*.so, include/halfdr/,
# share/halfdr/{robots,scenes}, lib/cmake/halfdr (find_package), and with OpenNI2 the private
# driver layout lib/halfdr/openni2 (below). RUNPATHs are relative ($ORIGIN), so the prefix
# can be moved.
include(GNUInstallDirs)
set(HALFDR_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/halfdr)
set(HALFDR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/halfdr)
set(HALFDR_INSTALL_OPENNI2_DIR ${CMAKE_INSTALL_LIBDIR}/halfdr/openni2)
# halfdr_relative_dir(out from to): the path from install directory <from> to <to>, each
# relative to the prefix or absolute; "." when they are the same.
function(halfdr_relative_dir out from to)
  foreach(dir IN ITEMS from to)
    if(IS_ABSOLUTE "${${dir}}")
      set(${dir}_full "${${dir}}")
    else()
      set(${dir}_full "${CMAKE_INSTALL_PREFIX}/${${dir}}")
    endif()
  endforeach()
  file(RELATIVE_PATH relative "${from_full}" "${to_full}")
  string(REGEX REPLACE "/$" "" relative "${relative}")
  if(relative STREQUAL "")
    set(relative ".")
  endif()
  set(${out} "${relative}" PARENT_SCOPE)
endfunction()
# halfdr_install_rpath(target dir [dirs...]): the target is installed in <dir> and finds
# its libraries in <dirs>.
function(halfdr_install_rpath target dir)
  foreach(to IN LISTS ARGN)
    halfdr_relative_dir(relative ${dir} ${to})
    if(relative STREQUAL ".")
      set_property(TARGET ${target} APPEND PROPERTY INSTALL_RPATH "$ORIGIN")
    else()
      set_property(TARGET ${target} APPEND PROPERTY INSTALL_RPATH "$ORIGIN/${relative}")
    endif()
  endforeach()
endfunction()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d videoio highgui photo)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)
find_package(console_bridge REQUIRED)
# Boost.Beast and Asio (headers only): halfdr serve's HTTP and WebSocket server.
find_package(Boost 1.74 REQUIRED)
# GCC, with the sanitizers, warns inside Boost.Beast's HTTP parser that a boost::optional
# "may be used uninitialized" (a false positive in Boost's headers, not in our code): off
# for the targets that compile the parser.
set(HALFDR_BEAST_WARNINGS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
find_package(Threads REQUIRED)
# urdfdom parses with TinyXML; halfdr uses it directly only to locate XML syntax errors.
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
# Bullet's CMake config on Debian points at paths that do not exist; its pkg-config file works.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(embree 3 REQUIRED)
# Highway, its headers only: SIMD compiled for several instruction sets, the one to run
# chosen by halfdr at run time (halfdr/common/simd.h).
find_package(hwy REQUIRED)

# An optional back-end: ON by default; when its package is missing, configuring stops and
# says how to install it or switch it off.
function(halfdr_optional_package option prefix module debian_package)
  if(${option})
    pkg_check_modules(${prefix} IMPORTED_TARGET ${module})
    if(NOT ${prefix}_FOUND)
      message(FATAL_ERROR "${option} is ON but ${module} was not found: install "
                          "${debian_package} or configure with -D${option}=OFF")
    endif()
  endif()
endfunction()
halfdr_optional_package(HALFDR_WITH_OPENNI2 OPENNI2 libopenni2 libopenni2-dev)
halfdr_optional_package(HALFDR_WITH_OSMESA OSMESA osmesa libosmesa6-dev)

# OpenNI2 loads its drivers from OpenNI2/Drivers/ beside the libOpenNI2.so.0 the process
# loaded. The build tree keeps a private copy of that layout, lib/openni2/, holding a link to
# the system library, links to the system's drivers (Xtion, .oni playback) and halfdr's
# simulated sensors (sim/openni2_driver). Targets that load OpenNI2 find this directory
# first through their RUNPATH (halfdr_use_private_openni2), so nothing system-wide changes.
if(HALFDR_WITH_OPENNI2)
  set(HALFDR_OPENNI2_DIR ${CMAKE_BINARY_DIR}/lib/openni2)
  set(HALFDR_OPENNI2_DRIVER_DIR ${HALFDR_OPENNI2_DIR}/OpenNI2/Drivers)
  find_library(HALFDR_OPENNI2_LIBRARY NAMES libOpenNI2.so.0 OpenNI2 HINTS ${OPENNI2_LIBRARY_DIRS} REQUIRED)
  file(REAL_PATH ${HALFDR_OPENNI2_LIBRARY} openni2_real)
  get_filename_component(openni2_system_dir ${openni2_real} DIRECTORY)
  file(MAKE_DIRECTORY ${HALFDR_OPENNI2_DRIVER_DIR})
  file(CREATE_LINK ${openni2_real} ${HALFDR_OPENNI2_DIR}/libOpenNI2.so.0 SYMBOLIC)
  file(GLOB openni2_system_drivers ${openni2_system_dir}/OpenNI2/Drivers/lib*.so.0)
  set(openni2_driver_links "")
  foreach(driver IN LISTS openni2_system_drivers)
    get_filename_component(name ${driver} NAME)
    if(NOT name STREQUAL "libDummyDevice.so.0")
      file(CREATE_LINK ${driver} ${HALFDR_OPENNI2_DRIVER_DIR}/${name} SYMBOLIC)
      list(APPEND openni2_driver_links ${HALFDR_OPENNI2_DRIVER_DIR}/${name})
    endif()
  endforeach()
  # The same layout installed: the links (still to the system's files) and, from
  # sim/CMakeLists.txt, the simulated sensors' driver.
  install(FILES ${HALFDR_OPENNI2_DIR}/libOpenNI2.so.0 DESTINATION ${HALFDR_INSTALL_OPENNI2_DIR})
  install(FILES ${openni2_driver_links} DESTINATION ${HALFDR_INSTALL_OPENNI2_DIR}/OpenNI2/Drivers)
endif()
# For a target installed in the lib directory.
function(halfdr_use_private_openni2 target)
  if(HALFDR_WITH_OPENNI2)
    set_property(TARGET ${target} APPEND PROPERTY BUILD_RPATH ${HALFDR_OPENNI2_DIR})
    halfdr_install_rpath(${target} ${CMAKE_INSTALL_LIBDIR} ${HALFDR_INSTALL_OPENNI2_DIR})
  endif()
endfunction()

# The benchmark programs need Google Benchmark; without it they are left out.
set(HALFDR_BENCHMARKS OFF)
if(HALFDR_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    set(HALFDR_BENCHMARKS ON)
  else()
    message(STATUS "halfdr: Google Benchmark not found, building without the benchmark programs "
                   "(install libbenchmark-dev, or configure with -DHALFDR_BUILD_BENCHMARKS=OFF to silence this)")
  endif()
endif()

# The same bytes on every processor (docs/method.md#the-same-bytes-on-every-machine): no
# multiply and add fused into one rounding, in the baseline code (where it would only come
# with -march flags) and in the per-target builds of the vector code, which may use FMA
# instructions; and Eigen's exact square root, not its approximate reciprocal square root,
# whose last bits differ between processors (EIGEN_FAST_MATH).
add_compile_options(-ffp-contract=off)
add_compile_definitions(EIGEN_FAST_MATH=0)

# Warnings are errors for the project's own targets; third-party headers come in as SYSTEM
# through their imported targets.
add_library(halfdr_warnings INTERFACE)
target_compile_options(halfdr_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion
  -Werror)

if(HALFDR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The fuzz targets need libFuzzer, which only clang has. All of halfdr is compiled with
# coverage instrumentation (fuzzer-no-link) so that libFuzzer sees the parsers' branches in
# the shared libraries; only the targets in tests/fuzz link libFuzzer's main.
if(HALFDR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HALFDR_FUZZ needs clang (libFuzzer), but the C++ compiler is "
                        "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}): configure a fresh build "
                        "directory with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The libraries are shared so that the simulated OpenNI2 driver, which OpenNI2 loads into
# the process, runs the same single copy of the simulator and pipeline code as halfdr.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Source and data locations are compiled in so that tools and tests find the shipped robot
# and scenes from any working directory.
set(HALFDR_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# The libraries compile as unity builds, in batches of 8 files: most of a file's compile time
# is the headers it shares with its neighbours (OpenCV, Eigen, yaml-cpp, nlohmann-json). A
# file that includes itself again (Highway's per-target code, HWY_TARGET_INCLUDE) is
# compiled alone (SKIP_UNITY_BUILD_INCLUSION).
set(HALFDR_UNITY UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)

# halfdr_library(NAME SOURCES files... [PUBLIC targets...] [PRIVATE targets...]): one folder
# of the code (include/halfdr/NAME/ for its headers, src/ for the rest) as the shared library
# halfdr_NAME, exported as halfdr::NAME. It sees only its own headers and those of the
# libraries it names: an include of a folder it does not depend on fails to build
# (cli.wrong_way_include).
function(halfdr_library name)
  cmake_parse_arguments(arg "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(halfdr_${name} SHARED ${arg_SOURCES})
  add_library(halfdr::${name} ALIAS halfdr_${name})
  set_target_properties(halfdr_${name} PROPERTIES EXPORT_NAME ${name} ${HALFDR_UNITY})
  target_include_directories(halfdr_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(halfdr_${name} PUBLIC ${arg_PUBLIC} PRIVATE halfdr_warnings ${arg_PRIVATE})
  # Every library it uses named: a missing one fails at its own link, not in a user's
  # program. (The sanitizers' runtimes are linked into the programs only.)
  if(NOT HALFDR_SANITIZE AND NOT HALFDR_FUZZ)
    target_link_options(halfdr_${name} PRIVATE -Wl,--no-undefined)
  endif()
  halfdr_install_rpath(halfdr_${name} ${CMAKE_INSTALL_LIBDIR} ${CMAKE_INSTALL_LIBDIR})
  install(TARGETS halfdr_${name} EXPORT halfdrTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/halfdr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
# halfdr_umbrella(NAME targets...): halfdr::NAME, all of those targets at once.
function(halfdr_umbrella name)
  add_library(halfdr_${name} INTERFACE)
  add_library(halfdr::${name} ALIAS halfdr_${name})
  set_target_properties(halfdr_${name} PROPERTIES EXPORT_NAME ${name})
  target_link_libraries(halfdr_${name} INTERFACE ${ARGN})
  install(TARGETS halfdr_${name} EXPORT halfdrTargets)
endfunction()

add_subdirectory(pipeline)
add_subdirectory(testbench)
add_subdirectory(server)
add_subdirectory(sim)
add_subdirectory(tools)

# The shipped robot and scenes (not the README's pictures); the installed halfdr finds them
# relative to itself.
install(DIRECTORY robots scenes DESTINATION ${HALFDR_INSTALL_DATADIR}
        PATTERN paper_debris_frame135.png EXCLUDE PATTERN paper_debris_frame135_truth.png EXCLUDE PATTERN hard_scenes.png EXCLUDE PATTERN xtion_depth.png EXCLUDE)

# find_package(halfdr): the targets halfdr::pipeline, halfdr::testbench and halfdr::sim (and
# each folder's, cmake/halfdrConfig.cmake.in), and halfdr_DATA_DIR.
include(CMakePackageConfigHelpers)
install(EXPORT halfdrTargets NAMESPACE halfdr:: DESTINATION ${HALFDR_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/halfdrConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/halfdrConfig.cmake
  INSTALL_DESTINATION ${HALFDR_INSTALL_CMAKEDIR}
  PATH_VARS HALFDR_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/halfdrConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/halfdrConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/halfdrConfigVersion.cmake
  DESTINATION ${HALFDR_INSTALL_CMAKEDIR})

if(HALFDR_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

if(HALFDR_BUILD_TESTS)
  find_package(GTest QUIET)
  if(GTest_FOUND)
    enable_testing()
    add_subdirectory(tests)
  else()
    message(STATUS "halfdr: GoogleTest not found, building without the test suite "
                   "(install libgtest-dev and libgmock-dev, or configure with -DHALFDR_BUILD_TESTS=OFF to silence this)")
  endif()
endif()
