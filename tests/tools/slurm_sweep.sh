#!/usr/bin/env bash
# A sweep on a real one-node Slurm cluster, as the README's "A sweep on a Slurm cluster"
# runs it: munged, slurmctld and slurmd started on localhost with their state in WORK_DIR,
# the grid submitted as an array job of 4 shards with tools/slurm/sweep.sh, `halfdr report`
# submitted after it, and the report compared with the report of the same grid swept in one
# piece: the runs' lines are the same bytes, and so are the report's files (index.html
# apart from the sentence naming its input files).
#
#   slurm_sweep.sh HALFDR SOURCE_DIR WORK_DIR
#
# Slurm's daemons run as root; without root or without slurm-wlm and munge the test is
# skipped (exit 77).
set -uo pipefail
halfdr=$1
src=$2
work=$3
shards=4

fail() {
  echo "FAIL: $*"
  for log in "$work"/log/*.log; do
    [ -f "$log" ] && { echo "--- $log (last lines)"; tail -n 15 "$log"; }
  done
  exit 1
}

for program in munged mungekey slurmctld slurmd sbatch squeue; do
  command -v "$program" >/dev/null || PATH=$PATH:/usr/sbin
  command -v "$program" >/dev/null || { echo "SKIP: $program is not installed (slurm-wlm, munge)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "SKIP: Slurm's daemons need root"; exit 77; }

rm -rf "$work"
mkdir -p "$work"/state "$work"/log "$work"/job
# munged's socket and slurmd's step sockets are Unix sockets, whose paths have a limit of
# 107 bytes: they go in a short directory of their own, whatever the build tree's path.
sockets=$(mktemp -d /tmp/halfdr-slurm.XXXXXX) || fail "mktemp failed"
mkdir -p "$sockets"/munge "$sockets"/spool
chmod 700 "$sockets"/munge
cd "$work" || exit 1

# free_port FROM: the first port from FROM on that nothing listens on.
free_port() {
  local port=$1
  while (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; do port=$((port + 1)); done
  echo "$port"
}

stop_cluster() {
  [ -f "$work/slurmd.pid" ] && kill "$(cat "$work/slurmd.pid")" 2>/dev/null
  [ -f "$work/slurmctld.pid" ] && kill "$(cat "$work/slurmctld.pid")" 2>/dev/null
  munged --stop --socket="$sockets/munge/socket" >/dev/null 2>&1
  sleep 0.5
  rm -rf "$sockets"
}
trap stop_cluster EXIT

mungekey --create --keyfile="$sockets/munge/munge.key" || fail "mungekey could not create a key"
munged --force --key-file="$sockets/munge/munge.key" --socket="$sockets/munge/socket" \
  --pid-file="$sockets/munge/munged.pid" --log-file="$work/log/munged.log" \
  --seed-file="$sockets/munge/seed" || fail "munged did not start"

node=$(hostname -s)
ctld_port=$(free_port 26817)
slurmd_port=$(free_port $((ctld_port + 1)))
export SLURM_CONF=$work/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=halfdr-test
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$sockets/munge/socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$sockets/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=halfdr Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF" -i || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
state=
for _ in $(seq 120); do
  state=$(sinfo -h -o %T 2>/dev/null)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "the node is '$state' after 60 s, not idle"

# The grid: 4 runs (the perfect sensor once, the Xtion model at three seeds), 2 frames each.
cd job || exit 1
cat >grid.yaml <<EOF
sweep:
  scenes: [$src/scenes/paper_debris.yaml]
  sensors: [perfect, xtion]
  seeds: [1, 2, 3]
  frames: "130:132"
EOF

# The README's two submissions, with the halfdr under test and a limit on the wait.
export HALFDR=$halfdr
sweep_job=$(sbatch --parsable --array=0-$((shards - 1)) "$src/tools/slurm/sweep.sh" grid.yaml $shards) ||
  fail "sbatch of the array job failed"
timeout 600 sbatch --parsable --wait --kill-on-invalid-dep=yes --dependency=afterok:"$sweep_job" \
  --wrap "\"$halfdr\" report results-*.jsonl --out report" >report_job.txt ||
  { cat sweep-*.log slurm-*.out 2>/dev/null; fail "the report job did not finish after the array job $sweep_job"; }
grep -q "report: 4 runs from $shards file(s)" slurm-*.out || { cat slurm-*.out; fail "the report job did not read 4 runs from $shards shards"; }

# The same grid in one piece, outside Slurm.
"$halfdr" sweep --grid grid.yaml --out whole.jsonl >whole.txt 2>&1 || { cat whole.txt; fail "the unsharded sweep failed"; }
"$halfdr" report whole.jsonl --out whole_report >>whole.txt 2>&1 || { cat whole.txt; fail "the unsharded report failed"; }

cmp -s <(sort results-*.jsonl) <(sort whole.jsonl) || fail "the shards' lines are not the unsharded sweep's lines"
for file in whole_report/*; do
  name=${file#whole_report/}
  [ -f "report/$name" ] || fail "the sharded report has no $name"
  if [ "$name" = index.html ]; then
    strip='s/runs from ([^ ]+\.jsonl ?)+\./runs from FILES./'
    cmp -s <(sed -E "$strip" "report/$name") <(sed -E "$strip" "$file") ||
      fail "report/index.html differs from the unsharded one beyond its list of input files"
  else
    cmp -s "report/$name" "$file" || fail "report/$name differs from the unsharded sweep's"
  fi
done
[ "$(ls report | wc -l)" -eq "$(ls whole_report | wc -l)" ] || fail "the reports hold different files"
echo "OK: $shards shards on Slurm (job $sweep_job) give the unsharded sweep's report"
