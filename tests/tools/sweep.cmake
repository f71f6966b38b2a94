# halfdr sweep and halfdr report as a user runs them, one scenario per test.
#   EXE        the halfdr binary
#   SCENE      the scene file the grids name
#   SCENARIO   grid: a tiny grid (2 frames, perfect and xtion, seeds 1 and 2) run, run
#                again, restarted after a cut, and in two shards; leaves the shards in WORK
#              errors: the grid file's errors and a bad results file
#              report: halfdr report on the grid scenario's shards and on made-up results
#   WORK       a scratch directory, emptied first
#   GRID_WORK  with report: the grid scenario's WORK
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

include(${CMAKE_CURRENT_LIST_DIR}/cli_support.cmake)

# The lines of a file (JSON lines hold no ";"), into var.
function(read_lines file var)
  file(READ "${file}" content)
  string(REGEX MATCHALL "[^\n]+" lines "${content}")
  set(${var} "${lines}" PARENT_SCOPE)
endfunction()

function(expect_same a b why)
  execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${a}" "${b}" RESULT_VARIABLE different)
  if(different)
    message(FATAL_ERROR "${a} and ${b} differ: ${why}")
  endif()
endfunction()

function(expect_file_text file expected)
  file(READ "${file}" content)
  if(NOT content STREQUAL expected)
    message(FATAL_ERROR "${file} holds:\n${content}\nexpected:\n${expected}")
  endif()
endfunction()

