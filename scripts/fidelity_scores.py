#!/usr/bin/env python3
"""Scores and ranking of a study's designs under fidelity variants, and how
the score converges with the number of periods run (issue 32, items 2-3).

    scripts/fidelity_scores.py [--bare case06] [--terms P1 P3 right left bottom] BASELINE_DIR VARIANT_DIR ...
    scripts/fidelity_scores.py --length [--from-periods K] [--bare case06] DIR ...

Each DIR is a `slosh study ... --replicas N` folder (members CASE.rNN, or a
plain CASE folder for a single run). The score is the searches' objective
(single_vertical.yaml): the mean over the terms P1, P3 (probes) and right,
left, bottom (loads) of the member's mean filtered impact peak
(docs/peaks.md) divided by the bare tank's, the bare tank's mean over its
members in the same folder (a term with no impact reads 0, as the run's own
mean_peak does). Per design the members' mean +- sd. Folders of a study with
conditions (CASE@CONDITION, docs/envelope.md) are scored condition by
condition against BARE@CONDITION; --terms sets the terms (the envelope's are
P1 right left bottom).

Variant mode prints, as markdown, per folder: every design's score, its
difference from the baseline folder in units of the difference's standard
error (the two sds over sqrt(n) in quadrature), the order of the designs
and whether it is the baseline's, the largest density variation and fluid
speed any member reached (health.max_density_variation, health.max_speed),
steps and run time.

Length mode recomputes each member's mean peaks over the impacts whose peak
lies in the first n excitation periods after the first K (K = 0: from the
start; a ramped run's K is its ramp), n = 2 .. the run's length, and
prints the score per design and n (the bare tank's column is its own
members' spread about their mean: the reference every score is divided by).
A design's score has settled at n when it, and every longer n, is within
twice the full run's score uncertainty: its replicas' standard error and
the bare mean's (the score times the bare column's sd over sqrt(members))
in quadrature. It is consistent with the full run at n when the full run's
score lies within twice the n-period score's own uncertainty (the same sum
at n periods). The order of the designs is checked against the full run's.
"""
import argparse
import json
import math
import pathlib
import re
import statistics as st

PROBES = ["P1", "P3"]
LOADS = ["right", "left", "bottom"]
TERMS = PROBES + LOADS


def members(d):
    """case -> list of summary dicts (completed members only), and unstable members."""
    out, bad = {}, {}
    for p in sorted(pathlib.Path(d).iterdir()):
        f = p / "summary.json"
        if not p.is_dir() or not f.exists():
            continue
        m = re.fullmatch(r"(.+?)(?:\.r(\d+))?", p.name)
        case = m.group(1)
        s = json.loads(f.read_text())
        if s.get("status") != "completed":
            bad.setdefault(case, []).append(f"{p.name}: {s.get('diagnosis', s.get('status'))}")
            continue
        out.setdefault(case, []).append(s)
    return out, bad


def impacts(s, term):
    sec = s["probes"] if term in s["probes"] else s["loads"]
    return sec[term]["filtered"]["impacts"]


def mean_peaks(s, t_max=None, t_min=0.0):
    v = {}
    for term in TERMS:
        xs = [i["value"] for i in impacts(s, term) if i["t"] >= t_min and (t_max is None or i["t"] < t_max)]
        # No impact in the window: 0, as the run's own mean_peak reads it.
        v[term] = sum(xs) / len(xs) if xs else 0.0
    return v


def bare_of(case, bare):
    return bare + case[case.index("@"):] if "@" in case else bare


def scores(ms, bare, t_max=None, t_min=0.0):
    """case -> list of member scores."""
    refs = {}
    for b_case in {bare_of(c, bare) for c in ms}:
        if b_case not in ms:
            continue
        b = [mean_peaks(s, t_max, t_min) for s in ms[b_case]]
        refs[b_case] = {t: sum(x[t] for x in b) / len(b) for t in TERMS}
    out = {}
    for case, ss in ms.items():
        ref = refs.get(bare_of(case, bare))
        if ref is None:
            continue
        out[case] = []
        for s in ss:
            v = mean_peaks(s, t_max, t_min)
            out[case].append(sum(v[t] / ref[t] for t in ref) / len(ref))
    return out


def ms_sd(xs):
    if not xs or any(x != x for x in xs):
        return (float("nan"), float("nan"))
    return (st.mean(xs), st.stdev(xs) if len(xs) > 1 else float("nan"))


def order(sc, bare):
    """The designs by score, condition by condition."""
    conds = sorted({c[c.index("@"):] if "@" in c else "" for c in sc})
    out = []
    for k in conds:
        cs = [(c, st.mean(v)) for c, v in sc.items() if (c[c.index("@"):] if "@" in c else "") == k and c != bare_of(c, bare)]
        out += [c for c, _ in sorted(cs, key=lambda x: x[1])]
    return out


def health(ss, key):
    vals = [s["health"].get(key) for s in ss if s["health"].get(key) is not None]
    return max(vals) if vals else None


