"""The exported tables read back from outside the code (`make rliable-check`).

Runs `bench-suite export reports/results` into a temporary folder, reads both
Parquet files with pandas + pyarrow inside `.venv-rliable/` (made by
`scripts/rliable_check.py`, which pins them), and checks them against the
result JSON files themselves: the row counts, three values, and one of the
report's aggregates reproduced by rliable from the Parquet file alone (SAC
Vanilla's IQM over the four DMControl tasks, as `reports/README.md` prints it,
to 3 decimals). The committed `reports/data/*.parquet` must be that export,
byte for byte.

    python3 scripts/export_check.py --bin target/release/bench-suite
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

VENV_PYTHON = os.path.join(".venv-rliable", "bin", "python")
RESULTS = "reports/results"
COMMITTED = "reports/data"
TASKS = ["cartpole_swingup", "reacher_easy", "walker_run", "ball_in_cup_catch"]


def result_files():
    files = glob.glob(f"{RESULTS}/**/*.json", recursive=True)
    return sorted(f for f in files if not f.endswith((".timing.json", ".failed.json")) and "/." not in f)


def expected_rows(result):
    """The rows of the evaluations table one result gives, counted from its JSON."""
    n = 4 * len(result["curve"])
    learner_fields = ["critic_loss", "actor_loss", "regulariser_loss", "temperature", "entropy", "q_policy",
                      "objective_grad_norm", "regulariser_grad_norm", "critic_pull", "pre_tanh_abs", "pre_tanh_saturated"]
    for p in result.get("learner", []):
        n += sum(1 for k in learner_fields if p.get(k) is not None)
    n += len(result.get("train_returns", []))
    n += 1 if result.get("best_on_fresh_seeds") else 0
    return n


def check(out):
    import numpy as np
    import pandas as pd
    from rliable import metrics

    ev = pd.read_parquet(os.path.join(out, "evaluations.parquet"))
    runs = pd.read_parquet(os.path.join(out, "runs.parquet"))
    files = result_files()
    results = {f: json.load(open(f)) for f in files}
    failures = []

    if len(runs) != len(files):
        failures.append(f"runs.parquet has {len(runs)} rows, {RESULTS} {len(files)} result files")
    want = sum(expected_rows(r) for r in results.values())
    if len(ev) != want:
        failures.append(f"evaluations.parquet has {len(ev)} rows, the result files give {want}")

    # Three values, each read from its result file and from the tables.
    path = sorted(f for f in files if "/grid100k/dmcontrol/" in f and "walker_run-sac-vanilla-s0" in f)[0]
    r = results[path]
    run_set, run_id = path[len(RESULTS) + 1:].split("/")[0], r["spec"]["id"]
    row = runs[(runs.results_set == run_set) & (runs.run_id == run_id)]
    this = ev[(ev.results_set == run_set) & (ev.run_id == run_id)]
    point = r["curve"][3]
    checks = [
        ("runs.best_return", float(row.best_return.iloc[0]), r["best"]["return_mean"]),
        (f"episodic_return at step {point['step']}",
         float(this[(this.metric == "episodic_return") & (this.global_step == point["step"])].value.iloc[0]), point["return_mean"]),
        (f"action_fluctuation at step {point['step']}",
         float(this[(this.metric == "action_fluctuation") & (this.global_step == point["step"])].value.iloc[0]), point["fluctuation"]),
    ]
    for name, got, expected in checks:
        if got != expected:
            failures.append(f"{run_set}/{run_id}: {name} is {got!r} in the tables, {expected!r} in {path}")
        else:
            print(f"export-check: {run_set}/{run_id} {name} = {got!r} in the tables and in the result file")

    # The report's SAC Vanilla IQM over the four tasks, from the Parquet file alone.
    ret = ev[(ev.results_set == "grid100k") & (ev.group == "main") & (ev.metric == "episodic_return")]
    best = ret.groupby(["env_id", "algorithm", "regulariser", "seed"]).value.max()
    sac = best.xs(("sac", "vanilla"), level=("algorithm", "regulariser")).unstack("env_id")[TASKS]
    iqm = metrics.aggregate_iqm(0.001 * sac.to_numpy())
    printed = re.search(r"^\| SAC - Vanilla \| ([0-9.]+) \[", open("reports/README.md").read(), re.M)
    if not printed:
        failures.append("reports/README.md prints no SAC - Vanilla aggregate row")
    elif f"{iqm:.3f}" != printed.group(1):
        failures.append(f"rliable's IQM from the Parquet file is {iqm:.3f}, the report prints {printed.group(1)}")
    else:
        print(f"export-check: SAC Vanilla IQM over {len(TASKS)} tasks × {sac.shape[0]} seeds from evaluations.parquet: {iqm:.3f}, as the report prints")
    for f in failures:
        print(f"export-check: FAIL {f}", file=sys.stderr)
    print(f"export-check: {len(runs)} runs, {len(ev)} evaluation rows read back with pandas {pd.__version__}")
    return not failures


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default="target/release/bench-suite")
    ap.add_argument("--inside", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.inside:
        sys.exit(0 if check(args.inside) else 1)
    if not os.path.exists(VENV_PYTHON):
        subprocess.run([sys.executable, "scripts/rliable_check.py", "--setup-only"], check=True)
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([args.bin, "export", RESULTS, "--out", out, "--no-csv"], check=True)
        stale = [n for n in ("evaluations.parquet", "runs.parquet")
                 if open(os.path.join(out, n), "rb").read() != open(os.path.join(COMMITTED, n), "rb").read()]
        for n in stale:
            print(f"export-check: FAIL {COMMITTED}/{n} is not the export of {RESULTS} (make report remakes it)", file=sys.stderr)
        if not stale:
            print(f"export-check: {COMMITTED}/*.parquet are the export of {RESULTS}, byte for byte")
        ok = subprocess.run([VENV_PYTHON, __file__, "--inside", out]).returncode == 0
        sys.exit(0 if ok and not stale else 1)


if __name__ == "__main__":
    main()