if(SCENARIO STREQUAL "grid")
  file(WRITE "${WORK}/grid.yaml" "sweep:\n  scenes: [${SCENE}]\n  sensors: [perfect, xtion]\n  seeds: [1, 2]\n  frames: \"130:132\"\n")
  # The perfect sensor has no noise: one run, at the first seed.
  set(ids "${SCENE}|perfect|1|zero-crossing|1" "${SCENE}|xtion|1|zero-crossing|1" "${SCENE}|xtion|1|zero-crossing|2")

  halfdr(sweep --grid grid.yaml --out full.jsonl)
  expect_success("3 runs in the grid; 0 already in full.jsonl (skipped), 3 to do"
                 "run 3/3 ${SCENE}|xtion|1|zero-crossing|2: precision 0.9" "sweep done: 3 runs made")
  read_lines("${WORK}/full.jsonl" lines)
  list(LENGTH lines count)
  if(NOT count EQUAL 3)
    message(FATAL_ERROR "full.jsonl has ${count} lines; expected 3 (perfect collapses to one run)")
  endif()
  set(precisions "")
  foreach(i 0 1 2)
    list(GET lines ${i} line)
    list(GET ids ${i} id)
    string(JSON run GET "${line}" run)
    string(JSON sensor GET "${line}" sensor)
    string(JSON seed GET "${line}" seed)
    string(JSON frames GET "${line}" frames)
    string(JSON precision GET "${line}" figures precision)
    string(JSON psnr GET "${line}" figures psnr_db pipeline)
    if(NOT run STREQUAL id OR NOT frames STREQUAL "130:132")
      message(FATAL_ERROR "line ${i}: run \"${run}\", frames \"${frames}\"; expected \"${id}\", \"130:132\"")
    endif()
    if(NOT (precision GREATER 0.9 AND precision LESS_EQUAL 1 AND psnr GREATER 25))
      message(FATAL_ERROR "line ${i}: precision ${precision}, PSNR ${psnr} dB are not eval's figures")
    endif()
    foreach(dropped "\"per_frame\"" "\"modes\"" "ms_per_frame")
      string(FIND "${line}" "${dropped}" found)
      if(NOT found EQUAL -1)
        message(FATAL_ERROR "line ${i} holds ${dropped}")
      endif()
    endforeach()
    list(APPEND precisions "${precision}")
  endforeach()
  list(GET precisions 1 p1)
  list(GET precisions 2 p2)
  if(p1 STREQUAL p2)
    message(FATAL_ERROR "seeds 1 and 2 of the xtion sensor gave the same precision ${p1}: is the seed passed on?")
  endif()
  # A run's figures are eval's for the same scene, frames, sensor, seed and mode, to the bit.
  halfdr(eval --scene "${SCENE}" --frames 130:132 --sensor xtion --seed 2 --mode zero-crossing --json eval.json)
  expect_success()
  file(READ "${WORK}/eval.json" eval)
  list(GET lines 2 line)
  foreach(figure "precision" "recall" "class_c_detection" "psnr_db;pipeline" "psnr_db;inpaint")
    string(JSON from_sweep GET "${line}" figures ${figure})
    string(JSON from_eval GET "${eval}" ${figure})
    if(NOT from_sweep STREQUAL from_eval)
      message(FATAL_ERROR "run 3's ${figure} is ${from_sweep}; halfdr eval on the same run says ${from_eval}")
    endif()
  endforeach()

  halfdr(sweep --grid grid.yaml --out again.jsonl)
  expect_success("3 to do")
  expect_same("${WORK}/full.jsonl" "${WORK}/again.jsonl" "the same grid and seeds should give the same bytes")

  halfdr(sweep --grid grid.yaml --out full.jsonl)
  expect_success("3 already in full.jsonl (skipped), 0 to do" "sweep done: 0 runs made, 3 skipped")
  expect_same("${WORK}/full.jsonl" "${WORK}/again.jsonl" "a restart with nothing to do changed the file")

  # An interrupted run: the last line cut short is dropped and that run done again.
  file(READ "${WORK}/full.jsonl" content)
  string(LENGTH "${content}" length)
  math(EXPR keep "${length} - 40")
  string(SUBSTRING "${content}" 0 ${keep} cut)
  file(WRITE "${WORK}/cut.jsonl" "${cut}")
  halfdr(sweep --grid grid.yaml --out cut.jsonl)
  expect_success("cut.jsonl:3: dropped a cut last line" "2 already in cut.jsonl (skipped), 1 to do"
                 "run 1/1 ${SCENE}|xtion|1|zero-crossing|2")
  expect_same("${WORK}/full.jsonl" "${WORK}/cut.jsonl" "the redone run should end the file as the full sweep does")

  # A bad line before the last is an error, and nothing runs.
  list(GET lines 0 first)
  list(GET lines 2 third)
  file(WRITE "${WORK}/bad.jsonl" "${first}\ngarbage\n${third}\n")
  halfdr(sweep --grid grid.yaml --out bad.jsonl)
  expect_error("bad.jsonl:2: not a sweep result line")

  # A parameters file for every run: its lines say so, and results made without it are
  # not taken for its runs.
  file(WRITE "${WORK}/off.yaml" "params:\n  memory: 0\n  color_transfer: 0\n")
  file(WRITE "${WORK}/grid_off.yaml"
       "sweep:\n  scenes: [${SCENE}]\n  sensors: [perfect]\n  seeds: [1, 2]\n  frames: \"130:132\"\n  parameters: off.yaml\n")
  halfdr(sweep --grid grid_off.yaml --out full.jsonl)
  expect_error("full.jsonl:1: run \"${SCENE}|perfect|1|zero-crossing|1\" was made with the default parameters; the grid "
               "asks for parameters \"off.yaml\": write to a new --out file")
  halfdr(sweep --grid grid_off.yaml --out off.jsonl)
  expect_success("run 1/1 ${SCENE}|perfect|1|zero-crossing|1")
  file(READ "${WORK}/off.jsonl" off_line)
  string(JSON off_parameters GET "${off_line}" parameters)
  if(NOT off_parameters STREQUAL "off.yaml")
    message(FATAL_ERROR "the line of a run with parameters off.yaml says \"${off_parameters}\"")
  endif()

  # Shards: runs 0 and 2 in 0/2, run 1 in 1/2; together the full grid, line for line.
  halfdr(sweep --grid grid.yaml --out shard0.jsonl --shard 0/2)
  expect_success("3 runs in the grid, 2 in shard 0/2" "run 2/2 ${SCENE}|xtion|1|zero-crossing|2")
  halfdr(sweep --grid grid.yaml --out shard1.jsonl --shard 1/2)
  expect_success("3 runs in the grid, 1 in shard 1/2" "run 1/1 ${SCENE}|xtion|1|zero-crossing|1")
  read_lines("${WORK}/shard0.jsonl" shard0)
  read_lines("${WORK}/shard1.jsonl" shard1)
  list(LENGTH shard0 n0)
  list(LENGTH shard1 n1)
  if(NOT n0 EQUAL 2 OR NOT n1 EQUAL 1)
    message(FATAL_ERROR "shards hold ${n0} and ${n1} lines; expected 2 and 1")
  endif()
  set(together ${shard0} ${shard1})
  set(all ${lines})
  list(SORT together)
  list(SORT all)
  if(NOT together STREQUAL all)
    message(FATAL_ERROR "shards 0/2 and 1/2 together do not hold the full grid's lines")
  endif()

