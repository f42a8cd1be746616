#!/usr/bin/env bash
# The committed results' remaining compute, in the order the project runs it, on the
# developers' two-core machines: two lanes of one run each, and a committer that commits
# each result as it lands, with the report remade.
#
#   scripts/paper-queue.sh grid       D4PG's grid cells, then Gym's, then walker500k, then the methods
#   scripts/paper-queue.sh reruns     the results made with MKL's products, rerun portable
#                                     (DMControl, Gym, the wave's 20k runs, then its 100k runs
#                                     continued from those), then the methods
#   scripts/paper-queue.sh committer  every 2 minutes: commits new result files (report remade)
#                                     and takes newly portable runs into the methods folder
#   scripts/paper-queue.sh commit-rerun ID   what the reruns lane runs after each swap
#
# Start each in the background from the repository root (`setsid nohup nice -n 19
# scripts/paper-queue.sh grid > grid.log 2>&1 &`). Every step resumes where it stopped
# (complete runs are skipped, a stopped run resumes from its checkpoint), so after a stop
# the same three commands go on. Both lanes reach the methods; a run that the other lane
# trains is skipped (`run` locks it). BIN (default target/release/bench-suite) trains;
# build it from a clean tree and copy it out of target/ first, so that a rebuild does not
# change the binary under a running lane. LOCKS (default /tmp) holds the lock files that
# keep the lanes' commits and reports from interleaving.
set -euo pipefail
bin=${BIN:-target/release/bench-suite}
locks=${LOCKS:-/tmp}
[ -x "$bin" ] || { echo "$0: no build at $bin (make build, or set BIN)" >&2; exit 1; }
[ -f experiments/dmcontrol.yaml ] || { echo "$0: run it from the repository root" >&2; exit 1; }

grid=(--profile grid100k --results reports/results/grid100k)
reuse=(--reuse-from reports/results/grid100k --reuse-from reports/results/short --reuse-from reports/results/full)
report_files=(reports/README.md reports/tables reports/figures reports/report.tex reports/data/evaluations.parquet reports/data/runs.parquet)

# Remakes the report and commits the given result files with it (under both locks).
commit_with_report() { # message file...
  local message=$1
  shift
  flock "$locks/paper-queue.git.lock" flock "$locks/paper-queue.report.lock" bash -c '
    message=$1; shift
    "$BIN_" report > /dev/null && "$BIN_" export reports/results --out reports/data > /dev/null || { echo "report failed: $message" >&2; exit 1; }
    git add -A "$@" && git commit -q -m "$message" -- "$@" || true' _ "$message" "$@" "${report_files[@]}"
}
export BIN_=$bin

# The ids `plan` lists as missing in FILE (flags as for run) whose row matches the awk
# filter (columns: id, task, algorithm, regulariser, seed, steps).
missing() { # filter file flags...
  local filter=$1
  shift
  "$bin" plan "$@" | awk "NR > 1 && \$1 ~ /-s[0-9]+\$/ && ($filter) { print \$1 }"
}

# --continue-from DIR where DIR exists (a fresh machine has no end states to start from).
continue_from() { # dir
  [ -d "$1" ] && printf -- '--continue-from\n%s\n' "$1"
  return 0
}

# Runs the missing runs of FILE that match the filter, one at a time, seed-major.
run_missing() { # filter file flags...
  local filter=$1 file=$2
  shift 2
  mapfile -t ids < <(missing "$filter" "$file" "$@")
  [ ${#ids[@]} -gt 0 ] || return 0
  local only=()
  for id in "${ids[@]}"; do only+=(--only "$id"); done
  echo "$(date -u +%FT%TZ) $file: ${#ids[@]} runs"
  "$bin" run "$file" "$@" --jobs 1 --quiet "${only[@]}" || true
}

methods() {
  run_missing 1 experiments/smoothness_methods.yaml --results reports/results/methods "${reuse[@]}"
}

case ${1:-} in
  grid)
    run_missing '$3 == "d4pg"' experiments/dmcontrol.yaml "${grid[@]}"
    run_missing 1 experiments/gym.yaml "${grid[@]}"
    mapfile -t from < <(continue_from results/rerun/grid100k)
    run_missing 1 experiments/dmcontrol.yaml --profile walker500k --results reports/results/walker500k "${from[@]}"
    methods
    ;;
  reruns)
    # A rerun swaps a result and its sidecar by rename; its commit follows the swap.
    after="$0 commit-rerun \"\$1\""
    export BIN=$bin
    scripts/rerun-unportable.sh reports/results/grid100k experiments/dmcontrol.yaml grid100k --keep-end-checkpoint --after "$after"
    scripts/rerun-unportable.sh reports/results/grid100k experiments/gym.yaml grid100k --after "$after"
    scripts/rerun-unportable.sh reports/results/full experiments/wave_tracking.yaml --keep-end-checkpoint --after "$after"
    mapfile -t from < <(continue_from results/rerun/full)
    scripts/rerun-unportable.sh reports/results/long experiments/wave_tracking.yaml long "${from[@]}" --after "$after"
    methods
    ;;
  commit-rerun) # id: what the reruns lane runs after each swap
    commit_with_report "Rerun with the portable kernels: $2; report remade" reports/results/grid100k reports/results/full reports/results/long
    ;;
  committer)
    while true; do
      sleep 120
      # Runs the other lanes have made portable elsewhere, taken without training.
      mapfile -t taken < <(comm -23 <(missing 1 experiments/smoothness_methods.yaml --results reports/results/methods | sort) \
        <(missing 1 experiments/smoothness_methods.yaml --results reports/results/methods "${reuse[@]}" | sort))
      if [ ${#taken[@]} -gt 0 ]; then
        only=()
        for id in "${taken[@]}"; do only+=(--only "$id"); done
        "$bin" run experiments/smoothness_methods.yaml --results reports/results/methods --jobs 1 --quiet "${reuse[@]}" "${only[@]}" || true
      fi
      # A result is complete once its file exists (run renames it into place after its
      # sidecar); a sidecar alone is a run stopped between the two, and waits.
      new=()
      while read -r f; do
        case $f in
          *.timing.json) [ -f "${f%.timing.json}.json" ] && new+=("$f") ;;
          *.json) new+=("$f") ;;
        esac
      done < <(git ls-files --others --exclude-standard reports/results)
      [ ${#new[@]} -gt 0 ] || continue
      ids=$(printf '%s\n' "${new[@]}" | sed 's|.*/||; s|\.timing\.json$||; s|\.failed\.json$||; s|\.json$||' | sort -u | tr '\n' ' ')
      commit_with_report "Results: ${ids% }; report remade" "${new[@]}" && echo "$(date -u +%FT%TZ) committed $ids"
    done
    ;;
  *)
    echo "usage: $0 grid | reruns | committer" >&2
    exit 2
    ;;
esac
