#!/usr/bin/env bash
# --driver oni on two real Kinect v1 recordings that no part of halfdr wrote
# (../shared/data/real-oni, README.md there), read back from what record and run write.
#
#   real_oni.sh SCENARIO HALFDR SOURCE_DIR DATA_DIR WORK_DIR [PYTHON3]
#
# Exits 77 (skipped) when the recordings are absent. PYTHON3 decodes the depth PNGs
# independently of halfdr (tests/tools/png_depth_range.py); without it the depth range is
# taken from halfdr's report alone, which a line says.
set -uo pipefail

scenario=$1
halfdr=$2
src=$3
data=$4/real-oni
work=$5
python=${6:-}
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1

for f in kinect_3dj.oni kinect_tabletop.oni; do
  [ -f "$data/$f" ] || { echo "$data/$f is absent: the real recordings are not tested here"; exit 77; }
done
rig=$src/scenes/rigs/paper_rig.yaml
orbit=$src/robots/hp3j/debris_removal_orbit.yaml
unset HALFDR_SIM_SCENE HALFDR_SIM_FRAMES HALFDR_SIM_SENSORS HALFDR_SIM_UNPLUG HALFDR_SIM_CLOCK_OFFSET_MS DISPLAY

fail() {
  echo "FAIL: $*"
  exit 1
}

# has FILE TEXT: FILE holds the line TEXT, whole.
has() { grep -qxF -- "$2" "$1" || { cat "$1"; fail "$1 lacks the line: $2"; }; }

# expect_error "substring" command...: the command fails with one message holding substring.
expect_error() {
  local want=$1
  shift
  "$@" >out.txt 2>err.txt && fail "$* succeeded; expected an error with: $want"
  [ "$(wc -l <err.txt)" -eq 1 ] || { cat err.txt; fail "$* printed more than one line"; }
  grep -qF -- "$want" err.txt || { cat err.txt; fail "$* did not say: $want"; }
  echo "ok: $want"
}

# depth_range DIR ROLE: the non-zero depth range of ROLE's depth images in dataset DIR.
depth_range() {
  if [ -n "$python" ]; then
    "$python" "$src/tests/tools/png_depth_range.py" "$1"/frames/*/"$2"_depth.png || fail "decoding $1's $2 depth"
  fi
}

# check_recording NAME FRAMES TIMESTAMPS DEPTH COLOR RANGE: record and run --driver oni
# on NAME as all three sensors; FRAMES frames with the centre depth TIMESTAMPS (us, by
# commas) in frames.csv, the report's DEPTH and COLOR lines, and the depth RANGE "MIN MAX".
check_recording() {
  local name=$1 frames=$2 timestamps=$3 depth=$4 color=$5 range=$6
  local file=$data/$name.oni
  "$halfdr" record --driver oni --files "$file,$file,$file" --rig "$rig" --out "rec_$name" \
    >out.txt 2>err.txt || { cat err.txt; fail "record $name"; }
  has out.txt "$frames complete frames in rec_$name"
  has err.txt "center color ($file, $color"
  has err.txt "$frames triplets within 17 ms"
  local want="frame,timestamp_us" n=1
  for t in ${timestamps//,/ }; do want+=$'\n'"$n,$t"; n=$((n + 1)); done
  [ "$(cat "rec_$name/frames.csv")" = "$want" ] || { cat "rec_$name/frames.csv"; fail "rec_$name/frames.csv: expected $want"; }
  [ "$(ls "rec_$name"/frames/*/center_color.png | wc -l)" -eq "$frames" ] || fail "rec_$name: not $frames color images"
  has err.txt "center depth ($file, $depth; decoded, non-zero depth ${range/ / to } mm"
  if [ -n "$python" ]; then
    [ "$(depth_range "rec_$name" center)" = "$range" ] || fail "rec_$name: center depth $(depth_range "rec_$name" center); expected $range"
    echo "ok: $name: depth $range mm in the PNGs, decoded again here"
  else
    echo "note: no python3: $name's depth range is halfdr's own report"
  fi
  "$halfdr" run --driver oni --files "$file,$file,$file" --rig "$rig" --joints "$orbit" --out "run_$name" \
    >out.txt 2>err.txt || { cat err.txt; fail "run $name"; }
  has err.txt "center depth ($file, $depth; decoded, non-zero depth ${range/ / to } mm"
  [ "$(ls "run_$name"/*_half_dr.png | wc -l)" -eq "$frames" ] || fail "run_$name: not $frames half-DR images"
  [ -f "run_$name/$(printf %06d "$frames")_half_dr.png" ] || fail "run_$name: frames not named by the recording's numbers"
  echo "ok: $name: $frames frames, timestamps $timestamps"
}

