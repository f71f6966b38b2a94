# eval_figures(IN OUT [PATH]): a JSON output of halfdr (eval's, calibrate's report) without
# what differs from run to run (every "ms_per_frame" object, overall and per frame) and from
# commit to commit ("halfdr_commit"), with PATH, when given, written as DIR: the figures
# alone, to compare byte for byte.
function(eval_figures in out)
  file(READ "${in}" json)
  if(ARGC GREATER 2)
    string(REPLACE "${ARGV2}" "DIR" json "${json}")
  endif()
  string(REGEX REPLACE "\"ms_per_frame\": *{[^}]*}" "" json "${json}")
  string(REGEX REPLACE "\"halfdr_commit\": *\"[^\"]*\",?" "" json "${json}")
  file(WRITE "${out}" "${json}")
endfunction()
