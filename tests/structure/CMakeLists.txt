# The libraries' order is the build's: a folder sees only its own headers and those of the
# folders it depends on (halfdr_library in the top-level CMakeLists.txt). Two probes compiled
# with geometry's include directories (its own and those of what it links, transitively):
# one including what geometry stands on builds; one including the method, above it, does
# not. Neither is built with the rest (EXCLUDE_FROM_ALL), and neither depends on building a
# library, so that the tests never rebuild what other tests run.
set(geometry_includes $<TARGET_PROPERTY:halfdr_geometry,INTERFACE_INCLUDE_DIRECTORIES>)
foreach(probe right_way_include wrong_way_include)
  add_library(structure_${probe} OBJECT EXCLUDE_FROM_ALL ${probe}.cpp)
  target_include_directories(structure_${probe} PRIVATE ${geometry_includes})
  target_link_libraries(structure_${probe} PRIVATE halfdr_warnings)
endforeach()
add_test(NAME structure.right_way_include_builds
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target structure_right_way_include)
add_test(NAME structure.wrong_way_include_fails
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target structure_wrong_way_include)
set_tests_properties(structure.wrong_way_include_fails PROPERTIES
                     PASS_REGULAR_EXPRESSION "halfdr/method/half_dr.h: No such file or directory")
