#!/usr/bin/env python3
"""Whether a long run keeps its fluid's weight: the vertical load on the
bottom and the baffles, averaged over windows of the record.

    scripts/vertical_load_drift.py [--window 40] RUN_DIR ...

Reads each RUN_DIR/loads.csv and prints, per run, the mean over each window
of the load that carries the fluid's weight: the bottom's normal load minus
every baffle's vertical force (columns `bottom` and `*_fy`, N/m; a `_fy` is
the force on the solid, positive upwards, so water under a T's top plate
that pushes it up takes that much off the weight the baffle carries). Then
the last full window's change from the first, in per cent, and, where the
run's summary.json is beside it, the first and last windows against the
fluid's weight (mass times g). Over a long roll record these means hold to
a few tenths of a per cent where the pressure field does not drift (the
bare tank and case 10 of docs/extremes.md); a steady fall means the field
is losing pressure, which ends as tension below the weakly compressible
band.
"""
import argparse
import csv
import json
import pathlib


def windows(run, width):
    with open(pathlib.Path(run) / "loads.csv") as f:
        rows = csv.reader(f)
        head = next(rows)
        bottom = head.index("bottom")
        lifts = [i for i, n in enumerate(head) if n.endswith("_fy")]
        sums = {}
        for r in rows:
            k = int(float(r[0]) // width)
            s, n = sums.get(k, (0.0, 0))
            sums[k] = (s + float(r[bottom]) - sum(float(r[i]) for i in lifts), n + 1)
    return ["bottom"] + [head[i] for i in lifts], {k: s / n for k, (s, n) in sorted(sums.items())}


def weight(run):
    """The fluid's weight, N/m, from the run's summary.json (None if absent)."""
    f = pathlib.Path(run) / "summary.json"
    if not f.exists():
        return None
    s = json.loads(f.read_text())
    return s["health"]["fluid_mass_initial"] * s["resolved_scene"]["physics"]["g"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--window", type=float, default=40.0, help="window length, s (default 40)")
    a = ap.parse_args()
    for run in a.runs:
        cols, w = windows(run, a.window)
        keys = list(w)
        full = keys[:-1] if len(keys) > 2 else keys  # the last window may be cut short
        change = 100.0 * (w[full[-1]] - w[full[0]]) / w[full[0]]
        print(f"{run} ({' - '.join(cols)}):")
        print("  " + "  ".join(f"{k * a.window:g}s {v:.0f}" for k, v in w.items()))
        line = f"  change, first to last full window: {change:+.1f} %"
        wt = weight(run)
        if wt:
            line += f"; against the weight {wt:.0f}: {w[full[0]] / wt:.3f} to {w[full[-1]] / wt:.3f}"
        print(line)


if __name__ == "__main__":
    main()
