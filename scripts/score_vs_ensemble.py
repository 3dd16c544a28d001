#!/usr/bin/env python3
"""Fine-fidelity scores of an optimization's journal against a bare-tank ensemble.

The fine re-runs of an optimization are scored against one bare-tank run, a
single sample of a chaotic resonant flow (its P3 replicas spread by about 20 %).
This rescoring divides each fine design's filtered mean peaks by the bare
ensemble's mean and by each replica in turn, so the score's spread from the
bare tank alone is visible (docs/optimize.md, issue 28).

  scripts/score_vs_ensemble.py out/opt/single_vertical_band/journal.jsonl out/ens_b case06 \
      --terms P1 P3 right left bottom
"""
import argparse, csv, json, statistics, pathlib

ap = argparse.ArgumentParser()
ap.add_argument("journal")
ap.add_argument("ensemble", help="a study folder with ensemble.csv and <case>.rNN/ members")
ap.add_argument("case")
ap.add_argument("--terms", nargs="+", default=["P1", "P3", "right", "left", "bottom"])
ap.add_argument("--excitation", default="base")
a = ap.parse_args()

ens = pathlib.Path(a.ensemble)
members = sorted(p for p in ens.glob(f"{a.case}.r*") if (p / "summary.json").exists())
def mean_peak(summary, t):
    g = "loads" if t in ("left", "right", "bottom", "top") else "probes"
    return summary[g][t]["filtered"]["mean_peak"]
bares = [json.load(open(m / "summary.json")) for m in members]
bare_mean = {t: statistics.mean(mean_peak(b, t) for b in bares) for t in a.terms}
print(f"bare-tank ensemble: {len(bares)} replicas; filtered mean peaks (mean / sd):")
for t in a.terms:
    v = [mean_peak(b, t) for b in bares]
    print(f"  {t}: {statistics.mean(v):.0f} / {statistics.stdev(v):.0f}")
entries = [json.loads(l) for l in open(a.journal)]
ref = [e for e in entries if e.get("fidelity") == "fine" and e.get("kind") == "reference"]
print("| design | dims | score vs the study's own bare run | vs the ensemble mean | vs each replica | sd over replicas |")
print("|---|---|---|---|---|---|")
for e in entries:
    if e.get("fidelity") != "fine" or e.get("kind") == "reference" or e.get("status") != "ok":
        continue
    p = e["parts"]
    key = lambda t: f"{a.excitation}/{t}"
    own = sum(p[key(t)] / ref[-1]["parts"][key(t)] for t in a.terms) / len(a.terms) if ref else float("nan")
    vs_mean = sum(p[key(t)] / bare_mean[t] for t in a.terms) / len(a.terms)
    each = [sum(p[key(t)] / mean_peak(b, t) for t in a.terms) / len(a.terms) for b in bares]
    dims = " ".join(f"{k}={v:g}" for k, v in e["dims"].items())
    print(f"| {e.get('label', e['key'])} | {dims} | {own:.4f} | {vs_mean:.4f} | "
          f"{' '.join(f'{x:.4f}' for x in each)} | {statistics.stdev(each):.4f} |")
