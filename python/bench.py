"""The Python path against the Rust one, on the same work, one after the other.

Rust: criterion's `pseudo_generation_evaluations/random_1000/<type>` (benches/throughput.rs):
`evaluate_genomes` of 1,000 random genomes of the type (streams 0..999 of seed 0, PNN keys
(0, i)). Python: `gaswalk.Evaluator(type).evaluate` of the same 1,000 genomes with the same
keys, from a list of Genome and from an (n, dim) array of the flat encoding. Evaluations
per second, medians of repeated runs.

    pip install ./python
    python python/bench.py              # runs cargo bench first (about 3 minutes), then Python
    python python/bench.py --no-cargo   # reuse target/criterion's last figures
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

REPO = Path(__file__).resolve().parents[1]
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
    ap.add_argument("--repeats", type=int, default=11)
    a = ap.parse_args(argv)
    types = a.types.split(",")
    if not a.no_cargo:
        filt = "pseudo_generation_evaluations/random_1000/(" + "|".join(types) + ")$"
        subprocess.run(["cargo", "bench", "--bench", "throughput", "--", filt], cwd=REPO, check=True)
    print("| type | Rust evaluations/s | Python, Genome list | ratio | Python, array | ratio |")
    print("|---|---|---|---|---|---|")
    for t in types:
        r = rust_rate(t)
        p = python_rates(t, a.repeats)
        print(f"| {t} | {r:,.0f} | {p['genomes']:,.0f} | {p['genomes'] / r:.3f} | {p['array']:,.0f} | {p['array'] / r:.3f} |",
              flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