def variants(dirs, bare):
    base_ms, _ = members(dirs[0])
    base = scores(base_ms, bare)
    base_order = order(base, bare)
    for d in dirs:
        ms, bad = members(d)
        sc = scores(ms, bare)
        o = order(sc, bare)
        print(f"## {d}\n")
        print("| design | score (mean +- sd, n) | vs baseline / SE | largest rho variation | fastest particle / (m/s) | guard moves | steps | run / s |")
        print("|---|---|---|---|---|---|---|---|")
        for case in sorted(ms):
            m, sd = ms_sd(sc[case])
            n = len(sc[case])
            z = ""
            if case in base and d != dirs[0] and case != bare_of(case, bare):
                bm, bsd = ms_sd(base[case])
                se = math.sqrt((sd if sd == sd else 0) ** 2 / n + (bsd if bsd == bsd else 0) ** 2 / len(base[case]))
                z = f"{m - bm:+.4f} ({(m - bm) / se:+.1f})" if se > 0 else f"{m - bm:+.4f}"
            dv = health(ms[case], "max_density_variation")
            sp = health(ms[case], "max_speed")
            g = sum(s["health"].get("guarded", 0) for s in ms[case])
            steps = st.mean(s["steps"] for s in ms[case])
            wall = st.median(s["wall_seconds"] for s in ms[case])
            print(f"| {case} | {m:.4f} +- {sd:.4f} ({n}) | {z} | {'-' if dv is None else f'{100 * dv:.2f} %'} "
                  f"| {sp:.2f} | {g} | {steps:.0f} | {wall:.1f} |")
        for case, why in bad.items():
            for w in why:
                print(f"| {case} | unstable: {w} | | | | | | |")
        print(f"\norder: {' < '.join(o)}" + ("" if d == dirs[0] else f" ({'same as' if o == base_order else 'NOT'} the baseline's)"))
        print()


def length(dirs, bare, K):
    for d in dirs:
        ms, bad = members(d)
        T = ms[bare][0]["excitation_period"]
        t_end = ms[bare][0]["t_end"]
        t0 = K * T
        N = int(round((t_end - t0) / T))
        full = scores(ms, bare, None, t0)
        full_order = order(full, bare)
        print(f"## {d} (period {T:.4f} s, {N} periods measured" + (f" after the first {K}" if K else "") + ")\n")
        cases = sorted(ms)
        print("| periods | " + " | ".join(cases) + " | order as the full run's |")
        print("|---|" + "---|" * len(cases) + "---|")
        rows = {}
        for n in range(2, N + 1):
            sc = scores(ms, bare, t0 + n * T + 1e-9 if n < N else None, t0)
            rows[n] = sc
            cells = []
            for c in cases:
                m, sd = ms_sd(sc[c])
                cells.append(f"{m:.4f} +- {sd:.4f}")
            print(f"| {n} | " + " | ".join(cells) + f" | {'yes' if order(sc, bare) == full_order else 'no'} |")
        def uncertainty(sc, c):
            m, sd = ms_sd(sc[c])
            _, b = ms_sd(sc[bare])
            u_own = sd / math.sqrt(len(sc[c])) if sd == sd else 0.0
            u_ref = m * b / math.sqrt(len(sc[bare])) if b == b else 0.0
            return math.hypot(u_own, u_ref)

        settled = {}
        _, bsd = ms_sd(full[bare])
        nb = len(full[bare])
        for c in cases:
            if c == bare:
                continue
            fm, fsd = ms_sd(full[c])
            u_own = fsd / math.sqrt(len(full[c])) if fsd == fsd else 0.0
            u_ref = fm * bsd / math.sqrt(nb) if bsd == bsd else 0.0
            tol = 2 * math.hypot(u_own, u_ref)
            s_at = None
            for n in range(N, 1, -1):
                if abs(st.mean(rows[n][c]) - fm) <= tol:
                    s_at = n
                else:
                    break
            consistent = None
            for n in range(N, 1, -1):
                if abs(st.mean(rows[n][c]) - fm) <= 2 * uncertainty(rows[n], c):
                    consistent = n
                else:
                    break
            settled[c] = (s_at, tol, consistent)
        print()
        for c, (n, tol, k) in settled.items():
            print(f"- {c}: within {tol:.4f} (twice the full run's score uncertainty) from {n} periods on; "
                  f"the full run's score within twice the shorter run's own uncertainty from {k} periods on")
        first_order = next((n for n in range(2, N + 1) if all(order(rows[k], bare) == full_order for k in range(n, N + 1))), None)
        print(f"- the full run's order ({' < '.join(full_order)}) holds from {first_order} periods on")
        for case, why in bad.items():
            for w in why:
                print(f"- unstable: {w}")
        print()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--bare", default="case06")
    ap.add_argument("--length", action="store_true")
    ap.add_argument("--from-periods", type=float, default=0.0)
    ap.add_argument("--terms", nargs="+", default=PROBES + LOADS)
    a = ap.parse_args()
    global TERMS
    TERMS = a.terms
    if a.length:
        length(a.dirs, a.bare, a.from_periods)
    else:
        variants(a.dirs, a.bare)


if __name__ == "__main__":
    main()
