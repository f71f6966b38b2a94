# Runs one fuzz target for SECONDS on a fresh empty corpus directory plus the seed corpus
# SEEDS, with DICTIONARY; fails when libFuzzer reports a finding (a crash, an abort of the
# target, a leak, a timeout, running out of memory), whose input it leaves in
# WORK/artifacts.
#   cmake -DFUZZER=... -DSEEDS=... -DDICTIONARY=... -DSECONDS=5 -DWORK=... -P run_fuzzer.cmake

foreach(var FUZZER SEEDS DICTIONARY SECONDS WORK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_fuzzer.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus ${WORK}/artifacts)
execute_process(
  COMMAND ${FUZZER} ${WORK}/corpus ${SEEDS} -dict=${DICTIONARY} -max_total_time=${SECONDS} -timeout=10
          -rss_limit_mb=2048 -artifact_prefix=${WORK}/artifacts/ -print_final_stats=1
  RESULT_VARIABLE result)
file(GLOB findings ${WORK}/artifacts/*)
if(NOT result EQUAL 0 OR findings)
  message(FATAL_ERROR "${FUZZER}: libFuzzer reported a finding (exit ${result}); the input is in "
                      "${WORK}/artifacts/ (run the target on that file to reproduce it)")
endif()
