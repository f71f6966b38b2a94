# halfdr orbit --csv, read back: the header names the frame, its time and each joint in
# degrees; one line per frame of the orbit; the first and last lines are the orbit's first
# and last keyframes (robots/hp3j/debris_removal_orbit.yaml: -60, 0, 0, 0, -45, 0 at 0 s and
# 9 s), each angle to 1e-12 deg (it goes through radians and back).
#   EXE, WORK   the binary, a scratch directory
include(${CMAKE_CURRENT_LIST_DIR}/run_halfdr.cmake)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
run_halfdr(orbit --csv "${WORK}/orbit.csv")
file(STRINGS "${WORK}/orbit.csv" lines)
list(LENGTH lines count)
if(NOT count EQUAL 272)
  message(FATAL_ERROR "orbit.csv has ${count} lines; expected a header and 271 frames")
endif()
list(GET lines 0 header)
set(expected_header "frame,t_s,joint_s_deg,joint_l_deg,joint_u_deg,joint_r_deg,joint_b_deg,joint_t_deg")
if(NOT header STREQUAL expected_header)
  message(FATAL_ERROR "orbit.csv header \"${header}\"; expected \"${expected_header}\"")
endif()
list(GET lines 1 first)
list(GET lines 271 last)
set(minus_60 "-(60|59\\.99999999999[0-9]*)")
if(NOT first MATCHES "^0,0,${minus_60},0,0,0,-45,0$" OR NOT last MATCHES "^270,9,${minus_60},0,0,0,-45,0$")
  message(FATAL_ERROR "orbit.csv's first and last frames: \"${first}\", \"${last}\"; expected the keyframes at 0 s and 9 s")
endif()
# The frame at the paper's input images, t = 4.5 s (frame 135): the keyframe 0, 26, -12.
list(GET lines 136 middle)
if(NOT middle MATCHES "^135,4\\.5,0,(26|26\\.00000000000[0-9]*|25\\.99999999999[0-9]*),-12,0,-45,0$")
  message(FATAL_ERROR "orbit.csv frame 135: \"${middle}\"; expected \"135,4.5,0,26,-12,0,-45,0\"")
endif()
