#!/usr/bin/env bash
# The Slurm round trip that CI runs on a real single-node Slurm (scripts/slurm.sh):
#  1. the wave smoke profile, submitted as one job array, gives the same result
#     files, byte for byte, as a local `run` of the same profile;
#  2. an array task killed (scancel) while it trains shows in `status` as failed,
#     and a resubmission submits and runs only that run;
#  3. an array task requeued while it trains (as preemption does) stops on
#     SIGTERM with a checkpoint, runs again, resumes, and writes the same file.
# The local run is LOCAL_RESULTS (`make test`'s smoke results, which the Makefile
# passes) where it holds the profile complete and is newer than the binary;
# otherwise it is made here. Slurm is shut down at the end, whatever happened.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${BIN:-${CARGO_TARGET_DIR:-target}/release/bench-suite}"
export RUST_LOG="${RUST_LOG:-warn}"
FILE=experiments/wave_tracking.yaml
PROFILE=smoke
work="$(mktemp -d)"
trap 'bash scripts/slurm.sh down >/dev/null 2>&1 || true; rm -rf "$work"' EXIT
bash scripts/slurm.sh up
export SLURM_CONF="${SLURM_STATE:-/tmp/gradcaps-slurm}/slurm.conf"
start=$(date +%s)

fail() { echo "slurm round trip: $*" >&2; exit 1; }

job_of() { sed -n 's/.*submitted as job \([0-9][0-9]*\).*/\1/p'; }

wait_for() {
  local job="$1" waited=0
  while [ -n "$(squeue -h -j "$job" -t pending,configuring,running,completing 2>/dev/null)" ]; do
    sleep 1
    waited=$((waited + 1))
    [ "$waited" -lt 1800 ] || fail "job $job still running after 30 min"
  done
}