elseif(SCENARIO STREQUAL "errors")
  # One grid per problem; each message names the file, the line, the key and the value.
  function(grid_error name body expected)
    message("case ${name}")
    file(REMOVE "${WORK}/out.jsonl")
    file(WRITE "${WORK}/grid.yaml" "sweep:\n${body}")
    halfdr(sweep --grid grid.yaml --out out.jsonl)
    expect_error("${expected}")
    if(EXISTS "${WORK}/out.jsonl")
      message(FATAL_ERROR "case ${name}: a grid with errors wrote out.jsonl")
    endif()
  endfunction()
  set(ok_scene "  scenes: [${SCENE}]\n")
  grid_error(unknown_key "${ok_scene}  sensors: [xtion]\n  sensor: [perfect]\n"
             "grid.yaml:4: sweep: unknown key \"sensor\"; expected one of: every, frames, generated, modes, noise_levels, parameters, scenes, seeds, sensors")
  grid_error(unknown_sensor "${ok_scene}  sensors: [perfect, kinect]\n"
             "grid.yaml:3: sweep: sensors[1] (\"kinect\"): sensor model \"kinect\": expected perfect, xtion or xtion_stacked")
  grid_error(negative_level "${ok_scene}  sensors: [xtion]\n  noise_levels: [1, -0.5]\n"
             "grid.yaml:4: sweep: noise_levels[1] (\"-0.5\"): expected a noise level in [0, 100]")
  grid_error(bad_mode "${ok_scene}  sensors: [xtion]\n  modes: [paper, magic]\n"
             "grid.yaml:4: sweep: modes[1] (\"magic\"): mode \"magic\": expected paper or zero-crossing")
  grid_error(empty_list "${ok_scene}  sensors: []\n"
             "grid.yaml:3: sweep: sensors is empty; expected a sequence of at least one sensor preset")
  grid_error(missing_scene "  scenes: [absent.yaml]\n  sensors: [xtion]\n"
             "grid.yaml:2: sweep: scenes[0] (\"absent.yaml\"): absent.yaml: cannot open the file")
  grid_error(bad_seed "${ok_scene}  sensors: [xtion]\n  seeds: [3, -1]\n"
             "grid.yaml:4: sweep: seeds[1] (\"-1\"): expected an integer seed >= 0")
  grid_error(bad_frames "${ok_scene}  sensors: [xtion]\n  frames: \"300:400\"\n"
             "grid.yaml:4: sweep: scene \"${SCENE}\" (271 frames): --frames \"300:400\": expected A:B")
  # Every problem of a grid at once.
  file(WRITE "${WORK}/grid.yaml" "sweep:\n${ok_scene}  sensors: [kinect]\n  modes: [magic]\n")
  halfdr(sweep --grid grid.yaml --out out.jsonl)
  expect_error("grid.yaml:3: sweep: sensors[0]" "grid.yaml:4: sweep: modes[0]")

