#!/usr/bin/env python3
"""A trade-off's answer as Markdown tables, from its front.json (docs/tradeoff.md).

    python3 scripts/front_table.py out/tradeoff_paper
"""
import json
import sys


def fmt(v, digits=4):
    return "-" if v is None else f"{v:.{digits}g}"


def params(p):
    return " ".join(f"{k}={fmt(v)}" for k, v in sorted(p.get("params", {}).items()))


def main(folder):
    f = json.load(open(f"{folder}/front.json"))
    by_n = {d["journal_n"]: d for d in f["designs"]}
    # The front may hold a compared paper case (no params, a label): name it by its label.
    label = {d["journal_n"]: d["label"] for d in f["paper"] if "journal_n" in d}
    def who(n):
        d = by_n.get(n)
        return f"{d['family']} {params(d)}" if d else label.get(n, "a compared case")
    print(f"Budgets (search dx {f['search_dx']}, fine dx {f['fine_dx']}; score: the bare tank 1, lower is better):\n")
    print("| budget | m²/m | recommended | material m²/m | score (search) | ± | score (fine) |")
    print("|---|---|---|---|---|---|---|")
    for b in f["budgets"]:
        d = by_n.get(b["recommended"])
        if d is None:
            print(f"| {b['label']} | {fmt(b['material_area'])} | none | | | | |")
            continue
        print(f"| {b['label']} | {fmt(b['material_area'])} | {d['family']} {params(d)} | {fmt(d['material']['area'])} | "
              f"{fmt(d['objective'])} | {fmt(d['uncertainty'], 2)} ({d['uncertainty_source']}) | {fmt(d.get('fine_objective'))} |")
    print("\nThe front (non-dominated searched designs):\n")
    print("| journal n | family | parameters | material m²/m | score | score (fine) |")
    print("|---|---|---|---|---|---|")
    for d in f["front"]:
        print(f"| {d['journal_n']} | {d['family']} | {params(d) or label.get(d['journal_n'], '')} | {fmt(d['material']['area'])} | {fmt(d['objective'])} | "
              f"{fmt(d.get('fine_objective'))} |")
    print("\nThe paper's designs in the same scene at the search dx:\n")
    print("| case | family | material m²/m | score | score (fine) | dominated by (journal n) |")
    print("|---|---|---|---|---|---|")
    for d in f["paper"]:
        dom = d.get("dominated_by")
        dom_text = "not dominated" if dom is None else f"{dom} ({who(dom)})"
        print(f"| {d['label']} | {d['family']} | {fmt(d['material']['area'])} | {fmt(d['objective'])} | "
              f"{fmt(d.get('fine_objective'))} | {dom_text} |")
    held = f["fine"]
    print(f"\nFront at the fine dx: {'held' if held['holds'] else 'did not hold' if held['holds'] is not None else 'not checked'} "
          f"({held['rerun']} re-run designs, {len(held['dropped'])} dominated there). "
          f"Solver runs {f['evaluations']['solver_runs']}, solver time {f['solver_seconds'] / 60:.1f} min.")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/tradeoff_paper")
