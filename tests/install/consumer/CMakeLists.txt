# A project outside halfdr that uses the installed package (tests/install/install_test.cmake).
cmake_minimum_required(VERSION 3.25)
project(halfdr_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(halfdr 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE halfdr::pipeline halfdr::sim)
target_compile_definitions(consumer PRIVATE HALFDR_DATA_DIR="${halfdr_DATA_DIR}")
