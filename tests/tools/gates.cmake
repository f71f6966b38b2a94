# Accuracy gates as a user's CI runs them: eval --gate with a passing and a failing gate
# file, a regression caught against a baseline, halfdr gate on a finished run, sweep --gate
# over a grid (against a baseline sweep too), the JUnit XML and Markdown reports, and the
# gate files' errors before any run.
#   EXE, SCENE (the paper scene), WORK, PYTHON (python3, or empty: the XML is checked as text)
include(${CMAKE_CURRENT_LIST_DIR}/cli_support.cmake)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
file(WRITE "${WORK}/pass.yaml" "gates:\n  - {figure: precision, mode: zero-crossing, min: 0.99}\n  - {figure: psnr_db, beats: inpaint, by: 10}\n  - {figure: psnr_db.past_only, min: 30}\n")
file(WRITE "${WORK}/fail.yaml" "gates:\n  - {figure: recall, mode: zero-crossing, min: 0.9999}\n")
file(WRITE "${WORK}/drop.yaml" "gates:\n  - {figure: recall, mode: paper, max_drop: 0.005}\n  - {figure: recall, mode: paper, min: 0.5}\n")

set(run eval --scene "${SCENE}" --frames 130:136 --no-baselines)
halfdr(${run} --json base.json)
expect_success()
halfdr(${run} --json pass.json --gate pass.yaml --junit pass.xml --summary pass.md)
expect_error()  # beats inpaint: the baseline was not computed (--no-baselines)
expect_in(stdout "${out}" "undefined: inpaint " "FAILED")
halfdr(eval --scene "${SCENE}" --frames 130:136 --json pass.json --gate pass.yaml --junit pass.xml --summary pass.md)
expect_success("gates: all 5 hold (pass.yaml)" "zero-crossing precision = ")
halfdr(${run} --json fail.json --gate fail.yaml --junit fail.xml)
if(NOT code EQUAL 3)
  message(FATAL_ERROR "a failing gate should exit 3, got ${code}")
endif()
expect_in(stderr "${err}" "halfdr: 1 of 1 gates failed (fail.yaml)")
expect_in(stdout "${out}" "zero-crossing recall = " "(gate >= 0.9999, margin -" "FAILED")

# A regression: the paper mode with a far stricter e than its default loses recall, still
# above its fixed threshold of 0.5, but more than 0.005 below the baseline's.
halfdr(${run} --json strict.json --max-e-px 0.3 --gate drop.yaml --baseline base.json --summary drop.md)
if(NOT code EQUAL 3)
  message(FATAL_ERROR "the regression should fail its gate (exit 3), got ${code}")
endif()
expect_in(stdout "${out}" "(gate >= 0.5, margin " "passed" "drops at most 0.005 from the baseline, baseline " "FAILED")
# The same on the finished run with halfdr gate.
halfdr(gate --eval strict.json --gate drop.yaml --baseline base.json)
if(NOT code EQUAL 3)
  message(FATAL_ERROR "halfdr gate on the regression should exit 3, got ${code}")
endif()
halfdr(gate --eval base.json --gate drop.yaml --baseline base.json)
expect_success("gates: all 2 hold")

# The reports.
file(READ "${WORK}/pass.md" md)
expect_in(pass.md "${md}" "every gate holds" "| gate | value | result | detail |" "| zero-crossing precision >= 0.99 |")
file(READ "${WORK}/fail.xml" xml)
expect_in(fail.xml "${xml}" "<testsuite name=" "tests=\"1\" failures=\"1\"" "<failure message=")

# Bad input, each before any run.
file(WRITE "${WORK}/typo.yaml" "gates:\n  - {figure: recal, min: 0.9}\n")
halfdr(${run} --json x.json --gate typo.yaml)
expect_error("typo.yaml:2: gate 1: figure \"recal\": expected precision, recall")
file(WRITE "${WORK}/mode.yaml" "gates:\n  - {figure: recall, mode: paper, min: 0.9}\n")
halfdr(${run} --mode zero-crossing --json x.json --gate mode.yaml)
expect_error("mode.yaml:2: the gate is on mode paper, which this run does not evaluate")
file(WRITE "${WORK}/changed.yaml" "gates:\n  - {figure: changed.psnr_db, beats: past_only}\n")
halfdr(gate --eval base.json --gate changed.yaml)
expect_error("changed.psnr_db.pipeline can never be evaluated in this run: scene \"paper_debris\" does not change")
halfdr(${run} --json x.json --gate changed.yaml)  # before the run: the scene file says it is static
expect_error("changed.psnr_db.pipeline can never be evaluated in this run: scene \"paper_debris\" does not change")
if(EXISTS "${WORK}/x.json")
  message(FATAL_ERROR "eval ran although its gate could never be evaluated")
endif()
file(WRITE "${WORK}/other.yaml" "gates:\n  - {figure: recall, min: 0.9, scene: block_falls}\n")
halfdr(${run} --json x.json --gate other.yaml)
expect_error("other.yaml: no gate is about this run's scene and sensor: \"paper_debris\" (perfect)")
halfdr(eval --scene "${SCENE}" --frames 130:131 --no-baselines --json x.json --gate drop.yaml --baseline base.json)
expect_error("--baseline: 6 frames; this run evaluates 1")
halfdr(${run} --json x.json --gate drop.yaml)
expect_error("max_drop compares with a baseline run; give --baseline EVAL.json")
halfdr(${run} --json x.json --baseline base.json)
expect_error("--baseline requires --gate")

