#!/usr/bin/env python3
"""Whether a long run keeps its fluid's weight: the vertical load on the
bottom and the baffles, averaged over windows of the record.

    scripts/vertical_load_drift.py [--window 40] RUN_DIR ...

Reads each RUN_DIR/loads.csv and prints, per run, the mean over each window
of the bottom load plus every baffle's vertical force (columns `bottom` and
`*_fy`, N/m), then the last full window's change from the first, in per cent.
Over a long roll record these means hold to about a per cent where the
pressure field does not drift (the bare tank and case 10 of
docs/extremes.md); a steady fall means the field is losing pressure, which
ends as tension below the weakly compressible band.
"""
import argparse
import csv
import pathlib


def windows(run, width):
    with open(pathlib.Path(run) / "loads.csv") as f:
        rows = csv.reader(f)
        head = next(rows)
        cols = [head.index("bottom")] + [i for i, n in enumerate(head) if n.endswith("_fy")]
        sums = {}
        for r in rows:
            k = int(float(r[0]) // width)
            s, n = sums.get(k, (0.0, 0))
            sums[k] = (s + sum(float(r[i]) for i in cols), n + 1)
    return [head[i] for i in cols], {k: s / n for k, (s, n) in sorted(sums.items())}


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
        print(f"{run} ({' + '.join(cols)}):")
        print("  " + "  ".join(f"{k * a.window:g}s {v:.0f}" for k, v in w.items()))
        print(f"  change, first to last full window: {change:+.1f} %")


if __name__ == "__main__":
    main()
