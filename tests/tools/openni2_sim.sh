#!/usr/bin/env bash
# The live OpenNI2 code path end to end, on halfdr's simulated sensors (an OpenNI2 driver
# that serves the simulator's frames as three devices; sim/openni2_driver).
#
#   openni2_sim.sh SCENARIO HALFDR SOURCE_DIR WORK_DIR
#
# Each scenario exits 0 when what it checks holds and prints what went wrong otherwise.
set -uo pipefail

scenario=$1
halfdr=$2
src=$3
work=$4
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1

scene=$src/scenes/paper_debris.yaml
rig=$src/scenes/rigs/paper_rig.yaml
orbit=$src/robots/hp3j/debris_removal_orbit.yaml
uris=halfdr-sim://left,halfdr-sim://center,halfdr-sim://right
# A gentle pace, so that a loaded machine (or a sanitizer build) keeps up.
export HALFDR_SIM_SCENE=$scene HALFDR_SIM_FPS=10
unset HALFDR_SIM_FRAMES HALFDR_SIM_SENSORS HALFDR_SIM_UNPLUG HALFDR_SIM_CLOCK_OFFSET_MS HALFDR_SIM_DATASET DISPLAY

fail() {
  echo "FAIL: $*"
  exit 1
}

# expect_error "substring" command...: the command fails with one message holding substring.
expect_error() {
  local want=$1
  shift
  "$@" >out.txt 2>err.txt
  local rc=$?
  [ $rc -ne 0 ] || fail "$* succeeded; expected an error with: $want"
  grep -qF -- "$want" err.txt || { cat err.txt; fail "$* did not say: $want"; }
  echo "ok: $want"
}

# The first frame a dataset holds (under load the sensors' first frames may be dropped).
first_color() { echo "$1/frames/$(ls "$1/frames" | head -1)/center_color.png"; }

past() {
  HALFDR_SIM_SCENE= "$halfdr" render --scene "$scene" --frames 0:1 --out past >/dev/null || fail "render of the past image"
}

