#!/usr/bin/env python3
"""Where a long run's pressure level goes: the fluid's pressure and volume in
its particle snapshots.

    scripts/pressure_level.py RUN_DIR [--near 2]

Reads RUN_DIR/snapshots/snap_*.csv (a run with `output.snapshot_every` and
`output.formats: [csv]`; world-frame positions, taken back to the tank's
frame with the roll and sway of RUN_DIR/motion.csv about the tank's centre,
the frame checked on the snapshot's own dummies: each must lie in a tank
wall or a plate), RUN_DIR/summary.json (the fluid's mass, the resolved
scene: dx, the tank, the baffles' plates) and prints, per snapshot:

- V/V0 - 1: the fluid's SPH volume, sum of m/rho, against the first
  snapshot's, in parts per million. With fixed masses the pressure level is
  tied to it by the equation of state: a volume gain of dV/V lowers the mean
  pressure by about rho0 c0^2 dV/V (0.625 Pa per ppm at c0 25), so a gain
  of 100 ppm is 60 Pa, 3 % of the 1760 Pa at the bottom of 0.18 m of water;
- the mean pressure of the fluid (volume-weighted), Pa: where it falls as
  the vertical load does (scripts/vertical_load_drift.py), the field itself
  loses its level; where it holds, the loads' reading drifts instead;
- the share of the fluid with negative pressure, and of that, the share
  within `--near` spacings of a baffle plate's surface;
- the mean height of the fluid's particles (tank frame), mm: with fixed
  masses and a fixed container it can fall only if the particles pack
  closer, so a fall with a falling pressure says that the density the
  particles carry no longer follows their packing;
- the fluid particles' nearest-neighbour distance (median, over dx) and
  the share closer than dx / 2: particles that pair up or clump pack
  closer without compressing, as the continuity equation sees it;
- the fluid inside a solid: in a plate's box, or past the tank's inner
  faces (particles there rest on a boundary by the guard or the plate
  no-penetration condition, not by pressure, so the pressure loads do not
  carry their weight).

A snapshot is one instant: the acoustic oscillation of a weakly
compressible fluid (period about 2 L / c0, 0.1 s here) moves these sums by
hundreds of ppm from one to the next, so read a trend over many snapshots
(`--every` reports means over that many seconds).
"""
import argparse
import csv
import json
import math
import pathlib


def plate_distance(x, y, plates):
    """Distance from (x, y) to the nearest plate box (0 inside)."""
    best = math.inf
    for x0, y0, x1, y1 in plates:
        dx = max(x0 - x, 0.0, x - x1)
        dy = max(y0 - y, 0.0, y - y1)
        best = min(best, math.hypot(dx, dy))
    return best


