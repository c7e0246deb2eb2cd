"""The Python path against the Rust one, on the same work, one after the other.

Rust: criterion's `pseudo_generation_evaluations/random_1000/<type>` (benches/throughput.rs):
`evaluate_genomes` of 1,000 random genomes of the type (streams 0..999 of seed 0, PNN keys
(0, i)). Python: `gaswalk.Evaluator(type).evaluate` of the same 1,000 genomes with the same
keys, from a list of Genome and from an (n, dim) array of the flat encoding. Evaluations
per second, medians of repeated runs.

    pip install ./python
    python python/benches/bench.py              # per type: cargo bench, then Python (about 5 minutes)
    python python/benches/bench.py --no-cargo   # Python only, against target/criterion's last figures

Per type the Rust benchmark runs first and the Python timing right after it, so both see
the same state of a machine whose speed drifts (docs/performance.md).
"""

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import gaswalk

REPO = Path(__file__).resolve().parents[2]
N = 1000


def rust_rate(type_id):
    est = REPO / "target/criterion/pseudo_generation_evaluations/random_1000" / type_id / "new/estimates.json"
    ns = json.loads(est.read_text())["median"]["point_estimate"]
    return N / (ns * 1e-9)


def python_rates(type_id, repeats):
    genomes = gaswalk.random_genomes(type_id, N, seed=0)
    keys = [(0, i) for i in range(N)]
    ev = gaswalk.Evaluator(type_id)
    enc = ev.encoding
    x = np.stack([enc.encode(g) for g in genomes])
    ev.evaluate(genomes, keys)  # warm-up: thread pool, caches
    rates = {}
    for name, arg in (("genomes", genomes), ("array", x)):
        times = []
        for _ in range(repeats):
            t = time.perf_counter()
            ev.evaluate(arg, keys)
            times.append(time.perf_counter() - t)
        rates[name] = N / statistics.median(times)
    return rates


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--no-cargo", action="store_true", help="use the figures of the last cargo bench")
    ap.add_argument("--types", default=",".join(t["id"] for t in gaswalk.types()))
    ap.add_argument("--repeats", type=int, default=11, help="Python timings per round (median)")
    ap.add_argument("--rounds", type=int, default=3, help="rounds of (Rust, Python) per type (median ratio)")
    a = ap.parse_args(argv)
    types = a.types.split(",")
    ratios = {t: {"rust": [], "genomes": [], "array": []} for t in types}
    for round_ in range(a.rounds):
        for t in types:
            if not a.no_cargo:
                filt = f"pseudo_generation_evaluations/random_1000/{t}$"
                subprocess.run(["cargo", "bench", "--bench", "throughput", "--", filt, "--warm-up-time", "2",
                                "--measurement-time", "5"], cwd=REPO, check=True, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
            r = rust_rate(t)
            p = python_rates(t, a.repeats)
            ratios[t]["rust"].append(r)
            for k in ("genomes", "array"):
                ratios[t][k].append(p[k] / r)
            print(f"round {round_ + 1} {t}: Rust {r:,.0f}/s, Python {p['genomes'] / r:.3f} (list) "
                  f"{p['array'] / r:.3f} (array)", file=sys.stderr, flush=True)
    med = statistics.median
    print(f"Medians of {a.rounds} rounds (evaluations/s; ratio = Python / Rust of the same round):")
    print()
    print("| type | Rust evaluations/s | Python / Rust, Genome list | Python / Rust, array | ratios per round (list) |")
    print("|---|---|---|---|---|")
    for t in types:
        q = ratios[t]
        per = ", ".join(f"{x:.2f}" for x in q["genomes"])
        print(f"| {t} | {med(q['rust']):,.0f} | {med(q['genomes']):.3f} | {med(q['array']):.3f} | {per} |", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
