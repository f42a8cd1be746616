#!/usr/bin/env bash
# Reruns with this build's kernels every result of one experiment in a committed results
# folder whose timing sidecar has no machine fingerprint (made with MKL's products, which
# reproduce only on a machine like the one that made them), and puts each new result
# over the old one once it is complete:
#
#   scripts/rerun-unportable.sh RESULTS EXPERIMENT_FILE [PROFILE] [--seeds 0,1,2] [--after CMD] [--keep-end-checkpoint] [--continue-from DIR]
#   e.g. scripts/rerun-unportable.sh reports/results/grid100k experiments/dmcontrol.yaml grid100k
#
# Each run trains in the ignored staging folder results/rerun/<RESULTS>/ (so that the old
# result stays in place, and the tables whole, until the new one exists), one run at a
# time, seed-major (seed 0 of every run first); a stopped rerun resumes from its checkpoint
# when the script is started again. A result and its sidecar replace the old pair by
# rename, so no reader sees half a file. `--after CMD` runs CMD after each swap with the
# run id as its argument (a commit, a report). `--keep-end-checkpoint` keeps each rerun's
# state after its last step in the staging folder, for a longer run to continue from
# (`--continue-from results/rerun/…` in a later rerun: a longer run of the same
# computation starts there, `bench-suite run --continue-from`). BIN (default target/release/bench-suite)
# is the build that reruns; `bench-suite verify RESULTS` afterwards reproduces them.
set -euo pipefail
usage() { echo "usage: $0 RESULTS EXPERIMENT_FILE [PROFILE] [--seeds 0,1,2] [--after CMD] [--keep-end-checkpoint] [--continue-from DIR]" >&2; exit 2; }
[ $# -ge 2 ] || usage
results=${1%/}
file=$2
shift 2
profile=""
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then profile=$1; shift; fi
seeds=""
after=""
run_flags=()
while [ $# -gt 0 ]; do
  case $1 in
    --seeds) seeds=${2//,/ }; shift 2 ;;
    --after) after=$2; shift 2 ;;
    --keep-end-checkpoint) run_flags+=(--keep-end-checkpoint); shift ;;
    --continue-from) run_flags+=(--continue-from "$2"); shift 2 ;;
    *) usage ;;
  esac
done
bin=${BIN:-target/release/bench-suite}
[ -x "$bin" ] || { echo "$0: no build at $bin (make build, or set BIN)" >&2; exit 1; }
[ -f "$file" ] || { echo "$0: no experiment file $file" >&2; exit 1; }
experiment=$(awk '/^experiment:/ { print $2; exit }' "$file")
folder=$results/$experiment
[ -d "$folder" ] || { echo "$0: no folder $folder" >&2; exit 1; }
staging=results/rerun/${results#reports/results/}
profile_flag=()
[ -n "$profile" ] && profile_flag=(--profile "$profile")

# The run ids without a fingerprint (a sidecar without `"machine"`, or none), as the report counts them.
unportable() {
  for f in "$folder"/*.json; do
    case $f in *.timing.json) continue ;; esac
    local t=${f%.json}.timing.json
    if [ ! -f "$t" ] || ! grep -q '"cpu"' "$t"; then basename "$f" .json; fi
  done
}
mapfile -t ids < <(unportable)
echo "$0: ${#ids[@]} results in $folder without a machine fingerprint"
[ ${#ids[@]} -gt 0 ] || exit 0
max_seed=$(printf '%s\n' "${ids[@]}" | sed -n 's/.*-s\([0-9]*\)$/\1/p' | sort -n | tail -1)
order=${seeds:-$(seq 0 "$max_seed")}
for s in $order; do
  for id in "${ids[@]}"; do
    [[ $id == *-s"$s" ]] || continue
    old=$folder/$id.json
    if [ -f "${old%.json}.timing.json" ] && grep -q '"cpu"' "${old%.json}.timing.json"; then continue; fi
    echo "$0: rerunning $id"
    "$bin" run "$file" "${profile_flag[@]}" --results "$staging" --jobs 1 --quiet "${run_flags[@]}" --only "$id" || true
    new=$staging/$experiment/$id.json
    if [ ! -f "$new" ] || [ ! -f "${new%.json}.timing.json" ]; then
      echo "$0: $id left no complete result in $staging (failed or stopped); the old one stays" >&2
      continue
    fi
    cp "${new%.json}.timing.json" "$folder/.$id.timing.json.part"
    cp "$new" "$folder/.$id.json.part"
    mv "$folder/.$id.json.part" "$old"
    mv "$folder/.$id.timing.json.part" "${old%.json}.timing.json"
    echo "$0: $id replaced"
    if [ -n "$after" ]; then bash -c "$after" _ "$id"; fi
  done
done
