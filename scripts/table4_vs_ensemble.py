#!/usr/bin/env python3
"""Table 4's scores with the bare tank as an ensemble (issue 28).

Each baffled case's filtered mean impact peaks (right wall, P3, bottom; the
score of `slosh report --table4` is their ratios' mean) divided by the mean
of the reference's replicas, and by each replica in turn (the spread the
reference alone puts on a score), with the order they give.

  scripts/table4_vs_ensemble.py out/t4b_dx0.006 out/ens_b [case06]
"""
import json, pathlib, statistics, sys

fine, ens = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
ref = sys.argv[3] if len(sys.argv) > 3 else "case06"
terms = [("loads", "right"), ("probes", "P3"), ("loads", "bottom")]
def peaks(summary):
    return [summary[g][q]["filtered"]["mean_peak"] for g, q in terms]
reps = [peaks(json.load(open(p / "summary.json"))) for p in sorted(ens.glob(f"{ref}.r*")) if (p / "summary.json").exists()]
mean = [statistics.mean(r[k] for r in reps) for k in range(3)]
print(f"reference {ref}: {len(reps)} replicas; mean right {mean[0]:.0f} N/m, P3 {mean[1]:.0f} Pa, bottom {mean[2]:.0f} N/m")
rows = []
for d in sorted(fine.iterdir()):
    s = d / "summary.json"
    if not s.exists() or d.name.startswith(ref):
        continue
    j = json.load(open(s))
    if j.get("status") != "completed":
        continue
    v = peaks(j)
    score = statistics.mean(v[k] / mean[k] for k in range(3))
    each = [statistics.mean(v[k] / r[k] for k in range(3)) for r in reps]
    rows.append((score, d.name, statistics.stdev(each), min(each), max(each)))
print("| rank | case | score vs the reference's mean | sd over the replicas | range |")
print("|---|---|---|---|---|")
for i, (score, name, sd, lo, hi) in enumerate(sorted(rows), 1):
    print(f"| {i} | {name} | {score:.3f} | {sd:.3f} | {lo:.3f}-{hi:.3f} |")
