#!/usr/bin/env bash
# SIGINT or SIGTERM stops render, run, eval and sweep after the frame in hand: each exits
# with 128 + the signal's number and one line saying what it leaves, within a limit, and
# what it wrote is whole (a rendered dataset reads, a sweep's lines parse).
#
#   stop_on_signal.sh HALFDR SOURCE_DIR WORK_DIR [LIMIT_S]
set -uo pipefail
set -m  # background jobs keep SIGINT (without job control bash starts them ignoring it)
halfdr=$1
src=$2
work=$3
limit_s=${4:-1}
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1
scene=$src/scenes/paper_debris.yaml

fail() {
  echo "FAIL: $*"
  exit 1
}

# stop SIGNAL READY COMMAND...: starts the command, waits until the shell test READY holds,
# sends the signal and checks the exit status and the time it took to stop.
stop() {
  local sig=$1 ready=$2
  shift 2
  "$@" >out.txt 2>err.txt &
  local pid=$!
  for _ in $(seq 1200); do
    eval "$ready" && break
    sleep 0.05
  done
  eval "$ready" || { cat err.txt; fail "$* did not get to: $ready"; }
  local start
  start=$(date +%s%N)
  kill -"$sig" $pid
  wait $pid
  local rc=$?
  local took_ms=$((($(date +%s%N) - start) / 1000000))
  local want=$((128 + $(kill -l "$sig")))
  [ $rc -eq $want ] || { cat err.txt; fail "${1##*/} $2 after SIG$sig exited with $rc; expected $want"; }
  [ "$took_ms" -le $((limit_s * 1000)) ] || fail "${1##*/} $2 took $took_ms ms to stop after SIG$sig (limit ${limit_s} s)"
  grep -q "^halfdr: stopped by SIG$sig: " err.txt || { cat err.txt; fail "${1##*/} $2 did not say it stopped"; }
  echo "ok: ${1##*/} $2: SIG$sig stopped it in $took_ms ms: $(grep '^halfdr: stopped' err.txt)"
}

stop INT "[ -d ds/frames/000005 ]" "$halfdr" render --scene "$scene" --out ds
n=$(($(wc -l <ds/frames.csv) - 1))
[ "$n" -eq "$(ls -A ds/frames | wc -l)" ] || fail "render left $n lines and $(ls -A ds/frames | wc -l) frame directories"
"$halfdr" run --input ds --out check >/dev/null 2>err_check.txt || { cat err_check.txt; fail "the dataset render left is not readable"; }
[ "$(ls check/*_half_dr.png | wc -l)" -eq "$n" ] || fail "run read $(ls check/*_half_dr.png | wc -l) of $n frames"

stop TERM "[ -f run_out/000003_depth.png ]" "$halfdr" run --scene "$scene" --out run_out
[ -f run_out/summary.json ] || fail "run stopped without its summary"

# eval writes nothing until it has evaluated every frame.
stop INT "sleep 2" "$halfdr" eval --scene "$scene" --json e.json
[ ! -e e.json ] || fail "eval stopped and wrote e.json"

# A sweep of two runs, stopped in its second: the first run's line is whole, and the same
# command goes on from there.
cat >grid.yaml <<GRID
sweep:
  scenes: [$scene]
  sensors: [perfect, xtion]
  modes: [zero-crossing]
  every: 30
GRID
stop INT "[ -s sweep.jsonl ]" "$halfdr" sweep --grid grid.yaml --out sweep.jsonl
[ "$(wc -l <sweep.jsonl)" -eq 1 ] && [ "$(tail -c 2 sweep.jsonl)" = "}" ] || fail "the sweep's lines: $(cat sweep.jsonl)"
"$halfdr" sweep --grid grid.yaml --out sweep.jsonl >out.txt 2>err.txt || { cat err.txt; fail "the sweep did not go on"; }
grep -q "1 already in sweep.jsonl (skipped), 1 to do" out.txt || { cat out.txt; fail "the sweep did not skip the run done"; }
[ "$(wc -l <sweep.jsonl)" -eq 2 ] || fail "the sweep holds $(wc -l <sweep.jsonl) lines; expected 2"
echo "ok: the sweep went on from its first run"
