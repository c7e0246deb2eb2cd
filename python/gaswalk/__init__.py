"""gaswalk from Python: the batched biped evaluator of gaswalk behind any optimiser.

The same kernels and the same bits as the command-line tool: a genome evaluated here gets
the fitness `gaswalk replay` gives it (same model, readings and PNN weights key).

    import gaswalk, numpy as np
    enc = gaswalk.Encoding("6R")                       # genomes as points of a box
    ev = gaswalk.Evaluator("6R")                       # 800 steps, the default body
    x = np.random.default_rng(0).uniform(enc.lower, enc.upper, (1000, enc.dim))
    fitness = ev.evaluate(x)                           # float32, metres

Functions and classes (see each one's docstring):
- types(): the 14 network types and their genes; model(preset, **constants), presets(),
  model_constants(): the biped's constants;
- Genome (from_json, load, to_json, save), random_genomes(type, n, seed);
- Encoding(type): dim, lower, upper, names, discrete, expressed, encode, decode, decode_many;
- Evaluator(type, model=None, trial_steps=800, lane_width=None, threads=None, **readings):
  evaluate(genomes or array, weights_keys=None, details=False);
- replay(genome, model=None, trial_steps=800, weights_key=None, seconds=None, **readings);
- study(out, types="all", seeds="0-9", config=None, generations=None, batching=None,
  lane_width=None, force=False, shard=None), evolve(net_type, seed=0, out=None, ...),
  report(results, out=None, figures=True, compare=None, allow_mixed=False): the commands
  `gaswalk study`, `evolve` and `report`, the same plans and the same files byte for byte.
"""

from ._gaswalk import (
    Encoding,
    Evaluator,
    Genome,
    __version__,
    model,
    model_constants,
    presets,
    random_genomes,
    evolve,
    report,
    study,
    replay,
)
from ._gaswalk import types_ as types

__all__ = [
    "Encoding",
    "Evaluator",
    "Genome",
    "__version__",
    "model",
    "model_constants",
    "presets",
    "random_genomes",
    "replay",
    "types",
    "study",
    "evolve",
    "report",
]