def nearest(points, dx):
    """Each point's distance to its nearest other point, over dx."""
    cells = {}
    for i, (x, y) in enumerate(points):
        cells.setdefault((int(x // dx), int(y // dx)), []).append(i)
    out = []
    for i, (x, y) in enumerate(points):
        cx, cy, best = int(x // dx), int(y // dx), math.inf
        for a in (-1, 0, 1):
            for b in (-1, 0, 1):
                for j in cells.get((cx + a, cy + b), []):
                    if j != i:
                        best = min(best, math.hypot(points[j][0] - x, points[j][1] - y))
        out.append(min(best, 2 * dx) / dx)  # an isolated particle counts as 2 dx
    return out


def motion_at(run):
    """t -> (roll in radians, sway) from motion.csv, by the nearest row."""
    with open(run / "motion.csv") as f:
        rows = csv.reader(f)
        head = next(rows)
        it, ir, isw = head.index("t"), head.index("roll_deg"), head.index("sway")
        table = [(float(r[it]), math.radians(float(r[ir])), float(r[isw])) for r in rows]
    step = table[1][0] - table[0][0]

    def at(t):
        k = min(max(int(round((t - table[0][0]) / step)), 0), len(table) - 1)
        return table[k][1], table[k][2]

    return at


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--near", type=float, default=2.0, help="spacings from a plate that count as near it (default 2)")
    ap.add_argument("--every", type=float, default=0.0, help="report means over windows of this many seconds (default: each snapshot)")
    a = ap.parse_args()
    run = pathlib.Path(a.run)
    s = json.loads((run / "summary.json").read_text())
    scene = s["resolved_scene"]
    dx = scene["dx"]
    plates = [p for b in scene.get("baffles", []) for p in b["plates"]]
    length, height = scene["tank"]["length"], scene["tank"]["height"]
    centre = scene["motion"].get("centre") or [length / 2, height / 2]
    motion = motion_at(run)

    def in_solid(x, y):
        return not (0.0 < x < length and 0.0 < y < height) or (plates and plate_distance(x, y, plates) == 0.0)

    def frame(theta, sway, sign):
        c, sn = math.cos(theta), sign * math.sin(theta)

        def to_tank(x, y):
            rx, ry = x - centre[0] - sway, y - centre[1]
            return centre[0] + c * rx + sn * ry, centre[1] - sn * rx + c * ry

        return to_tank
    n = s["fluid_particles"]
    m = s["health"]["fluid_mass_initial"] / n
    snaps = sorted((run / "snapshots").glob("snap_*.csv"))
    if not snaps:
        raise SystemExit(f"{run}: no snapshots/snap_*.csv (run with output.snapshot_every and output.formats: [csv])")
    every = scene["output"]["snapshot_every"]
    rows = []
    for k, f in enumerate(snaps):
        vol = pv = 0.0
        neg = near = inside = 0
        ysum = 0.0
        pts = []
        with open(f) as fh:
            table = list(csv.DictReader(fh))
        theta, sway = motion(k * every)
        to_tank = None
        for sign in (1.0, -1.0):
            tt = frame(theta, sway, sign)
            if all(in_solid(*tt(float(r["x"]), float(r["y"]))) for r in table if r["kind"] != "fluid"):
                to_tank = tt
                break
        if to_tank is None:
            raise SystemExit(f"{f}: no frame puts every dummy in a wall or a plate (roll {math.degrees(theta):g} deg)")
        for r in table:
                if r["kind"] != "fluid":
                    continue
                rho, p = float(r["rho"]), float(r["p"])
                x, y = to_tank(float(r["x"]), float(r["y"]))
                ysum += y
                pts.append((x, y))
                if in_solid(x, y):
                    inside += 1
                v = m / rho
                vol += v
                pv += p * v
                if p < 0:
                    neg += 1
                    if plates and plate_distance(x, y, plates) < a.near * dx:
                        near += 1
        d = sorted(nearest(pts, dx))
        rows.append((k * every, vol, pv / vol, neg, near, inside, ysum / n, d[len(d) // 2], sum(v < 0.5 for v in d) / len(d)))
    width = a.every if a.every > 0 else every
    groups = {}
    for r in rows:
        groups.setdefault(int(round(r[0] / width, 9)), []).append(r)
    v0 = rows[0][1]
    print(f"| t / s (window {width:g} s) | snapshots | V/V0 - 1 / ppm | mean p / Pa | mean height / mm | nearest neighbour / dx | < dx/2 | p < 0 | of which near a plate | inside a solid |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for g, rs in sorted(groups.items()):
        k = len(rs)
        vol = sum(r[1] for r in rs) / k
        p = sum(r[2] for r in rs) / k
        neg = sum(r[3] for r in rs)
        near = sum(r[4] for r in rs)
        tail = f"{neg / (n * k):.3%} | {near / neg:.0%}" if neg else "0 | -"
        ins = sum(r[5] for r in rs) / k
        ym = 1000.0 * sum(r[6] for r in rs) / k
        nn = sum(r[7] for r in rs) / k
        close = sum(r[8] for r in rs) / k
        print(f"| {rs[0][0]:g} | {k} | {1e6 * (vol / v0 - 1):+.0f} | {p:.1f} | {ym:.1f} | {nn:.3f} | {close:.2%} | {tail} | {ins:.1f} ({ins / n:.2%}) |")


if __name__ == "__main__":
    main()
