#!/usr/bin/env python3
"""Simulated makespan of a finished optimization or trade-off on R ranks (docs/cluster.md).

    scripts/search_makespan.py DIR/journal.jsonl [--ranks 1 8 64 512] [--times SEARCH_S FINE_S]

Replays the journal (in the serial order every run leaves it in) through the
rules `slosh optimize` and `slosh tradeoff` follow under MPI
(optimize/src/search.cpp and optimize/src/evaluations.cpp, driver.cpp, tradeoff.cpp; studies/cluster.hpp):

- stages run one after another: the bare tank; each search (an optimization
  has one, a trade-off one per budget, smallest first); the compared cases;
  the fine reference; the fine re-runs with the fine comparisons;
- in a search, each design space is a chain: its evaluations one after
  another (NLopt proposes the next design from the last result), the spaces
  side by side; the surrogate search's designs of one batch (the same
  `model.batch`, optimizer.algorithm gp) are one step of the chain, run
  side by side;
- an evaluation's runs (excitations x replicas) go out together; the
  compared cases, and the fine re-runs, are all independent evaluations;
- R ranks are R slots (rank 0's local slot and one per other rank); a free
  slot takes the oldest waiting run (the pump serves the batches in the
  order they were submitted).

A run's time is its share of its entry's `seconds` (the sum of its runs'
wall times), so the result is what the same search would take on R ranks of
the machine that ran it, without start-up or filesystem costs. An entry
that reused another's run (`same_run_as`) or was refused (`invalid`) costs
nothing. The lower bound is the longest chain of each stage, summed.

--times gives every search run and every fine run that time instead: the
shape of a study from a quick journal (the same study at a coarse dx),
the run times from elsewhere (a measured run of each fidelity). --replicas N
makes every evaluation N times as many runs of the same time: the same
study run as ensembles (--replicas N on the command line).
"""
import argparse
import heapq
import json
import sys


def stages_of(entries, times=None, replicas=1):
    """[(name, [chain, ...])], a chain a list of evaluations, an evaluation a list of run times."""
    stages = []
    cur = None  # (name, key, chains-by-key)

    def flush():
        if cur is not None:
            stages.append((cur[0], list(cur[2].values())))

    last_space = None
    last_batch = {}  # space -> the gp batch of its last design entry
    for e in entries:
        kind, fid = e.get("kind"), e.get("fidelity")
        runs = len(e.get("scene_hashes") or []) or 1
        cost = 0.0 if (e.get("status") == "invalid" or "same_run_as" in e) else float(e.get("seconds", 0.0))
        if times and cost > 0:
            cost = runs * (times[1] if fid == "fine" else times[0])
        evaluation = [cost / runs] * (runs * replicas) if cost > 0 else []
        if kind == "design":
            space = e.get("space", 0)
            # A search is a run of design entries; a trade-off's next budget
            # starts again at space 0 (its spaces in order, each once).
            new_search = cur is None or cur[1] != "search" or (last_space is not None and space < last_space)
            last_space = space
            if new_search:
                last_batch = {}
                flush()
                cur = (f"search {sum(1 for s in stages if s[0].startswith('search')) + 1}", "search", {})
            chain = cur[2].setdefault(space, [])
            batch = (e.get("model") or {}).get("batch")
            if batch is not None and chain and last_batch.get(space) == batch:
                chain[-1] = chain[-1] + evaluation   # the same batch: its runs go out together
            else:
                chain.append(evaluation)
            last_batch[space] = batch
            continue
        last_space = None
        stage = {("reference", "search"): "bare tank", ("compare", "search"): "compared cases",
                 ("reference", "fine"): "fine reference", ("fine", "fine"): "fine re-runs",
                 ("compare", "fine"): "fine re-runs"}.get((kind, fid), f"{kind} ({fid})")
        if cur is None or cur[0] != stage:
            flush()
            cur = (stage, stage, {})
        # Independent evaluations: each its own chain of one.
        cur[2][len(cur[2])] = [evaluation]
    flush()
    return stages


def simulate(chains, slots):
    """Makespan of one stage: chains side by side, each evaluation's runs at once, FIFO slots."""
    free = slots
    t = 0.0
    waiting = []          # (submit order, chain, run time) in submission order
    running = []          # heap of (end time, chain)
    left = {}             # chain -> runs of its current evaluation still to finish
    pos = [0] * len(chains)
    order = 0

    def submit(c):
        nonlocal order
        while pos[c] < len(chains[c]) and not chains[c][pos[c]]:
            pos[c] += 1   # evaluations that ran nothing
        if pos[c] >= len(chains[c]):
            return
        ev = chains[c][pos[c]]
        left[c] = len(ev)
        for rt in ev:
            waiting.append((order, c, rt))
            order += 1

    for c in range(len(chains)):
        submit(c)
    waiting.sort()
    while waiting or running:
        while free > 0 and waiting:
            _, c, rt = waiting.pop(0)
            heapq.heappush(running, (t + rt, c))
            free -= 1
        t, c = heapq.heappop(running)
        free += 1
        left[c] -= 1
        if left[c] == 0:
            pos[c] += 1
            submit(c)
    return t


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("journal")
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 8, 64, 512])
    ap.add_argument("--times", type=float, nargs=2, metavar=("SEARCH_S", "FINE_S"),
                    help="every search run and every fine run takes this long (s)")
    ap.add_argument("--replicas", type=int, default=1, help="every evaluation as this many runs")
    a = ap.parse_args()
    with open(a.journal) as f:
        entries = [json.loads(l) for l in f if l.strip()]
    stages = stages_of(entries, a.times, a.replicas)
    serial = sum(rt for _, chains in stages for ch in chains for ev in ch for rt in ev)
    bound = sum(max((sum(max(ev) if ev else 0.0 for ev in ch) for ch in chains), default=0.0) for _, chains in stages)
    print(f"{a.journal}: {len(entries)} entries, {sum(len(ev) for _, chains in stages for ch in chains for ev in ch)} "
          f"solver runs, {serial:.0f} s of solver time")
    for name, chains in stages:
        runs = sum(len(ev) for ch in chains for ev in ch)
        width = max((max((len(ev) for ev in ch), default=0) for ch in chains), default=0)
        print(f"  {name}: {len(chains)} chain(s), {runs} runs, at most {len(chains) * width} at once")
    print("| ranks | makespan / s | speed-up | efficiency |")
    print("|---|---|---|---|")
    for r in a.ranks:
        m = sum(simulate(chains, r) for _, chains in stages)
        print(f"| {r} | {m:.0f} | {serial / m:.2f} | {serial / m / r:.2f} |")
    print(f"lower bound (the longest chain of each stage, summed): {bound:.0f} s, speed-up at most {serial / bound:.2f}")


if __name__ == "__main__":
    sys.exit(main())