# same_pngs A B: every PNG in A is in B with the same bytes; prints how many.
same_pngs() {
  local n=0
  for f in "$1"/*.png; do
    cmp -s "$f" "$2/$(basename "$f")" || fail "$f differs from $2/$(basename "$f")"
    n=$((n + 1))
  done
  echo "$n"
}

case "$scenario" in
  live_matches_inprocess)
    # The live path (OpenNI2, triplet assembly, timed joint file) gives the same half-DR
    # images as the simulator in-process, frame for frame.
    past
    HALFDR_SIM_SCENE= "$halfdr" run --scene "$scene" --frames 100:112 --past past/past_center_color.png --out inproc \
      >/dev/null || fail "in-process run"
    HALFDR_SIM_FRAMES=100:112 HALFDR_SIM_FPS=5 "$halfdr" run --driver openni2 --uris $uris --rig "$rig" \
      --joints "$orbit" --past past/past_center_color.png --out live >out.txt 2>err.txt || { cat err.txt; fail "live run"; }
    n=$(same_pngs live inproc) || { echo "$n"; exit 1; }
    [ "$n" -ge 30 ] || fail "only $n images from the live run (expected about 36)"
    grep -q "triplets within 17 ms" err.txt || fail "no frame report at the end"
    echo "ok: $n images identical"
    ;;

  record_playback)
    # record writes the dataset and one .oni per sensor; playing the .oni files back gives
    # the same frames, bit for bit, with the sensors' timestamps and frame numbers.
    HALFDR_SIM_FRAMES=100:110 "$halfdr" record --driver openni2 --uris $uris --rig "$rig" --joints "$orbit" \
      --out rec --oni >out.txt 2>err.txt || { cat err.txt; fail "record"; }
    for r in left center right; do [ -s rec/$r.oni ] && [ -s rec/$r.oni.clock.yaml ] || fail "no rec/$r.oni"; done
    [ "$(ls rec/frames | wc -l)" -ge 8 ] || fail "record kept only $(ls rec/frames | wc -l) frames"
    "$halfdr" record --driver oni --files rec/left.oni,rec/center.oni,rec/right.oni --rig rec/rig.yaml \
      --joints "$orbit" --out back >out.txt 2>err.txt || { cat err.txt; fail "playback"; }
    cmp rec/frames.csv back/frames.csv || fail "frames.csv differs after playback"
    diff -r rec/frames back/frames >/dev/null || fail "frames differ after playback"
    echo "ok: $(ls rec/frames | wc -l) frames back bit for bit"
    # And the pipeline runs on the recordings as on the dataset.
    "$halfdr" run --driver oni --files rec/left.oni,rec/center.oni,rec/right.oni --rig rec/rig.yaml \
      --joints "$orbit" --out run_oni >/dev/null 2>&1 || fail "run --driver oni"
    "$halfdr" run --input rec --past "$(first_color rec)" --out run_dataset >/dev/null 2>&1 \
      || fail "run --input on the recording"
    [ "$(ls run_oni/*_half_dr.png | wc -l)" -eq "$(ls rec/frames | wc -l)" ] || fail "run --driver oni skipped frames"
    echo "ok: run --driver oni"
    ;;

  one_sided)
    # A one-sided rig (center and left): two devices, recorded with --oni and played back
    # bit for bit; the camera the rig lacks is never opened, nor written.
    sed '/^  right:/,$d' "$rig" >center_left.yaml
    HALFDR_SIM_FRAMES=100:108 "$halfdr" record --driver openni2 --uris halfdr-sim://left,halfdr-sim://center \
      --rig center_left.yaml --joints "$orbit" --out rec --oni >out.txt 2>err.txt || { cat err.txt; fail "record"; }
    grep -q "^wrote left.oni, center.oni in rec" out.txt || { cat out.txt; fail "record --oni did not say what it wrote"; }
    [ ! -e rec/right.oni ] && [ -z "$(ls rec/frames/*/right_* 2>/dev/null)" ] || fail "the absent right camera was written"
    "$halfdr" record --driver oni --files rec/left.oni,rec/center.oni --rig rec/rig.yaml --joints "$orbit" --out back \
      >out.txt 2>err.txt || { cat err.txt; fail "playback"; }
    cmp rec/frames.csv back/frames.csv || fail "frames.csv differs after playback"
    diff -r rec/frames back/frames >/dev/null || fail "frames differ after playback"
    "$halfdr" run --driver oni --files rec/left.oni,rec/center.oni --rig rec/rig.yaml --joints "$orbit" --out run \
      >/dev/null 2>err.txt || { cat err.txt; fail "run --driver oni one-sided"; }
    [ "$(ls run/*_half_dr.png | wc -l)" -eq "$(ls rec/frames | wc -l)" ] || fail "run --driver oni skipped frames"
    echo "ok: $(ls rec/frames | wc -l) frames of a one-sided rig recorded, played back bit for bit and run"
    expect_error "--uris: 3 given; the rig (center_left.yaml) has 2 cameras (left, center): give --uris LEFT,CENTER" \
      "$halfdr" run --driver openni2 --uris $uris --rig center_left.yaml --joints "$orbit" --out o
    # Its one side sensor lost: the center goes on alone.
    HALFDR_SIM_FRAMES=100:110 HALFDR_SIM_UNPLUG=left@104 "$halfdr" run --driver openni2 \
      --uris halfdr-sim://left,halfdr-sim://center --rig center_left.yaml --joints "$orbit" --out alone \
      >out.txt 2>err.txt || { cat err.txt; fail "run with the one side sensor unplugged"; }
    grep -q "the left sensor (halfdr-sim://left) disconnected; going on with the center sensor alone" err.txt \
      || { cat err.txt; fail "no message about the center going on alone"; }
    last=$(ls alone/*_half_dr.png | tail -1 | xargs basename | cut -c1-6)
    [ "$((10#$last))" -ge 107 ] || fail "the run did not go on with the center alone (last frame $last)"
    echo "ok: the center goes on alone"
    ;;

  faults)
    expect_error "no devices found" env HALFDR_SIM_SCENE= "$halfdr" run --driver openni2 --rig "$rig" \
      --joints "$orbit" --out o
    expect_error 'right sensor: no device at URI "halfdr-sim://right"' env HALFDR_SIM_SENSORS=left,center \
      "$halfdr" run --driver openni2 --uris $uris --rig "$rig" --joints "$orbit" --out o
    expect_error 'no device at URI "halfdr-sim://middle"' "$halfdr" run --driver openni2 \
      --uris halfdr-sim://left,halfdr-sim://middle,halfdr-sim://right --rig "$rig" --joints "$orbit" --out o
    expect_error "cannot tell which device is the left sensor" "$halfdr" run --driver openni2 --rig "$rig" \
      --joints "$orbit" --out o
    expect_error "no triplet within the maximum skew of 10 ms" env HALFDR_SIM_FRAMES=0:60 \
      HALFDR_SIM_CLOCK_OFFSET_MS=right=50 HALFDR_SIM_FPS=60 "$halfdr" run --driver openni2 --uris $uris \
      --rig "$rig" --joints "$orbit" --max-skew-ms 10 --out o
    sed 's/width: 640/width: 320/; s/height: 480/height: 240/; s/cx: 319.5/cx: 159.5/; s/cy: 239.5/cy: 119.5/' \
      "$rig" >small_rig.yaml
    expect_error "offers no depth mode 320x240 depth 1 mm at 30 Hz (the rig camera's size); it offers 640x480 depth 1 mm at 30 Hz" \
      "$halfdr" run --driver openni2 --uris $uris --rig small_rig.yaml --joints "$orbit" --out o
    sed 's/^  left:/  left:\n    serial: halfdr-sim-left/; s/^  center:/  center:\n    serial: halfdr-sim-center/; s/^  right:/  right:\n    serial: nosuch/' \
      "$rig" >serial_rig.yaml
    expect_error 'right sensor: no device with serial "nosuch"' "$halfdr" run --driver openni2 --rig serial_rig.yaml \
      --joints "$orbit" --out o
    expect_error "give the arm's joint states with --joints" "$halfdr" run --driver openni2 --uris $uris --rig "$rig" --out o
    expect_error "no such recording" "$halfdr" run --driver oni --files a.oni,b.oni,c.oni --rig "$rig" \
      --joints "$orbit" --out o
    echo "not an oni" >bad.oni
    expect_error 'bad.oni: offset 0: found "not "; expected the magic "NI10" of an ONI recording' "$halfdr" run \
      --driver oni --files bad.oni,bad.oni,bad.oni --rig "$rig" --joints "$orbit" --out o
    # Serial numbers found by enumeration.
    sed -i 's/serial: nosuch/serial: halfdr-sim-right/' serial_rig.yaml
    HALFDR_SIM_FRAMES=100:103 "$halfdr" run --driver openni2 --rig serial_rig.yaml --joints "$orbit" --out by_serial \
      >/dev/null 2>err.txt || { cat err.txt; fail "run with sensors found by serial"; }
    echo "ok: sensors found by serial number"
    ;;

  unplug)
    # A side sensor that disconnects leaves the run going on the other two (one-side mode).
    HALFDR_SIM_FRAMES=100:112 HALFDR_SIM_UNPLUG=right@105 "$halfdr" run --driver openni2 --uris $uris --rig "$rig" \
      --joints "$orbit" --out run >out.txt 2>err.txt || { cat err.txt; fail "run with the right sensor unplugged"; }
    grep -q "the right sensor (halfdr-sim://right) disconnected; going on with the center and left sensors" err.txt \
      || { cat err.txt; fail "no message about the unplugged sensor"; }
    last=$(ls run/*_half_dr.png | tail -1 | xargs basename | cut -c1-6)
    [ "$((10#$last))" -ge 107 ] || fail "the run did not go on after the right sensor went (last frame $last)"
    echo "ok: run goes on in one-side mode"
    # A recording stops with an error and keeps every frame it wrote.
    HALFDR_SIM_FRAMES=100:112 HALFDR_SIM_UNPLUG=right@105 "$halfdr" record --driver openni2 --uris $uris \
      --rig "$rig" --joints "$orbit" --out rec >out.txt 2>err.txt && fail "record went on without the right sensor"
    grep -q "the right sensor has gone; the recording stopped with" err.txt || { cat err.txt; fail "no message"; }
    n=$(($(wc -l <rec/frames.csv) - 1))
    [ "$n" -ge 3 ] && [ "$n" -eq "$(ls rec/frames | wc -l)" ] || fail "rec holds $n lines and $(ls rec/frames | wc -l) frames"
    "$halfdr" run --input rec --past "$(first_color rec)" --out check >/dev/null 2>&1 \
      || fail "the interrupted recording is not readable"
    echo "ok: record keeps its $n frames"
    ;;

  interrupt)
    # Ctrl-C (SIGINT) or SIGTERM ends a recording within a second, after the frame being
    # written, at any moment: before the first frame, early, and with a queue built up (the
    # sensors at 30 Hz run ahead of the PNG writing). Every frame written is whole.
    set -m  # background jobs keep SIGINT (without job control bash starts them ignoring it)
    limit_s=${HALFDR_TEST_STOP_LIMIT_S:-1}
    for case in INT:0 TERM:1 INT:4 INT:25 TERM:40; do
      sig=${case%%:*}
      lines=${case##*:}
      rm -rf rec
      HALFDR_SIM_FRAMES=0:271 HALFDR_SIM_FPS=30 "$halfdr" record --driver openni2 --uris $uris --rig "$rig" \
        --joints "$orbit" --out rec >out.txt 2>err.txt &
      pid=$!
      for _ in $(seq 600); do
        # 0: once the dataset is begun (the handler is in place), before the sensors' frames.
        if [ "$lines" -eq 0 ] && [ -f rec/dataset.yaml ]; then break; fi
        [ "$lines" -gt 0 ] && [ -f rec/frames.csv ] && [ "$(wc -l <rec/frames.csv)" -gt "$lines" ] && break
        sleep 0.05
      done
      start=$(date +%s%N)
      kill -$sig $pid
      wait $pid
      rc=$?
      took_ms=$((($(date +%s%N) - start) / 1000000))
      [ $rc -eq 0 ] || { cat err.txt; fail "record after SIG$sig (at $lines frames) exited with $rc"; }
      [ "$took_ms" -le $((limit_s * 1000)) ] || { cat err.txt; fail "record took $took_ms ms to stop after SIG$sig (limit ${limit_s} s)"; }
      grep -q "^stopped: " out.txt || fail "record did not say it stopped"
      [ -z "$(ls -A rec/frames | grep partial)" ] || fail "an incomplete frame was left: $(ls -A rec/frames)"
      n=$(($(wc -l <rec/frames.csv) - 1))
      [ "$n" -eq "$(ls rec/frames | wc -l)" ] || fail "rec holds $n lines and $(ls rec/frames | wc -l) frames"
      if [ "$n" -gt 0 ]; then
        "$halfdr" run --input rec --past "$(first_color rec)" --out check >/dev/null 2>err_run.txt \
          || { cat err_run.txt; fail "the recording stopped by SIG$sig is not readable"; }
        [ "$(ls check/*_half_dr.png | wc -l)" -eq "$n" ] || fail "run read $(ls check/*_half_dr.png | wc -l) of $n frames"
        rm -rf check
      fi
      echo "ok: SIG$sig at $lines frames: stopped in $took_ms ms with $n complete frames"
    done
    ;;

  stdin_joints)
    # Joint states as lines on standard input, with --view falling back to headless: the
    # orbit's samples piped straight from halfdr orbit --csv - (a header line of names,
    # commas), then as plain "t_s q1 ... q6" lines.
    # Both give the images of the in-process run.
    past
    HALFDR_SIM_SCENE= "$halfdr" run --scene "$scene" --frames 100:106 --past past/past_center_color.png --out inproc \
      >/dev/null || fail "in-process run"
    HALFDR_SIM_SCENE= "$halfdr" orbit "$orbit" --csv - 2>/dev/null | HALFDR_SIM_FRAMES=100:106 HALFDR_SIM_FPS=5 "$halfdr" run \
      --driver openni2 --uris $uris --rig "$rig" --joints - --past past/past_center_color.png --view --out run \
      >out.txt 2>err.txt || { cat err.txt; fail "halfdr orbit --csv - | halfdr run --joints -"; }
    grep -q "no display" err.txt || fail "--view did not say it has no display"
    [ "$(ls run/*_half_dr.png | wc -l)" -ge 4 ] || fail "too few frames with --joints - from orbit --csv -"
    n=$(same_pngs run inproc) || { echo "$n"; exit 1; }
    HALFDR_SIM_SCENE= "$halfdr" orbit "$orbit" --csv orbit.csv >/dev/null || fail "orbit --csv"
    tail -n +2 orbit.csv | cut -d, -f2- | tr ',' ' ' >states.txt
    HALFDR_SIM_FRAMES=100:106 HALFDR_SIM_FPS=5 "$halfdr" run --driver openni2 --uris $uris --rig "$rig" --joints - \
      --past past/past_center_color.png --out plain <states.txt >out.txt 2>err.txt \
      || { cat err.txt; fail "run with --joints - (plain lines)"; }
    [ "$(ls plain/*_half_dr.png | wc -l)" -ge 4 ] || fail "too few frames with plain lines on --joints -"
    m=$(same_pngs plain inproc) || { echo "$m"; exit 1; }
    echo "ok: $n and $m images identical to the in-process run's"
    echo "bad line" | expect_error "standard input line 1: column \"bad\"" env HALFDR_SIM_FRAMES=100:103 \
      "$halfdr" run --driver openni2 --uris $uris --rig "$rig" --joints - --out o
    printf '0 0 0 0 0 -45 0\n1 2\n' | expect_error "standard input line 2: expected 7 numbers" \
      env HALFDR_SIM_FRAMES=100:103 "$halfdr" run --driver openni2 --uris $uris --rig "$rig" --joints - --out o2
    echo "ok: joint states from standard input"
    ;;

  *)
    fail "unknown scenario $scenario"
    ;;
esac
