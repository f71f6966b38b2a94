# Accuracy gates as a user's CI runs them: eval --gate with a passing and a failing gate
# file, a regression caught against a baseline, halfdr gate on a finished run, the JUnit XML
# and Markdown reports, and the gate files' errors before any run.
#   EXE, SCENE (the paper scene), WORK, PYTHON (python3, or empty: the XML is checked as text)
include(${CMAKE_CURRENT_LIST_DIR}/cli_support.cmake)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(ENV{HALFDR_EMBREE_CONFIG} "isa=avx2")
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
if(PYTHON)
  execute_process(COMMAND "${PYTHON}" -c "
import sys, xml.etree.ElementTree as ET
for path, failures in (('pass.xml', 0), ('fail.xml', 1)):
    root = ET.parse(path).getroot()
    assert root.tag == 'testsuites', root.tag
    suite = root.find('testsuite')
    cases = suite.findall('testcase')
    assert int(suite.get('tests')) == len(cases) > 0, path
    assert int(suite.get('failures')) == failures == sum(c.find('failure') is not None for c in cases), path
    assert all(c.get('name') and c.get('classname') for c in cases), path
print('JUnit XML parsed')" WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE parsed OUTPUT_VARIABLE said ERROR_VARIABLE perr)
  if(NOT parsed EQUAL 0)
    message(FATAL_ERROR "the JUnit XML does not parse as expected:\n${said}${perr}")
  endif()
  message("${said}")
endif()

# Bad input, each before any run.
file(WRITE "${WORK}/typo.yaml" "gates:\n  - {figure: recal, min: 0.9}\n")
halfdr(${run} --json x.json --gate typo.yaml)
expect_error("typo.yaml:2: gate 1: figure \"recal\": expected precision, recall")
file(WRITE "${WORK}/mode.yaml" "gates:\n  - {figure: recall, mode: paper, min: 0.9}\n")
halfdr(${run} --mode zero-crossing --json x.json --gate mode.yaml)
expect_error("mode.yaml:2: the gate is on mode paper, which this run does not evaluate")
file(WRITE "${WORK}/changed.yaml" "gates:\n  - {figure: changed.psnr_db, beats: past_only}\n")
halfdr(gate --eval base.json --gate changed.yaml)
expect_error("changed.psnr_db.pipeline can never be evaluated: scene \"paper_debris\" does not change")
halfdr(eval --scene "${SCENE}" --frames 130:131 --no-baselines --json x.json --gate drop.yaml --baseline base.json)
expect_error("--baseline: 6 frames; this run evaluates 1")
halfdr(${run} --json x.json --gate drop.yaml)
expect_error("max_drop compares with a baseline run; give --baseline EVAL.json")
halfdr(${run} --json x.json --baseline base.json)
expect_error("--baseline requires --gate")