# A sweep with gates: every run of the grid is checked once the sweep is done, also the runs
# it finds already done; a suite per run in the JUnit XML, a row per gate and run in the table.
file(WRITE "${WORK}/grid.yaml" "sweep:\n  scenes: [${SCENE}]\n  sensors: [perfect]\n  modes: [zero-crossing, paper]\n  frames: \"130:133\"\n")
file(WRITE "${WORK}/sweep_pass.yaml" "gates:\n  - {figure: precision, mode: zero-crossing, min: 0.99}\n  - {figure: recall, min: 0.9, sensor: perfect}\n  - {figure: psnr_db, beats: inpaint, scene: paper_debris}\n")
halfdr(sweep --grid grid.yaml --out a.jsonl --gate sweep_pass.yaml --junit sweep.xml --summary sweep.md)
expect_success("gates: all 5 hold (sweep_pass.yaml)" "gate: ${SCENE}|perfect|1|paper|21: paper recall = ")
file(READ "${WORK}/sweep.md" md)
expect_in(sweep.md "${md}" "| run | gate | value | result | detail |" "| ${SCENE}\\|perfect\\|1\\|zero-crossing\\|21 | zero-crossing precision >= 0.99 |")
halfdr(sweep --grid grid.yaml --out a.jsonl --gate fail.yaml --junit sweep_fail.xml)
if(NOT code EQUAL 3)
  message(FATAL_ERROR "sweep: a failing gate on runs already done should exit 3, got ${code}:\n${out}${err}")
endif()
expect_in(stdout "${out}" "2 already in a.jsonl (skipped), 0 to do" "zero-crossing recall = " "FAILED")
# A regression against the baseline sweep, run by run: the paper mode with a far stricter e.
file(WRITE "${WORK}/strict.yaml" "params:\n  max_e_px: 0.3\n")
file(WRITE "${WORK}/grid_strict.yaml" "sweep:\n  scenes: [${SCENE}]\n  sensors: [perfect]\n  modes: [zero-crossing, paper]\n  frames: \"130:133\"\n  parameters: strict.yaml\n")
halfdr(sweep --grid grid_strict.yaml --out b.jsonl --gate drop.yaml --baseline a.jsonl)
if(NOT code EQUAL 3)
  message(FATAL_ERROR "sweep: the regression should fail its gate (exit 3), got ${code}:\n${out}${err}")
endif()
expect_in(stdout "${out}" "gate: ${SCENE}|perfect|1|paper|21: paper recall = " "drops at most 0.005 from the baseline, baseline " "FAILED")
halfdr(sweep --grid grid.yaml --out a.jsonl --gate drop.yaml --baseline a.jsonl)
expect_success("gates: all 2 hold (drop.yaml)")
# Before any run: a scene or sensor the grid does not have, a baseline of other frames.
file(WRITE "${WORK}/nowhere.yaml" "gates:\n  - {figure: recall, min: 0.9, scene: nowhere}\n  - {figure: recall, min: 0.9, sensor: kinect}\n")
halfdr(sweep --grid grid.yaml --out c.jsonl --gate nowhere.yaml)
expect_error("nowhere.yaml:2: the gate is on scene \"nowhere\", which is not in the grid (scenes: paper_debris)"
             "nowhere.yaml:3: the gate is on sensor \"kinect\", which is not in the grid (sensors: perfect)")
file(WRITE "${WORK}/grid_short.yaml" "sweep:\n  scenes: [${SCENE}]\n  sensors: [perfect]\n  modes: [paper]\n  frames: \"130:132\"\n")
halfdr(sweep --grid grid_short.yaml --out c.jsonl --gate drop.yaml --baseline a.jsonl)
expect_error("a.jsonl:2: the baseline's run \"${SCENE}|perfect|1|paper|21\" was made with frames 130:133, every 1; this sweep evaluates frames 130:132, every 1")
if(EXISTS "${WORK}/c.jsonl")
  message(FATAL_ERROR "the sweep ran although its gates did not fit it")
endif()
# The JUnit files as a JUnit reader takes them.
if(PYTHON)
  execute_process(COMMAND "${PYTHON}" -c "
import xml.etree.ElementTree as ET
for path, failures in (('pass.xml', 0), ('fail.xml', 1)):
    root = ET.parse(path).getroot()
    assert root.tag == 'testsuites', root.tag
    suite = root.find('testsuite')
    cases = suite.findall('testcase')
    assert int(suite.get('tests')) == len(cases) > 0, path
    assert int(suite.get('failures')) == failures == sum(c.find('failure') is not None for c in cases), path
    assert all(c.get('name') and c.get('classname') for c in cases), path
suites = ET.parse('sweep_fail.xml').getroot().findall('testsuite')
assert [s.get('name').split('|')[3] for s in suites] == ['zero-crossing', 'paper'], [s.get('name') for s in suites]
assert [int(s.get('failures')) for s in suites] == [1, 0]
assert len(suites[0].findall('testcase')) == 1 and suites[0].find('testcase').find('failure') is not None
print('JUnit XML parsed; the sweep has a suite per run')" WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE parsed OUTPUT_VARIABLE said ERROR_VARIABLE perr)
  if(NOT parsed EQUAL 0)
    message(FATAL_ERROR "the JUnit XML does not parse as expected:\n${said}${perr}")
  endif()
  message("${said}")
endif()
