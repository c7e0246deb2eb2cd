"""CMA-ES against the paper's distributed GA, on the same evaluation budget.

For each network type and seed, one CMA-ES run (the `cma` package, default population
size) searches the type's flat encoding (`gaswalk.Encoding`: the box of the genes' ranges)
for 20,100 trials, the budget of one GA run (100 initial evaluations + 200 generations of
100). Every run's trials go through one `gaswalk.Evaluator` call per generation, all seeds
together, so the SIMD lanes fill as in a study. The GA's runs are the committed study in
docs/results (same body, same trial, same fitness).

    pip install ./python cma
    python docs/examples/cma_vs_ga.py                 # 6R and 1R, seeds 0-9 (docs/examples/cma_vs_ga.md)
    python docs/examples/cma_vs_ga.py --smoke         # a few hundred trials, to a temporary folder

Per run: the peak (best trial of the run) and the final best (best trial of the last full
generation: CMA-ES's counterpart of the GA's fittest cell of the final population), and
the wall time. Per type: medians and a two-sided Mann-Whitney U test on the ten peaks and
on the ten final bests (exact distribution; no ties occur in these fitnesses).
"""

import argparse
import csv
import io
import json
import os
import sys
import tempfile
import time
from math import comb
from pathlib import Path

import numpy as np

import gaswalk

REPO = Path(__file__).resolve().parents[2]
GA_BUDGET = 100 + 200 * 100


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        seeds.extend(range(int(lo), int(hi or lo) + 1))
    return seeds


def mann_whitney_p(a, b):
    """Two-sided exact p of the Mann-Whitney U test (no ties), as gaswalk's report computes it."""
    pooled = sorted([(v, 0) for v in a] + [(v, 1) for v in b])
    values = [v for v, _ in pooled]
    if len(set(values)) != len(values):
        raise ValueError("tied fitnesses: the exact test does not apply")
    n, m = len(a), len(b)
    rank_sum = sum(r + 1 for r, (_, who) in enumerate(pooled) if who == 0)
    u = rank_sum - n * (n + 1) // 2
    # counts[k] = number of arrangements with U = k (recursion on the largest element)
    counts = {(0, 0): [1]}

    def dist(i, j):
        if (i, j) in counts:
            return counts[(i, j)]
        out = [0] * (i * j + 1)
        if i > 0:  # the largest element is from a: it beats all j of b
            for k, c in enumerate(dist(i - 1, j)):
                out[k + j] += c
        if j > 0:
            for k, c in enumerate(dist(i, j - 1)):
                out[k] += c
        counts[(i, j)] = out
        return out

    d = dist(n, m)
    total = comb(n + m, n)
    lo = sum(d[: min(u, n * m - u) + 1])
    return min(1.0, 2.0 * lo / total)


def cma_runs(type_id, seeds, budget):
    """One CMA-ES run per seed, evaluated together; per seed: peak, its evaluation, final best."""
    import cma

    enc = gaswalk.Encoding(type_id)
    ev = gaswalk.Evaluator(type_id)
    span = enc.upper - enc.lower
    runs = {}
    for s in seeds:
        x0 = np.random.default_rng(s).uniform(enc.lower, enc.upper)
        es = cma.CMAEvolutionStrategy(
            x0,
            0.25,
            {
                "bounds": [list(enc.lower), list(enc.upper)],
                "CMA_stds": list(span),
                "seed": s + 1,  # cma's seed 0 means "from the clock"
                "verbose": -9,
                "maxfevals": budget,
                "tolfun": 0,
                "tolflatfitness": 10**9,
                "tolstagnation": 10**9,
                "tolx": 0,
                "tolfunhist": 0,
            },
        )
        runs[s] = {"es": es, "used": 0, "peak": -np.inf, "peak_at": -1, "final": -np.inf}
    start = time.perf_counter()
    while True:
        batch = []  # (seed, points, tell?)
        for s, r in runs.items():
            left = budget - r["used"]
            if left <= 0:
                continue
            pts = r["es"].ask()
            full = len(pts) <= left
            batch.append((s, pts if full else pts[:left], full))
        if not batch:
            break
        x = np.array([p for _, pts, _ in batch for p in pts], dtype=np.float64)
        keys = [(s, runs[s]["used"] + i) for s, pts, _ in batch for i in range(len(pts))]
        fit = ev.evaluate(x, weights_keys=keys).astype(np.float64)
        at = 0
        for s, pts, full in batch:
            r = runs[s]
            f = fit[at : at + len(pts)]
            at += len(pts)
            best = int(np.argmax(f))
            if f[best] > r["peak"]:
                r["peak"], r["peak_at"] = float(f[best]), r["used"] + best
            r["used"] += len(pts)
            if full:
                r["es"].tell(pts, list(-f))  # cma minimises
                r["final"] = float(f.max())
    elapsed = time.perf_counter() - start
    return runs, elapsed, runs[seeds[0]]["es"].popsize, enc.dim


def ga_runs(results, type_id, seeds):
    out = {}
    for s in seeds:
        d = results / "runs" / type_id / f"seed{s}"
        peak = json.loads((d / "peak.json").read_text())["fitness"]
        final = json.loads((d / "final_best.json").read_text())["fitness"]
        out[s] = (peak, final)
    return out


