#!/usr/bin/env python3
"""Whether a long run keeps its fluid's weight: the vertical load on the
bottom and the baffles, averaged over windows of the record.

    scripts/vertical_load_drift.py [--window 40] RUN_DIR ...

Reads each RUN_DIR/loads.csv and prints, per run, the mean over each window
of the load that carries the fluid's weight: the world-vertical resultant
of the pressure loads on all the solids, the four walls (normal loads along
their normals: left +x, right -x, bottom +y, top -y, tank frame) and every
baffle (`*_fx`, `*_fy`, the force on the solid, positive upwards, so water
under a T's top plate that pushes it up takes that much off the weight the
baffle carries), turned by the roll of RUN_DIR/motion.csv where there is
one: the definition of `health.weight_carried` (studies/weight_balance.hpp),
for runs made before summary.json had it. Then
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
import math
import pathlib


WALLS = {"left": (1.0, 0.0), "right": (-1.0, 0.0), "bottom": (0.0, 1.0), "top": (0.0, -1.0)}


def roll_of(run):
    """t -> roll (rad) from motion.csv by the nearest row; 0 without one."""
    f = pathlib.Path(run) / "motion.csv"
    if not f.exists():
        return lambda t: 0.0
    with open(f) as fh:
        rows = csv.reader(fh)
        head = next(rows)
        it, ir = head.index("t"), head.index("roll_deg")
        table = [(float(r[it]), math.radians(float(r[ir]))) for r in rows]
    step = table[1][0] - table[0][0]
    return lambda t: table[min(max(int(round((t - table[0][0]) / step)), 0), len(table) - 1)][1]


def windows(run, width):
    roll = roll_of(run)
    with open(pathlib.Path(run) / "loads.csv") as f:
        rows = csv.reader(f)
        head = next(rows)
        walls = [(head.index(n), WALLS[n]) for n in WALLS if n in head]
        pairs = [(i, head.index(n[:-3] + "_fy")) for i, n in enumerate(head) if n.endswith("_fx")]
        sums = {}
        prev = None
        for r in rows:
            t = float(r[0])
            fx = fy = 0.0
            for i, (nx, ny) in walls:
                fx -= float(r[i]) * nx
                fy -= float(r[i]) * ny
            for i, j in pairs:
                fx += float(r[i])
                fy += float(r[j])
            th = roll(t)
            v = -(math.sin(th) * fx + math.cos(th) * fy)
            k = int(t // width)
            s, n = sums.get(k, (0.0, 0))
            sums[k] = (s + v, n + 1)
    cols = [head[i] for i, _ in walls] + [head[j][:-3] for _, j in pairs]
    return cols, {k: s / n for k, (s, n) in sorted(sums.items())}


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
        print(f"{run} ({', '.join(cols)}):")
        print("  " + "  ".join(f"{k * a.window:g}s {v:.0f}" for k, v in w.items()))
        line = f"  change, first to last full window: {change:+.1f} %"
        wt = weight(run)
        if wt:
            line += f"; against the weight {wt:.0f}: {w[full[0]] / wt:.3f} to {w[full[-1]] / wt:.3f}"
        print(line)


if __name__ == "__main__":
    main()
