#!/usr/bin/env python3
"""The solid guard's bias (issue 15 item 4; docs/paper-reproduction.md).

    scripts/guard_bias.py LABEL=DIR [LABEL=DIR ...] [--reference case06]

Reads each DIR/summary.csv (a finished `slosh study` of
studies/paper/table4.yaml, at any dx, with or without
physics.plate_no_penetration) and prints, per completed case: its guard
moves, the mean filtered impact peaks of the right-bulkhead force, P3 and
the bottom force, and the Table 4 ratios and score against the reference
case of the same folder (or, where the folder has none, of the first folder
that has it at the same dx; the score is the mean of the three ratios, as in
`slosh report --table4`; --reference-peaks gives them for a dx no folder
holds the reference at). One markdown table, one row per (folder, case).
"""
import argparse
import csv
import os
import sys

TERMS = ("right", "P3", "bottom")


def rows(folder):
    path = os.path.join(folder, "summary.csv")
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["status"] == "completed":
                yield r


def peaks(r):
    return [float(r[f"{t}_filtered_mean_peak"]) for t in TERMS]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folders", nargs="+", help="LABEL=DIR")
    ap.add_argument("--reference", default="case06")
    ap.add_argument("--reference-peaks", action="append", default=[], metavar="DX=RIGHT,P3,BOTTOM",
                    help="the reference's mean filtered peaks at DX, for folders that do not hold it")
    a = ap.parse_args()
    sets = []
    for spec in a.folders:
        label, _, folder = spec.partition("=")
        if not folder:
            sys.exit(f"guard_bias.py: '{spec}': expected LABEL=DIR")
        sets.append((label, list(rows(folder))))
    refs = {}  # dx -> reference peaks, the first folder that has the reference at that dx
    for spec in a.reference_peaks:
        dx, _, vals = spec.partition("=")
        refs[f"{float(dx):g}"] = [float(v) for v in vals.split(",")]
    for _, rs in sets:
        for r in rs:
            dx = f"{float(r['dx']):g}"
            if r["case"] == a.reference and dx not in refs:
                refs[dx] = peaks(r)
    print("| run set | case | dx | guard moves | F_right / (N/m) | P3 / Pa | F_bottom / (N/m) | right ratio | P3 ratio | bottom ratio | score |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for label, rs in sets:
        for r in sorted(rs, key=lambda r: r["case"]):
            p = peaks(r)
            ref = refs.get(f"{float(r['dx']):g}")
            if ref:
                ratios = [v / w for v, w in zip(p, ref)]
                rtext = " | ".join(f"{x:.3f}" for x in ratios) + f" | **{sum(ratios) / 3:.3f}**"
            else:
                rtext = "- | - | - | -"
            print(f"| {label} | {r['case']} | {float(r['dx']):g} | {r['guarded'] or '-'} | {p[0]:.0f} | {p[1]:.0f} | {p[2]:.0f} | {rtext} |")


if __name__ == "__main__":
    main()
