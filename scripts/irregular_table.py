#!/usr/bin/env python3
"""The irregular-sea design values of a set of designs, and their order.

    scripts/irregular_table.py EXTREMES_DIR [--bare case06] [--model gpd|weibull]
        [--columns P3 right bottom] [--table4 case19=0.358 case13=0.360 ...]

Reads the extremes.json that `slosh extremes` wrote for an ensemble folder
(docs/extremes.md) and prints, as markdown:

1. per design and column: the pooled MPM with its 95 % interval, the
   realisations' own MPMs (mean +- sd), at the scale the file states;
2. per design: the ratio of its pooled MPM to the bare tank's, and the same
   ratio taken realisation by realisation (the designs share their seas:
   member k of every design runs motion seed k, docs/ensembles.md), whose
   mean +- sd is the paired spread of the comparison; the score is the mean
   of the columns' ratios, as Table 4's is of its mean impact peaks;
3. the designs ordered by that score, beside an order given with --table4
   (the regular roll's scores), and whether two designs are told apart: a
   score difference larger than the quadrature sum of their paired sds
   divided by sqrt(n).
"""
import argparse
import json
import math
import pathlib
import statistics as st


def load(d):
    j = json.loads((pathlib.Path(d) / "extremes.json").read_text())
    out = {}
    for g in j["groups"]:
        cols = {}
        for c in g["columns"]:
            cols[c["column"]] = c
        cols["_members"] = g.get("members", [])
        out[g["case"]] = cols
    return out


def paired(g, case, bare, col, model):
    """Per-sea ratios of the design's own MPM to the bare tank's, matched by
    member number (member k of every case ran motion seed k); None unless
    every member of both was fitted alone."""
    def own(c):
        grp_members = g[c]["_members"]
        r = g[c][col]["realisation_spread"][model]
        v = r.get("mpm") or []
        if len(v) != len(grp_members):
            return None
        return {m.rsplit(".r", 1)[-1]: x for m, x in zip(grp_members, v)}
    d, b = own(case), own(bare)
    if d is None or b is None:
        return None
    common = sorted(set(d) & set(b))
    if len(common) < 2:
        return None
    return [d[k] / b[k] for k in common]


def fmt(v, unit):
    if v is None:
        return "-"
    if unit == "Pa":
        return f"{v / 1e3:.1f} kPa"
    return f"{v / 1e6:.3f} MN/m"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--bare", default="case06")
    ap.add_argument("--model", default="gpd", choices=["gpd", "weibull"])
    ap.add_argument("--columns", nargs="+", default=["P3", "right", "bottom"])
    ap.add_argument("--table4", nargs="*", default=[], help="case=score of the regular roll")
    a = ap.parse_args()
    g = load(a.dir)
    designs = [c for c in g if c != a.bare]
    print(f"Design values ({a.model.upper()} MPM, pooled, [95 % interval]; realisations' own MPMs mean +- sd)\n")
    print("| case | " + " | ".join(a.columns) + " |")
    print("|---|" + "---|" * len(a.columns))
    for case in [a.bare] + designs:
        cells = []
        for col in a.columns:
            c = g[case][col]
            unit = "Pa" if c["quantity"] == "pressure" else "N/m"
            m = c[a.model]["mpm"]
            r = c["realisation_spread"][a.model]
            own = f"{fmt(r['mean'], unit)} +- {fmt(r['sd'], unit)}" if r.get("n", 0) >= 2 else "-"
            cells.append(f"{fmt(m['value'], unit)} [{fmt(m['lo'], unit)}, {fmt(m['hi'], unit)}]; {own} "
                         f"({r.get('n', 0)} of {c['realisations']} fitted alone)")
        print(f"| {case} | " + " | ".join(cells) + " |")
    print()
    print("Ratios to the bare tank: pooled MPM ratio; paired (realisation by realisation, where every realisation "
          "of both was fitted alone and they ran the same seas) mean +- sd\n")
    print("| case | " + " | ".join(a.columns) + " | score (pooled) | score (paired) |")
    print("|---|" + "---|" * (len(a.columns) + 2))
    scores = {}
    for case in designs:
        cells, pooled, per_col = [], [], []
        for col in a.columns:
            c, b = g[case][col], g[a.bare][col]
            pr = c[a.model]["mpm"]["value"] / b[a.model]["mpm"]["value"]
            pooled.append(pr)
            ks = paired(g, case, a.bare, col, a.model)
            per_col.append(ks)
            cells.append(f"{pr:.3f}; -" if ks is None else f"{pr:.3f}; {st.mean(ks):.3f} +- {st.stdev(ks):.3f}")
        lengths = [len(k) for k in per_col if k is not None]
        if lengths and len(set(lengths)) == 1:
            # A column without per-sea fits counts with its pooled ratio in every sea (no spread from it).
            n = lengths[0]
            per_real = [st.mean(per_col[i][j] if per_col[i] is not None else pooled[i] for i in range(len(a.columns)))
                        for j in range(n)]
            scores[case] = (st.mean(pooled), st.mean(per_real), st.stdev(per_real), n)
            missing = [col for col, k in zip(a.columns, per_col) if k is None]
            tail = f"{scores[case][1]:.3f} +- {scores[case][2]:.3f} ({n} seas" + (
                f"; {', '.join(missing)} pooled in each)" if missing else ")")
        else:
            scores[case] = (st.mean(pooled), None, None, 0)
            tail = "- (no column fitted per sea)"
        print(f"| {case} | " + " | ".join(cells) + f" | **{scores[case][0]:.3f}** | {tail} |")
    print()
    t4 = dict(x.split("=") for x in a.table4)
    order = sorted(designs, key=lambda c: scores[c][0])
    print("Order by the pooled score" + (" beside the regular roll's" if t4 else "") + "\n")
    print("| rank | case | irregular score | " + ("regular score | " if t4 else "") + "told apart from the next |")
    print("|---|---|---|" + ("---|" if t4 else "") + "---|")
    for i, c in enumerate(order):
        nxt = order[i + 1] if i + 1 < len(order) else None
        apart = ""
        if nxt:
            d = scores[nxt][0] - scores[c][0]
            if scores[c][2] is None or scores[nxt][2] is None:
                apart = f"unknown (difference {d:.3f}; no paired spread)"
            else:
                u = math.hypot(scores[c][2] / math.sqrt(scores[c][3]), scores[nxt][2] / math.sqrt(scores[nxt][3]))
                apart = f"{'yes' if d > u else 'no'} ({d:.3f} against {u:.3f})"
        print(f"| {i + 1} | {c} | {scores[c][0]:.3f} | " + (f"{t4.get(c, '')} | " if t4 else "") + f"{apart} |")
    if t4:
        reg = sorted([c for c in designs if c in t4], key=lambda c: float(t4[c]))
        print(f"\nregular order: {', '.join(reg)}; irregular order: {', '.join(order)}")


if __name__ == "__main__":
    main()
