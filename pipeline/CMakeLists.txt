# halfdr::pipeline: what runs with real sensors, beside the robot. No Embree, no Bullet, and
# nothing of the test-bench (testbench/). One library per folder, each depending only on the
# folders below it: common <- geometry <- robot <- input <- method.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(robot)
add_subdirectory(input)
add_subdirectory(method)
halfdr_umbrella(pipeline halfdr_common halfdr_geometry halfdr_robot halfdr_input halfdr_method)