def write_atomic(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(fd, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--types", default="6R,1R")
    ap.add_argument("--seeds", default="0-9")
    ap.add_argument("--budget", type=int, default=GA_BUDGET, help="trials per run (default: one GA run's)")
    ap.add_argument("--results", type=Path, default=REPO / "docs/results", help="the GA study to compare with")
    ap.add_argument("--out", type=Path, default=REPO / "docs/examples/cma_vs_ga")
    ap.add_argument("--smoke", action="store_true", help="300 trials, seeds 0-1, into a temporary folder")
    a = ap.parse_args(argv)
    if a.smoke:
        a.budget, a.seeds = 300, "0-1"
        a.out = Path(tempfile.mkdtemp()) / "cma_vs_ga"
    seeds = parse_seeds(a.seeds)
    types = [t.strip() for t in a.types.split(",")]
    if a.budget < 1:
        ap.error("--budget must be at least 1")
    rows, summary = [], []
    for t in types:
        runs, elapsed, popsize, dim = cma_runs(t, seeds, a.budget)
        ga = ga_runs(a.results, t, seeds)
        for s in seeds:
            r = runs[s]
            rows.append([t, s, r["used"], f"{r['peak']:.6f}", r["peak_at"], f"{r['final']:.6f}",
                         f"{ga[s][0]:.6f}", f"{ga[s][1]:.6f}"])
        cp = [runs[s]["peak"] for s in seeds]
        cf = [runs[s]["final"] for s in seeds]
        gp = [ga[s][0] for s in seeds]
        gf = [ga[s][1] for s in seeds]
        summary.append({
            "type": t, "dim": dim, "popsize": popsize, "seconds": elapsed,
            "cma_peak": float(np.median(cp)), "ga_peak": float(np.median(gp)),
            "p_peak": mann_whitney_p(cp, gp) if len(seeds) > 1 else float("nan"),
            "cma_final": float(np.median(cf)), "ga_final": float(np.median(gf)),
            "p_final": mann_whitney_p(cf, gf) if len(seeds) > 1 else float("nan"),
        })
        print(f"{t}: CMA-ES median peak {summary[-1]['cma_peak']:.3f} m, GA {summary[-1]['ga_peak']:.3f} m "
              f"({elapsed:.0f} s for {len(seeds)} runs of {a.budget} trials)", file=sys.stderr)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["type", "seed", "cma_trials", "cma_peak_m", "cma_peak_trial", "cma_final_best_m",
                "ga_peak_m", "ga_final_best_m"])
    w.writerows(rows)
    write_atomic(a.out.with_suffix(".csv"), buf.getvalue())
    try:
        ga_from = a.results.resolve().relative_to(REPO)
    except ValueError:
        ga_from = a.results
    md = ["# CMA-ES against the paper's GA, one budget", "",
          "One optimiser (CMA-ES, the `cma` package, default population size, initial step 0.25 of each",
          "coordinate's range, `bounds` on the box, start uniform at random in the box) on one budget",
          f"({a.budget} trials per run, one GA run's) against the GA's runs of the committed study, on the",
          "same body, trial and fitness. Peak: the best trial of a run. Final best: the best trial of",
          "CMA-ES's last full generation, against the GA's fittest cell of the final population (the GA",
          "keeps its best, CMA-ES samples around its mean, so the two final figures measure different",
          "things; the peaks compare like with like). p: two-sided exact Mann-Whitney U over the seeds.",
          "A result of this set-up, not a verdict on CMA-ES: other step sizes, restarts or budgets may differ.", "",
          f"Command: `python docs/examples/cma_vs_ga.py --types {a.types} --seeds {a.seeds} --budget {a.budget}`",
          f"(gaswalk {gaswalk.__version__}, default body and trial; GA runs from `{ga_from}`).", "",
          "| type | dim | CMA-ES popsize | median peak CMA-ES / GA (m) | p (peaks) | median final best CMA-ES / GA (m) | p (final bests) | CMA-ES wall time |",
          "|---|---|---|---|---|---|---|---|"]
    for s in summary:
        md.append(f"| {s['type']} | {s['dim']} | {s['popsize']} | {s['cma_peak']:.3f} / {s['ga_peak']:.3f} | "
                  f"{s['p_peak']:.2g} | {s['cma_final']:.3f} / {s['ga_final']:.3f} | {s['p_final']:.2g} | {s['seconds']:.0f} s |")
    md += ["", "Per seed (m):", "", "| type | seed | CMA-ES peak | CMA-ES final best | GA peak | GA final best |",
           "|---|---|---|---|---|---|"]
    md += [f"| {r[0]} | {r[1]} | {float(r[3]):.3f} | {float(r[5]):.3f} | {float(r[6]):.3f} | {float(r[7]):.3f} |" for r in rows]
    write_atomic(a.out.with_suffix(".md"), "\n".join(md) + "\n")
    print(f"wrote {a.out.with_suffix('.csv')} and {a.out.with_suffix('.md')}", file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv[1:])
