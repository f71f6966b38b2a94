# same_files(A B NAMES WHY): fails naming the first file of NAMES (paths relative to both
# directories) whose bytes differ between A and B, with WHY saying what that means.
function(same_files a b names why)
  foreach(name ${names})
    execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${a}/${name}" "${b}/${name}"
                    RESULT_VARIABLE different)
    if(different)
      message(FATAL_ERROR "${name}: ${why}")
    endif()
  endforeach()
endfunction()
