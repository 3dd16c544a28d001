#!/usr/bin/env python3
"""Time to solution on the DualSPHysics comparison tank (issue 18,
docs/performance.md): studies/bench/dsph_tank.yaml at several sound speeds and
CFL numbers, each run REPEAT times at 2 threads, against DualSPHysics v5.0's
22.6-24.8 s for the same tank. The accuracy columns compare each variant with the
first (c0 = 25 m/s, CFL 0.2: the solver's defaults): the largest difference of
the two wall probes' pressures averaged over 25 ms windows (the raw samples
near a wall carry the acoustic noise of weak compressibility, which differs
between sound speeds by design), in units of the still-water pressure
rho0 g depth, and the largest difference of the two gauges' free surface, in dx.

  scripts/time_to_solution.py [--repeat 3] [--slosh PATH] [--out DIR]
  (run it on an idle machine: it times wall clock)
"""
import argparse, csv, json, os, statistics, subprocess, sys

ap = argparse.ArgumentParser()
ap.add_argument("--repeat", type=int, default=3)
ap.add_argument("--slosh", default=os.environ.get("SLOSH", "slosh"))
ap.add_argument("--out", default="out/time_to_solution")
ap.add_argument("--threads", type=int, default=2)
args = ap.parse_args()
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
scene = os.path.join(root, "studies", "bench", "dsph_tank.yaml")
# DualSPHysics' own sound speed for this tank: coefsound 20 x sqrt(g x still-water depth)
c0_dsph = round(20 * (9.8 * 0.093) ** 0.5, 2)
variants = [(25.0, 0.2), (25.0, 0.3), (c0_dsph, 0.2), (c0_dsph, 0.3)]
DSPH = (22.6, 24.8)


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    return {h: [float(r[k]) for r in rows[1:]] for k, h in enumerate(head)}


results = []
for c0, cfl in variants:
    walls = []
    for r in range(args.repeat):
        d = os.path.join(args.out, f"c0_{c0}_cfl_{cfl}")
        subprocess.run([args.slosh, "--threads", str(args.threads), "run", scene, "--set", f"physics.c0={c0}",
                        "--set", f"time.cfl={cfl}", "--out", d, "--quiet"], check=True, stdout=subprocess.DEVNULL)
        s = json.load(open(os.path.join(d, "summary.json")))
        walls.append(s["wall_seconds"])
    results.append((c0, cfl, s, walls, read_csv(os.path.join(d, "probes.csv")), read_csv(os.path.join(d, "gauges.csv"))))

def windows(t, v, w=0.025, end=0.2):
    out = []
    for k in range(int(round(end / w))):
        sel = [x for tt, x in zip(t, v) if k * w <= tt < (k + 1) * w]
        out.append(sum(sel) / len(sel))
    return out


ref = results[0]
p_still = 1000 * 9.8 * 0.093
print(f"| c0 / (m/s) | CFL | steps | particles | wall / s, median (min-max) of {args.repeat} | DualSPHysics / this | "
      "max speed / (m/s) | largest 25-ms wall-pressure difference / (rho0 g d) | largest 25-ms surface difference / dx |")
print("|---|---|---|---|---|---|---|---|---|")
for c0, cfl, s, walls, pr, ga in results:
    dp = max(abs(a - b) for k in ("P1", "P2")
             for a, b in zip(windows(pr["t"], pr[k]), windows(ref[4]["t"], ref[4][k]))) / p_still
    dg = max(abs(a - b) for k in ("G1", "G2")
             for a, b in zip(windows(ga["t"], ga[k]), windows(ref[5]["t"], ref[5][k]))) / s["dx"]
    med = statistics.median(walls)
    print(f"| {c0:g} | {cfl:g} | {s['steps']} | {s['particles']} | {med:.2f} ({min(walls):.2f}-{max(walls):.2f}) | "
          f"{DSPH[0] / med:.1f}-{DSPH[1] / med:.1f}x | {s['health']['max_speed']:.3f} | {dp:.4f} | {dg:.3f} |")
