"""Our rliable statistics (`bench-suite stats`) against rliable itself.

The check makes `.venv-rliable/` with rliable and its dependencies from PyPI
(pinned below), draws fixed score matrices, estimates mean, median, IQM,
optimality gap, probability of improvement and performance profiles with rliable, and asks
`bench-suite stats` for the same. Point estimates must agree to 1e-9. The
intervals come from different random streams (rliable draws from numpy's
global MT19937, we from PCG-64), so their ends must agree within Monte-Carlo
tolerance: rliable runs 5,000 replicates, we run our 2,000, and each end may
differ by at most 8 % of the interval's width (the standard error of a 2.5 %
quantile from 2,000 replicates is about 2 % of it, from 5,000 about 1.4 %: 8 %
is over three standard errors of the difference; both streams are seeded, so
the check gives the same verdict on every machine) plus
one step of a discrete statistic's resolution (a profile moves in steps of
1/(runs × tasks); a median or IQM of few values in steps of their spacing).

    python3 scripts/rliable_check.py --bin target/release/bench-suite
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import venv

PINS = ["rliable==1.2.0", "arch==7.2.0", "numpy==2.4.6", "scipy==1.17.1", "pandas==2.3.3", "seaborn==0.13.2", "matplotlib==3.11.2", "pyarrow==23.0.1"]
VENV = ".venv-rliable"
RELIABLE_REPS = 5_000


def ensure_venv():
    py = os.path.join(VENV, "bin", "python")
    stamp = os.path.join(VENV, ".pins")
    want = " ".join(PINS)
    if not (os.path.exists(stamp) and open(stamp).read() == want):
        if not os.path.exists(py):
            venv.create(VENV, with_pip=True)
        subprocess.run([py, "-m", "pip", "install", "--disable-pip-version-check", "-q", *PINS], check=True)
        open(stamp, "w").write(want)
    return py


def reference(inputs):
    """Runs inside the venv: rliable's estimates of `inputs`."""
    import numpy as np
    from rliable import library as rly
    from rliable import metrics

    scores = {k: np.array(v, dtype=float) for k, v in inputs["scores"].items()}
    out = {"aggregates": {}, "probability_of_improvement": {}, "performance_profiles": {}}
    aggs = lambda s: np.array([metrics.aggregate_mean(s), metrics.aggregate_median(s), metrics.aggregate_iqm(s), metrics.aggregate_optimality_gap(s)])
    np.random.seed(0)
    point, ci = rly.get_interval_estimates(scores, aggs, reps=RELIABLE_REPS)
    for k in scores:
        out["aggregates"][k] = {n: [float(point[k][i]), float(ci[k][0][i]), float(ci[k][1][i])] for i, n in enumerate(["mean", "median", "iqm", "optimality_gap"])}
    pairs = {f"{x}>{y}": [scores[x], scores[y]] for x, y in inputs["comparisons"]}
    point, ci = rly.get_interval_estimates(pairs, metrics.probability_of_improvement, reps=RELIABLE_REPS)
    for k in pairs:
        out["probability_of_improvement"][k] = [float(point[k]), float(ci[k][0][0]), float(ci[k][1][0])]
    taus = np.array(inputs["taus"], dtype=float)
    profiles, cis = rly.create_performance_profile(scores, taus, reps=RELIABLE_REPS)
    for k in scores:
        out["performance_profiles"][k] = [[float(profiles[k][i]), float(cis[k][0][i]), float(cis[k][1][i])] for i in range(len(taus))]
    return out


def inputs():
    """Fixed score matrices (runs × tasks): continuous, discrete, skewed and tied."""
    import random

    rng = random.Random(20241015)
    normal = lambda n, t, mu, sd: [[rng.gauss(mu + 0.1 * j, sd) for j in range(t)] for _ in range(n)]
    return {
        "scores": {
            "a": normal(10, 4, 0.6, 0.15),
            "b": normal(10, 4, 0.5, 0.2),
            "few": normal(3, 4, 0.7, 0.1),
            "skewed": [[rng.expovariate(3.0) for _ in range(5)] for _ in range(8)],
            "discrete": [[rng.choice([0.0, 0.5, 1.0]) for _ in range(3)] for _ in range(6)],
            "x": [[1, 2], [2, 2], [1, 1], [2, 1]],
            "y": [[1, 1], [2, 2], [3, 3]],
        },
        "comparisons": [["a", "b"], ["b", "a"], ["a", "few"], ["x", "y"], ["discrete", "discrete"]],
        "taus": [0.25, 0.5, 0.75],
    }


def compare(ours, ref, resolution, profile_step):
    """Lines of `name point low high` disagreements (empty when everything agrees)."""
    bad, rows = [], []

    def check(name, o, r, res):
        width = max(r[2] - r[1], 1e-12)
        tol = 0.08 * width + res
        point_ok = abs(o[0] - r[0]) <= 1e-9
        ends_ok = abs(o[1] - r[1]) <= tol and abs(o[2] - r[2]) <= tol
        rows.append(f"{name:<28} point {o[0]:+.6f} vs {r[0]:+.6f}   CI [{o[1]:+.4f}, {o[2]:+.4f}] vs [{r[1]:+.4f}, {r[2]:+.4f}]   tol {tol:.4f}")
        if not (point_ok and ends_ok):
            bad.append(rows[-1])

    for k, aggs in ref["aggregates"].items():
        for n, r in aggs.items():
            check(f"{k}.{n}", ours["aggregates"][k][n], r, resolution[k])
    for k, r in ref["probability_of_improvement"].items():
        check(f"P({k})", ours["probability_of_improvement"][k], r, 0.0)
    for k, prof in ref["performance_profiles"].items():
        for i, r in enumerate(prof):
            check(f"{k}.profile[{i}]", ours["performance_profiles"][k][i], r, profile_step[k])
    return rows, bad


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default="target/release/bench-suite")
    ap.add_argument("--reference", help=argparse.SUPPRESS)  # internal: run rliable on this input
    ap.add_argument("--setup-only", action="store_true", help="make .venv-rliable/ and stop")
    args = ap.parse_args()
    if args.setup_only:
        ensure_venv()
        return 0
    if args.reference:
        print(json.dumps(reference(json.load(open(args.reference)))))
        return 0
    py = ensure_venv()
    data = inputs()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "scores.json")
        json.dump(data, open(path, "w"))
        ref = json.loads(subprocess.run([py, __file__, "--reference", path], check=True, capture_output=True, text=True).stdout)
        ours = json.loads(subprocess.run([args.bin, "stats", path], check=True, capture_output=True, text=True).stdout)
    # Medians and IQMs of few values move in steps: allow one step of resolution.
    resolution = {}
    for k, m in data["scores"].items():
        n = len(m) * len(m[0])
        vals = sorted(v for row in m for v in row)
        step = min((b - a for a, b in zip(vals, vals[1:]) if b > a), default=0.0)
        resolution[k] = step / max(n // 2, 1)
    profile_step = {k: 1.0 / (len(m) * len(m[0])) for k, m in data["scores"].items()}
    rows, bad = compare(ours, ref, resolution, profile_step)
    print("\n".join(rows))
    if bad:
        print(f"rliable check: {len(bad)} of {len(rows)} estimates disagree:\n" + "\n".join(bad), file=sys.stderr)
        return 1
    print(f"rliable check: all {len(rows)} estimates agree with rliable 1.2.0 (points to 1e-9; interval ends within 8 % of the width, {RELIABLE_REPS} replicates there, 2000 here)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
