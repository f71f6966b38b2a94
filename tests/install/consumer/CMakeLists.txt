# A project outside halfdr that uses the installed package's pipeline alone, as a program
# beside a robot does (tests/install/install_test.cmake).
cmake_minimum_required(VERSION 3.25)
project(halfdr_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The version the installed package must be compatible with (install_test.cmake passes
# halfdr's own MAJOR.MINOR).
find_package(halfdr ${HALFDR_VERSION_WANTED} REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE halfdr::pipeline)
target_compile_definitions(consumer PRIVATE HALFDR_DATA_DIR="${halfdr_DATA_DIR}")