case "$scenario" in
  recordings)
    # The figures are the recordings' own: ONI 1.0.1.0 with 12 steady frames a stream, and
    # ONI 1.0.0.6 (32-bit positions) whose 4 frames a stream skip 3 after the first.
    v10="ONI 1.0.1.0): 12 frames"
    check_recording kinect_3dj 12 11680,45049,78419,111788,145157,178526,211896,245265,278634,312003,345373,378742 \
      "$v10, 11.68 to 378.742 ms, none missing in the recording" \
      "$v10, 0 to 366.719 ms, none missing in the recording" "626 4581"
    v6="ONI 1.0.0.6): 4 frames"
    check_recording kinect_tabletop 4 5276,138753,172123,205492 \
      "$v6, 5.276 to 205.492 ms, 3 of 7 missing in the recording (3 after frame 1: 133.477 ms to frame 2 at 30 Hz)" \
      "$v6, 0 to 200.029 ms, 3 of 7 missing in the recording (3 after frame 1: 133.353 ms to frame 2 at 30 Hz)" \
      "488 2153"
    # A copy cut short is refused before OpenNI2 opens it, with the offset.
    head -c 2020000 "$data/kinect_3dj.oni" >cut.oni
    expect_error "cut.oni: offset 2018817: the file ends 1183 bytes into this record of 104969 bytes" \
      "$halfdr" record --driver oni --files cut.oni,cut.oni,cut.oni --rig "$rig" --out cut
    ;;

  one_sided)
    # A real recording as the center of a one-sided rig (center and right), the right
    # sensor a recording of simulated sensors at the same clock (frames 0:12 from 0 s).
    sed '/^  left:/,/^  center:/{/^  center:/!d}' "$rig" >center_right.yaml
    HALFDR_SIM_SCENE=$src/scenes/paper_debris.yaml HALFDR_SIM_FRAMES=0:12 HALFDR_SIM_FPS=10 "$halfdr" record \
      --driver openni2 --uris halfdr-sim://center,halfdr-sim://right --rig center_right.yaml --joints "$orbit" \
      --out sim --oni >out.txt 2>err.txt || { cat err.txt; fail "record of the simulated center and right sensors"; }
    [ -f sim/right.oni ] && [ ! -e sim/left.oni ] || fail "record --oni wrote $(ls sim/*.oni)"
    real=$data/kinect_3dj.oni
    "$halfdr" run --driver oni --files "$real,sim/right.oni" --rig center_right.yaml --joints "$orbit" --out mixed \
      >out.txt 2>err.txt || { cat err.txt; fail "run with the real center and the simulated right"; }
    # Under load the live sensors' first frames may be dropped: as many as were recorded.
    n=$(ls sim/frames | wc -l)
    [ "$n" -ge 8 ] || fail "the simulated recording kept only $n frames"
    has err.txt "$n triplets within 17 ms"
    grep -q "^right depth (sim/right.oni, ONI 1.0.1.0): $n frames, .*, none missing in the recording; decoded, non-zero depth" \
      err.txt || { cat err.txt; fail "no report of the simulated right recording"; }
    grep -q "left camera missing: its half of the arm area was searched in the other camera" err.txt \
      || { cat err.txt; fail "no note of the one-sided rig"; }
    [ "$(ls mixed/*_half_dr.png | wc -l)" -eq "$n" ] || fail "the mixed run wrote $(ls mixed/*_half_dr.png | wc -l) images"
    echo "ok: the real center with a simulated right sensor, one-sided"
    # The real tabletop recording as both sensors of the one-sided rig, into a dataset.
    tab=$data/kinect_tabletop.oni
    "$halfdr" record --driver oni --files "$tab,$tab" --rig center_right.yaml --joints "$orbit" --out tab >out.txt 2>err.txt \
      || { cat err.txt; fail "record of the tabletop recording one-sided"; }
    has out.txt "4 complete frames in tab"
    [ -f tab/frames/000004/right_depth.png ] && [ ! -e tab/frames/000004/left_depth.png ] || fail "tab: $(ls tab/frames/000004)"
    "$halfdr" run --input tab --out tab_run >/dev/null 2>err.txt || { cat err.txt; fail "run --input on the one-sided recording"; }
    echo "ok: the tabletop recording one-sided, recorded and run"
    expect_error "--files: 3 given; the rig (center_right.yaml) has 2 cameras (center, right): give --files CENTER.oni,RIGHT.oni" \
      "$halfdr" run --driver oni --files "$tab,$tab,$tab" --rig center_right.yaml --joints "$orbit" --out o
    expect_error "--files: 2 given; the rig ($rig) has 3 cameras (left, center, right)" \
      "$halfdr" run --driver oni --files "$tab,$tab" --rig "$rig" --joints "$orbit" --out o
    sed '/^  right:/,$d' center_right.yaml >center_only.yaml
    expect_error "the rig has neither a left nor a right camera; expected the center and at least one side" \
      "$halfdr" run --driver oni --files "$tab,$tab" --rig center_only.yaml --joints "$orbit" --out o
    ;;

  *)
    fail "unknown scenario $scenario"
    ;;
esac