# Result files (not timings, not Slurm's records) of two folders, byte for byte.
same_results() {
  local a="$1/wave_tracking" b="$2/wave_tracking" n=0
  for f in "$a"/*.json; do
    case "$f" in *.timing.json) continue ;; esac
    cmp -s "$f" "$b/$(basename "$f")" || fail "$(basename "$f") differs between $1 and $2"
    n=$((n + 1))
  done
  [ "$(ls "$b" | grep -v '\.timing\.json$' | grep -c '\.json$')" = "$n" ] || fail "$2 has other result files than $1"
  echo "$n"
}

total=$("$BIN" plan "$FILE" --profile "$PROFILE" | sed -n 's/^\([0-9]*\) runs; estimated.*/\1/p')
local_results="${LOCAL_RESULTS:-}"
if [ -n "$local_results" ] && [ "$local_results/wave_tracking" -nt "$BIN" ] &&
  "$BIN" status "$FILE" --profile "$PROFILE" --results "$local_results" | tail -1 | grep -q "$total runs: $total complete"; then
  echo "slurm round trip: the local run is $local_results (the smoke profile's results of this binary)"
else
  local_results="$work/local"
  "$BIN" run "$FILE" --profile "$PROFILE" --results "$local_results" --jobs 2 --quiet
fi

# 1. The whole profile as one array.
out=$("$BIN" submit "$FILE" --profile "$PROFILE" --results "$work/array")
echo "$out"
job=$(echo "$out" | job_of)
[ -n "$job" ] || fail "no job id in: $out"
wait_for "$job"
"$BIN" status "$FILE" --profile "$PROFILE" --results "$work/array" | tail -1 | grep -q "$total runs: $total complete" ||
  fail "status after the array: $("$BIN" status "$FILE" --profile "$PROFILE" --results "$work/array" | tail -3)"
n=$(same_results "$local_results" "$work/array")
echo "slurm round trip: $n result files from the array equal the local run's, byte for byte"

# 2. One array task killed while it trains. The folder starts with the array's
# results but the last three runs', so the array holds three tasks: 2 CPUs run
# two at once, and the third starts late enough to be caught while it trains.
mkdir -p "$work/cancel/wave_tracking"
cp "$work/array/wave_tracking/"*.json "$work/cancel/wave_tracking/"
for id in $("$BIN" plan "$FILE" --profile "$PROFILE" | sed -n 's/^\([^ ]*-s[0-9]*\) .*/\1/p' | tail -3); do
  rm "$work/cancel/wave_tracking/$id.json" "$work/cancel/wave_tracking/$id.timing.json"
done
out=$("$BIN" submit "$FILE" --profile "$PROFILE" --results "$work/cancel")
echo "$out" | grep -q ": 3 of $total runs submitted" || fail "the array should hold the three missing runs: $out"
job=$(echo "$out" | job_of)
last=2
for _ in $(seq 1 6000); do
  state=$(squeue -h -r -t all -j "$job" -o '%K|%T' | sed -n "s/^${last}|//p")
  [ "$state" = RUNNING ] && break
  [ "$state" = COMPLETED ] && fail "task $last finished before it could be killed"
  sleep 0.1
done
scancel "${job}_${last}"
wait_for "$job"
st=$("$BIN" status "$FILE" --profile "$PROFILE" --results "$work/cancel")
echo "$st" | grep -q "^failed .*ended CANCELLED without a result" || fail "status does not show the killed task: $st"
echo "$st" | tail -1 | grep -q "$total runs: $((total - 1)) complete, 1 failed" || fail "status after the kill: $(echo "$st" | tail -1)"
echo "slurm round trip: status after killing task $last while it trained: $(echo "$st" | grep '^failed') / $(echo "$st" | tail -1)"
out=$("$BIN" submit "$FILE" --profile "$PROFILE" --results "$work/cancel")
echo "$out" | grep -q ": 1 of $total runs submitted" || fail "the resubmission should hold only the missing run: $out"
wait_for "$(echo "$out" | job_of)"
"$BIN" status "$FILE" --profile "$PROFILE" --results "$work/cancel" | tail -1 | grep -q "$total runs: $total complete" || fail "status after the resubmission"
n=$(same_results "$local_results" "$work/cancel")
echo "slurm round trip: resubmitted 1 of $total runs; all $n result files equal the local run's"

# 3. One array task requeued while it trains (what preemption does): Slurm
# sends it SIGTERM, the run writes its checkpoint and stops, the task runs
# again and resumes from the checkpoint to the same result file.
mkdir -p "$work/requeue/wave_tracking"
cp "$work/array/wave_tracking/"*.json "$work/requeue/wave_tracking/"
id=$("$BIN" plan "$FILE" --profile "$PROFILE" | sed -n 's/^\([^ ]*-s[0-9]*\) .*/\1/p' | tail -1)
rm "$work/requeue/wave_tracking/$id.json" "$work/requeue/wave_tracking/$id.timing.json"
out=$(RUST_LOG=info "$BIN" submit "$FILE" --profile "$PROFILE" --results "$work/requeue")
echo "$out" | grep -q ": 1 of $total runs submitted" || fail "the array should hold the one missing run: $out"
job=$(echo "$out" | job_of)
# The claim is taken after the signal handler is in place.
for _ in $(seq 1 6000); do
  [ -e "$work/requeue/wave_tracking/$id.lock" ] && break
  sleep 0.05
done
[ -e "$work/requeue/wave_tracking/$id.lock" ] || fail "task 0 never started training"
sleep 0.5
scontrol requeue "${job}_0" || scontrol requeue "$job"
wait_for "$job"
# A requeued job passes through states that wait_for's filter does not list
# (REQUEUED): until the rerun has written its result, keep waiting.
for _ in $(seq 1 1800); do
  [ -e "$work/requeue/wave_tracking/$id.json" ] && break
  sleep 1
  wait_for "$job"
done
wait_for "$job"
log=$(cat "$work/requeue/.slurm/"*/logs/0.log)
echo "$log" | grep -q "stopped at step" || fail "the requeued task did not stop on SIGTERM with a checkpoint: $log"
echo "$log" | grep -q "resuming from its checkpoint" || fail "the requeued task did not resume from its checkpoint: $log"
"$BIN" status "$FILE" --profile "$PROFILE" --results "$work/requeue" | tail -1 | grep -q "$total runs: $total complete" || fail "status after the requeue"
n=$(same_results "$local_results" "$work/requeue")
ls "$work/requeue/wave_tracking/" | grep -q '\.checkpoint$' && fail "a checkpoint was left behind"
echo "slurm round trip: task requeued while it trained: it $(echo "$log" | grep -o 'stopped at step [0-9]*' | head -1) with a checkpoint and resumed; all $n result files equal the local run's; passed in $(( $(date +%s) - start )) s"
