#!/usr/bin/env python3
"""Simulated makespan of a finished study on R ranks (docs/cluster.md).

    scripts/cluster_makespan.py DIR [--ranks 1 8 64 512]

Reads DIR/summary.csv (one row per case or ensemble member, as slosh study
writes it) and replays the farm's scheduling rule (studies/cluster.hpp):
the cases in order of particles x steps, costliest first; each goes to the
slot that frees up first (rank 0's local slot and one per other rank, so R
ranks are R slots). A case's time is its measured wall_seconds, so the
result is what the same study would take on R ranks of the machine that ran
it, with no start-up or filesystem cost. The lower bound is the longest
case, the upper the serial sum.
"""
import argparse
import csv
import heapq
import sys


def makespan(costs, times, ranks):
    order = sorted(range(len(times)), key=lambda k: -costs[k])  # stable: study order among equals
    free = [0.0] * ranks
    heapq.heapify(free)
    end = 0.0
    for k in order:
        t0 = heapq.heappop(free)
        t1 = t0 + times[k]
        end = max(end, t1)
        heapq.heappush(free, t1)
    return end


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 8, 64, 512])
    a = ap.parse_args()
    rows = list(csv.DictReader(open(f"{a.dir}/summary.csv")))
    done = [r for r in rows if r.get("status") in ("completed", "unstable") and r.get("wall_seconds")]
    if not done:
        sys.exit(f"{a.dir}/summary.csv: no finished case with a wall time")
    times = [float(r["wall_seconds"]) for r in done]
    costs = [float(r["particles"]) * float(r["steps"]) for r in done]
    serial = sum(times)
    print(f"{a.dir}: {len(done)} finished runs, serial {serial:.1f} s, longest {max(times):.1f} s\n")
    print("| ranks | makespan / s | speed-up | efficiency |")
    print("|---|---|---|---|")
    for r in a.ranks:
        m = makespan(costs, times, r)
        print(f"| {r} | {m:.1f} | {serial / m:.2f} | {serial / m / r:.0%} |")


if __name__ == "__main__":
    main()
