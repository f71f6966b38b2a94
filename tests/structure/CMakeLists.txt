# The libraries' order is the build's: a folder sees only its own headers and those of the
# folders it depends on (halfdr_library in the top-level CMakeLists.txt). Two probes compiled
# as geometry's code is: one including what geometry stands on builds; one including the
# method, above it, does not. Neither is built with the rest (EXCLUDE_FROM_ALL).
add_library(structure_right_way_include OBJECT EXCLUDE_FROM_ALL right_way_include.cpp)
target_link_libraries(structure_right_way_include PRIVATE halfdr_geometry halfdr_warnings)
add_library(structure_wrong_way_include OBJECT EXCLUDE_FROM_ALL wrong_way_include.cpp)
target_link_libraries(structure_wrong_way_include PRIVATE halfdr_geometry halfdr_warnings)
add_test(NAME structure.right_way_include_builds
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target structure_right_way_include)
add_test(NAME structure.wrong_way_include_fails
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target structure_wrong_way_include)
set_tests_properties(structure.wrong_way_include_fails PROPERTIES
                     PASS_REGULAR_EXPRESSION "halfdr/method/half_dr.h: No such file or directory")