elseif(SCENARIO STREQUAL "report")
  halfdr(report "${GRID_WORK}/shard0.jsonl" "${GRID_WORK}/shard1.jsonl" --out rep)
  expect_success("report: 3 runs from 2 file(s); values per axis: scene 1, sensor 2, noise_level 1, mode 1, seed 2")
  foreach(name index.html results.csv by_scene.csv by_sensor.csv by_noise_level.csv by_mode.csv by_seed.csv)
    if(NOT EXISTS "${WORK}/rep/${name}")
      message(FATAL_ERROR "report wrote no rep/${name}")
    endif()
  endforeach()
  set(figures "precision,recall,class_c_detection,psnr_pipeline_db,psnr_past_only_db,psnr_homography_db,psnr_inpaint_db")
  read_lines("${WORK}/rep/by_sensor.csv" rows)
  list(LENGTH rows count)
  list(GET rows 0 header)
  if(NOT count EQUAL 3 OR NOT header STREQUAL "sensor,runs,${figures}")
    message(FATAL_ERROR "by_sensor.csv: ${count} rows, header \"${header}\"; expected 3 rows, \"sensor,runs,${figures}\"")
  endif()
  list(GET rows 1 perfect)
  list(GET rows 2 xtion)
  # The perfect sensor's past image is exact: its past-only PSNR is "inf".
  if(NOT perfect MATCHES "^perfect,1,0\\.9[0-9]*,0\\.9[0-9]*,0\\.9[0-9]*,[2-9][0-9.]*,inf,[0-9.]+,[0-9.]+$" OR
     NOT xtion MATCHES "^xtion,2,0\\.9[0-9]*,0\\.[0-9]+,0\\.9[0-9]*,[2-9][0-9.]*,[0-9.]+,[0-9.]+,[0-9.]+$")
    message(FATAL_ERROR "by_sensor.csv rows:\n${perfect}\n${xtion}")
  endif()
  read_lines("${WORK}/rep/by_seed.csv" rows)
  list(GET rows 1 seed1)
  list(GET rows 2 seed2)
  if(NOT seed1 MATCHES "^1,2," OR NOT seed2 MATCHES "^2,1,")
    message(FATAL_ERROR "by_seed.csv rows:\n${seed1}\n${seed2}\nexpected seed 1 in 2 runs, seed 2 in 1")
  endif()
  read_lines("${WORK}/rep/results.csv" rows)
  list(LENGTH rows count)
  if(NOT count EQUAL 4)
    message(FATAL_ERROR "results.csv has ${count} rows; expected a header and 3 runs")
  endif()
  file(READ "${WORK}/rep/index.html" html)
  foreach(text "<h2>By sensor</h2>" "precision by sensor</text>" "<h2>All runs</h2>")
    string(FIND "${html}" "${text}" found)
    if(found EQUAL -1)
      message(FATAL_ERROR "index.html lacks ${text}")
    endif()
  endforeach()

  # Made-up results, to check the means: the level-2 run first (levels sort by value),
  # a "changed" object in the xtion runs only, a PSNR that is undefined.
  set(s "\"scene\":\"s.yaml\",\"mode\":\"paper\",\"seed\":1,\"frames\":\"0:10\",\"every\":1")
  file(WRITE "${WORK}/made_up.jsonl"
       "{\"run\":\"s.yaml|xtion|2|paper|1\",${s},\"sensor\":\"xtion\",\"noise_level\":2,\"figures\":{\"precision\":0.8,\"recall\":0.6,\"class_c_detection\":0.25,\"psnr_db\":{\"pipeline\":20,\"past_only\":15,\"homography\":10,\"inpaint\":8},\"changed\":{\"pixels\":300,\"psnr_db\":{\"pipeline\":18}}}}\n"
       "{\"run\":\"s.yaml|perfect|0.5|paper|1\",${s},\"sensor\":\"perfect\",\"noise_level\":0.5,\"figures\":{\"precision\":1.0,\"recall\":0.5,\"class_c_detection\":1,\"psnr_db\":{\"pipeline\":40,\"past_only\":null,\"homography\":20,\"inpaint\":18}}}\n"
       "{\"run\":\"s.yaml|xtion|0.5|paper|1\",${s},\"sensor\":\"xtion\",\"noise_level\":0.5,\"figures\":{\"precision\":0.9,\"recall\":0.7,\"class_c_detection\":0.5,\"psnr_db\":{\"pipeline\":30,\"past_only\":25,\"homography\":20,\"inpaint\":18},\"changed\":{\"pixels\":100,\"psnr_db\":{\"pipeline\":28}}}}\n")
  halfdr(report made_up.jsonl --out made_up)
  expect_success("report: 3 runs from 1 file(s)")
  set(header "${figures},changed_pixels,changed_psnr_db_pipeline")
  expect_file_text("${WORK}/made_up/by_noise_level.csv"
                   "noise_level,runs,${header}\n0.5,2,0.95,0.6,0.75,35,25,20,18,100,28\n2,1,0.8,0.6,0.25,20,15,10,8,300,18\n")
  expect_file_text("${WORK}/made_up/by_sensor.csv"
                   "sensor,runs,${header}\nxtion,2,0.8500000000000001,0.6499999999999999,0.375,25,20,15,13,200,23\nperfect,1,1,0.5,1,40,n/a,20,18,n/a,n/a\n")
  file(READ "${WORK}/made_up/index.html" html)
  foreach(text "precision by noise_level</text>" "<polyline" "changed.psnr_db.pipeline by noise_level</text>")
    string(FIND "${html}" "${text}" found)
    if(found EQUAL -1)
      message(FATAL_ERROR "made_up/index.html lacks ${text}")
    endif()
  endforeach()

  # Bad lines: every one named by file and line.
  file(WRITE "${WORK}/bad.jsonl" "{\"run\":\"a\",${s},\"sensor\":\"xtion\",\"noise_level\":1,\"figures\":{}}\nnot json\n{\"run\":\"b\"}\n")
  halfdr(report bad.jsonl --out bad)
  expect_error("bad.jsonl:2: not valid JSON" "bad.jsonl:3: not a halfdr sweep result: missing \"scene\"")
  halfdr(report made_up.jsonl made_up.jsonl --out twice)
  expect_error("made_up.jsonl: given twice")
else()
  message(FATAL_ERROR "unknown SCENARIO \"${SCENARIO}\"")
endif()
