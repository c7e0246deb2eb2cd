"""Contracts of the Python module: the CLI's bits, exact encodings, errors, threads, the GIL.

Run from the repository: `pytest python/tests` (after `pip install ./python` and
`cargo build --release`, which makes the `gaswalk` binary these tests compare against).
"""

import json
import os
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import gaswalk

REPO = Path(__file__).resolve().parents[2]
BIN = Path(os.environ.get("GASWALK_BIN", REPO / "target" / "release" / "gaswalk"))
TYPES = [t["id"] for t in gaswalk.types()]
PNN = {"3R", "4R"}


def cli_replay(genome_file, out, key=None):
    """The fitness `gaswalk replay` gives a genome file, in full precision."""
    args = [str(BIN), "replay", str(genome_file), "--out", str(out), "--no-figures"]
    if key is not None:
        args += ["--weights-key", f"{key[0]}:{key[1]}"]
    subprocess.run(args, check=True, capture_output=True)
    return json.loads((out / "summary.json").read_text())


@pytest.mark.skipif(not BIN.exists(), reason="needs `cargo build --release` first")
@pytest.mark.parametrize("type_id", TYPES)
def test_evaluate_gives_the_cli_replay_fitness_bit_for_bit(type_id, tmp_path):
    genomes = gaswalk.random_genomes(type_id, 20, seed=11)
    keys = [(11, 100 + i) for i in range(20)]
    # one batch of all 20 (many lanes) and the same genomes in a batch of their own kind
    fitness = gaswalk.Evaluator(type_id).evaluate(genomes, weights_keys=keys, details=True)
    for i, g in enumerate(genomes):
        path = tmp_path / f"g{i}.json"
        g.save(path)
        summary = cli_replay(path, tmp_path / f"r{i}", keys[i] if type_id in PNN else None)
        assert float(fitness["fitness"][i]) == summary["fitness"], (type_id, i)
        assert fitness["ending"][i] == summary["ending"], (type_id, i)
        assert int(fitness["steps"][i]) == summary["network_steps"], (type_id, i)


@pytest.mark.parametrize("type_id", ["6R", "3R", "1R"])
def test_evaluate_reproduces_the_committed_study_peaks(type_id):
    # docs/results ran with the default settings: the recorded peak fitness comes back
    for seed in range(3):
        g = gaswalk.Genome.load(REPO / "docs/results/runs" / type_id / f"seed{seed}/peak.json")
        recorded = json.loads(
            (REPO / "docs/results/runs" / type_id / f"seed{seed}/peak.json").read_text()
        )["fitness"]
        assert g.weights_key == (seed, recorded_evaluation(type_id, seed))
        assert float(gaswalk.Evaluator(type_id).evaluate([g])[0]) == recorded


def recorded_evaluation(type_id, seed):
    rec = json.loads((REPO / "docs/results/runs" / type_id / f"seed{seed}/peak.json").read_text())
    return rec["weights_key"]["evaluation"]


@pytest.mark.parametrize("type_id", TYPES)
def test_encoding_round_trips_exactly(type_id):
    enc = gaswalk.Encoding(type_id)
    assert enc.dim == len(enc.names) == len(enc.lower) == len(enc.upper)
    assert enc.dim == next(t["dim"] for t in gaswalk.types() if t["id"] == type_id)
    for g in gaswalk.random_genomes(type_id, 25, seed=3):
        x = enc.encode(g)
        assert x.dtype == np.float64 and x.shape == (enc.dim,)
        assert np.all((x >= enc.lower) & (x <= enc.upper))
        assert enc.decode(x) == g
        assert gaswalk.Genome.from_json(g.to_json()) == g
    # any point of the box is a genome, and re-encodes into the same bins
    rng = np.random.default_rng(5)
    pts = rng.uniform(enc.lower, enc.upper, (25, enc.dim))
    for x, g in zip(pts, enc.decode_many(pts)):
        y = enc.encode(g)
        d = enc.discrete
        assert np.array_equal(np.floor(y[d]), np.minimum(np.floor(x[d]), enc.upper[d] - 1))
        assert np.array_equal(y[~d], x[~d])


def test_an_array_and_its_genomes_evaluate_alike():
    enc = gaswalk.Encoding("9R")
    x = np.random.default_rng(1).uniform(enc.lower, enc.upper, (40, enc.dim))
    ev = gaswalk.Evaluator("9R")
    assert np.array_equal(ev.evaluate(x), ev.evaluate(enc.decode_many(x)))


@pytest.mark.parametrize("type_id", ["3R", "6R", "5R"])
def test_results_do_not_depend_on_threads_lane_width_or_batch(type_id):
    genomes = gaswalk.random_genomes(type_id, 150, seed=2)
    keys = [(2, i) for i in range(150)]
    base = gaswalk.Evaluator(type_id, threads=1, lane_width=1).evaluate(genomes, keys)
    for threads in (1, 2, 3):
        for width in (8, 16):
            ev = gaswalk.Evaluator(type_id, threads=threads, lane_width=width)
            assert np.array_equal(ev.evaluate(genomes, keys), base), (threads, width)
    # each genome alone: the batch it lands in does not matter
    ev = gaswalk.Evaluator(type_id)
    alone = [ev.evaluate([g], [k])[0] for g, k in zip(genomes[:10], keys[:10])]
    assert np.array_equal(np.array(alone, dtype=np.float32), base[:10])


def test_the_gil_is_released_during_an_evaluation():
    genomes = gaswalk.random_genomes("6R", 4000, seed=4)
    ev = gaswalk.Evaluator("6R", threads=1)
    ticks = []
    done = threading.Event()

    def evaluate():
        ev.evaluate(genomes)
        done.set()

    worker = threading.Thread(target=evaluate)
    start = time.perf_counter()
    worker.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    elapsed = time.perf_counter() - start
    # with the GIL held, this thread could not have run during the evaluation
    assert elapsed > 0.05, "the evaluation was too short to tell"
    inside = [t for t in ticks if start + 0.01 < t < start + elapsed - 0.01]
    assert len(inside) >= 10, (len(inside), elapsed)


def test_replay_agrees_with_evaluate_and_ends_at_the_trial_end():
    genomes = gaswalk.random_genomes("1R", 10, seed=8)
    fit = gaswalk.Evaluator("1R").evaluate(genomes, details=True)
    for i, g in enumerate(genomes):
        r = gaswalk.replay(g)
        assert r["fitness"] == float(fit["fitness"][i])
        assert r["ending"] == fit["ending"][i]
        assert len(r["t"]) == r["trial_end"] + 1 == int(fit["steps"][i]) + 1
        for k in ("x", "z", "pitch", "knee_r_dot", "foot_l_x", "contact_r", "rest_hip_l"):
            assert r[k].shape == r["t"].shape
    # past the trial's end on request, the fitness still the trial's
    first = gaswalk.replay(genomes[0])
    longer = gaswalk.replay(genomes[0], seconds=30.0)
    assert len(longer["t"]) == 1201
    assert longer["fitness"] == first["fitness"]
    assert longer["trial_end"] == first["trial_end"]


def test_replay_trace_is_the_clis_trace_csv(tmp_path):
    # `replay(trace=True)` returns trace.csv's columns, the same numbers as `replay --trace`
    record = REPO / "docs" / "results" / "runs" / "6R" / "seed0" / "peak.json"
    r = gaswalk.replay(gaswalk.Genome.load(str(record)), trace=True)
    t = r["trace"]
    subprocess.run(
        [str(BIN), "replay", str(record), "--trace", "--no-figures", "--out", str(tmp_path / "r")],
        check=True,
        capture_output=True,
    )
    lines = (tmp_path / "r" / "trace.csv").read_text().splitlines()
    names = lines[0].split(",")
    assert list(t) == names
    assert {"out_1", "gas1_16", "gain_16", "emitting_1"} <= set(names)
    assert len(t["step"]) == len(lines) - 1 == r["trial_end"]
    rows = [[float(x) for x in line.split(",")] for line in lines[1:]]
    # the CSV writes each f32 in its shortest form: equal as float32
    for k, name in enumerate(names):
        csv = np.array([row[k] for row in rows], dtype=np.float32)
        assert np.array_equal(t[name].astype(np.float32), csv), name
    # a type without gas has no gas columns; a PNN has its weights' summary
    pnn = gaswalk.replay(gaswalk.Genome.load(str(REPO / "docs/results/runs/3R/seed0/peak.json")), trace=True)
    assert "plastic_mean" in pnn["trace"] and "gas1_1" not in pnn["trace"]
    assert "trace" not in gaswalk.replay(gaswalk.Genome.load(str(record)))


def test_model_presets_and_overrides():
    default = gaswalk.model()
    assert gaswalk.model("calibrated") == default
    v2 = gaswalk.model("calibrated-v2")
    assert v2["hip_torque_limit"] == 80.0 and v2["hip_damping"] == 20.0
    m = gaswalk.model("calibrated-v2", hip_damping=30)
    assert m["hip_damping"] == 30.0 and m["hip_torque_limit"] == 80.0
    assert {p["name"] for p in gaswalk.presets()} >= {"calibrated", "calibrated-v2", "strong"}
    assert {c["name"] for c in gaswalk.model_constants()} == set(default)
    # a model given as a dict is the same as its preset name
    g = gaswalk.random_genomes("6R", 30, seed=0)
    a = gaswalk.Evaluator("6R", model="calibrated-v2").evaluate(g)
    b = gaswalk.Evaluator("6R", model={"preset": "calibrated-v2"}).evaluate(g)
    c = gaswalk.Evaluator("6R", model=v2).evaluate(g)
    assert np.array_equal(a, b) and np.array_equal(a, c)
    assert gaswalk.Evaluator("6R", model=v2).model == v2


def test_genome_files_move_between_the_cli_and_python(tmp_path):
    if not BIN.exists():
        pytest.skip("needs `cargo build --release` first")
    text = subprocess.run(
        [str(BIN), "random-genome", "--type", "11I", "--seed", "5"], check=True, capture_output=True
    ).stdout.decode()
    g = gaswalk.Genome.from_json(text)
    assert g.to_json() == text
    assert g == gaswalk.random_genomes("11I", 1, seed=5)[0]
    assert gaswalk.Genome.from_json(json.loads(text)) == g
    g.save(tmp_path / "g.json")
    assert (tmp_path / "g.json").read_text() == text


def _odd_record(tmp_path):
    """A 6R record of non-default readings and body (arcs on the outputs, friction 0.7, 120
    steps) copied out of its run folder."""
    (tmp_path / "odd.toml").write_text(
        'trial_steps = 120\narc_direction = "outputs"\n[model]\nfriction_mu = 0.7\n'
    )
    run = tmp_path / "run"
    subprocess.run(
        [str(BIN), "evolve", "--type", "6R", "--seed", "4", "--generations", "2",
         "--config", str(tmp_path / "odd.toml"), "--out", str(run)],
        check=True, capture_output=True,
    )
    away = tmp_path / "away"
    away.mkdir()
    (away / "peak.json").write_text((run / "peak.json").read_text())
    return away / "peak.json"


@pytest.mark.skipif(not BIN.exists(), reason="needs `cargo build --release` first")
def test_python_and_the_cli_replay_a_record_alike(tmp_path):
    peak = _odd_record(tmp_path)
    summary = cli_replay(peak, tmp_path / "cli")
    g = gaswalk.Genome.load(peak)
    r = gaswalk.replay(g)
    assert r["fitness"] == summary["fitness"] == g.recorded_fitness
    assert r["settings_from"] == summary["settings_from"] == "the record's own settings"
    # the same trajectory, sample for sample, as the CLI's trajectory.csv (which prints 8
    # significant digits: a relative 5e-8)
    rows = (tmp_path / "cli" / "trajectory.csv").read_text().splitlines()
    header = rows[0].split(",")
    xs = [float(l.split(",")[header.index("x")]) for l in rows[1:]]
    assert len(xs) == len(r["x"])
    assert np.allclose(np.array(xs), r["x"], rtol=1e-7, atol=1e-12)
    # where the CLI refuses, Python raises: an edited fitness, a keyless 3R record, an old
    # record away from its run.json
    rec = json.loads(peak.read_text())
    rec["fitness"] += 1.0
    with pytest.raises(ValueError, match="the record says"):
        gaswalk.replay(gaswalk.Genome.from_json(json.dumps(rec)))
    old = json.loads(peak.read_text())
    for k in ["format", "record", "type", "seed", "settings", "made_by"]:
        del old[k]
    with pytest.raises(ValueError, match="--config"):
        gaswalk.replay(gaswalk.Genome.from_json(old))
    keyless = {"fitness": 0.5, "genome": json.loads(gaswalk.random_genomes("3R", 1, 0)[0].to_json())}
    with pytest.raises(ValueError, match="weights_key"):
        gaswalk.replay(gaswalk.Genome.from_json(keyless))
    with pytest.raises(ValueError, match="weights_key"):
        gaswalk.Evaluator("3R").evaluate([gaswalk.Genome.from_json(keyless)])
    # settings given: evaluated under them, the recorded number beside
    mine = gaswalk.replay(g, trial_steps=120)
    assert mine["recorded_fitness"] == g.recorded_fitness
    assert mine["settings_from"] == "the settings given to gaswalk.replay"


ERRORS = [
    (lambda: gaswalk.Evaluator("99R"), ValueError, "unknown network type `99R`"),
    (lambda: gaswalk.Encoding("x"), ValueError, "unknown network type"),
    (lambda: gaswalk.Evaluator("6R", model="stiff"), ValueError, "preset must be one of"),
    (lambda: gaswalk.Evaluator("6R", model={"hip_damping": 100}), ValueError, "hip_damping"),
    (lambda: gaswalk.Evaluator("6R", model={"wings": 2}), ValueError, "unknown model constant"),
    (lambda: gaswalk.Evaluator("6R", model=3), TypeError, "model"),
    (lambda: gaswalk.model(gravity=float("nan")), ValueError, "gravity"),
    (lambda: gaswalk.Evaluator("6R", trial_steps=0), ValueError, "trial_steps"),
    (lambda: gaswalk.Evaluator("6R", lane_width=4), ValueError, "lane width"),
    (lambda: gaswalk.Evaluator("6R", threads=0), ValueError, "threads"),
    (lambda: gaswalk.Evaluator("6R", pnn_signs="maybe"), ValueError, "pnn_signs"),
    (lambda: gaswalk.Evaluator("6R", wobble="x"), TypeError, "wobble"),
    (lambda: gaswalk.Evaluator("6R", trial_steps=-1), OverflowError, ""),
    (lambda: gaswalk.Genome.from_json("{"), ValueError, "not valid JSON"),
    (lambda: gaswalk.Genome.from_json('{"type": "6R", "nodes": []}'), ValueError, "nodes"),
    (lambda: gaswalk.Genome.from_json(3), TypeError, "from_json"),
    (lambda: gaswalk.Genome.load("/nonexistent/g.json"), ValueError, "/nonexistent/g.json"),
    (lambda: gaswalk.Evaluator("6R").evaluate(np.zeros((2, 3))), ValueError, "coordinates"),
    (lambda: gaswalk.Evaluator("6R").evaluate([1, 2]), TypeError, "not a gaswalk.Genome"),
    (lambda: gaswalk.Evaluator("6R").evaluate("6R"), TypeError, "list of gaswalk.Genome"),
    (
        lambda: gaswalk.Evaluator("6R").evaluate(gaswalk.random_genomes("1R", 1, 0)),
        ValueError,
        "of type 1R",
    ),
    (
        lambda: gaswalk.Evaluator("3R").evaluate(gaswalk.random_genomes("3R", 2, 0), "3-4"),
        ValueError,
        "SEED:EVALUATION",
    ),
    (
        lambda: gaswalk.Evaluator("3R").evaluate(gaswalk.random_genomes("3R", 2, 0), [(1, 2)]),
        ValueError,
        "1 keys for 2 genomes",
    ),
    (lambda: gaswalk.replay(gaswalk.random_genomes("1R", 1, 0)[0], seconds=-1), ValueError, "seconds"),
    (lambda: gaswalk.random_genomes("1R", 1, 0, tau_exponents="all"), ValueError, "tau_exponents"),
]


@pytest.mark.parametrize("call,exc,text", ERRORS)
def test_bad_input_raises_with_the_cli_message(call, exc, text):
    with pytest.raises(exc) as info:
        call()
    assert text in str(info.value)


def test_a_nan_coordinate_is_refused_by_name():
    enc = gaswalk.Encoding("1R")
    x = (enc.lower + enc.upper) / 2
    x[3] = np.nan
    with pytest.raises(ValueError, match=enc.names[3].replace("[", r"\[").replace(".", r"\.")):
        enc.decode(x)
    with pytest.raises(ValueError, match="finite"):
        gaswalk.Evaluator("1R").evaluate(x[None, :])


def test_a_blow_up_gives_a_finite_fitness_and_a_warning():
    # a contact spring far too stiff for the 1 ms step: the explicit integrator blows up
    ev = gaswalk.Evaluator("1R", model={"ground_stiffness": 5e8}, trial_steps=40)
    with pytest.warns(RuntimeWarning, match="blew up"):
        out = ev.evaluate(gaswalk.random_genomes("1R", 20, seed=0), details=True)
    assert np.all(np.isfinite(out["fitness"]))
    exploded = np.array(out["ending"]) == "exploded"
    assert exploded.any() and np.all(out["fitness"][exploded] == 0.0)


def test_the_readme_example_runs(tmp_path, monkeypatch):
    text = (REPO / "README.md").read_text()
    block = text.split("```python\n", 1)[1].split("```", 1)[0]
    block = block.replace('"docs/results/', f'"{REPO}/docs/results/')
    monkeypatch.chdir(tmp_path)
    exec(compile(block, "README.md", "exec"), {})
    best = gaswalk.Genome.load(tmp_path / "best.json")
    assert best.type == "6R"


def test_the_example_mann_whitney_p_on_cases_worked_by_hand():
    import importlib.util

    spec = importlib.util.spec_from_file_location("cma_vs_ga", REPO / "docs/examples/cma_vs_ga.py")
    ex = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ex)
    # fully separated 10 vs 10: only 2 of C(20, 10) = 184756 arrangements are as extreme
    assert ex.mann_whitney_p(list(range(10)), list(range(10, 20))) == 2 / 184756
    # 2 vs 2, a = {1, 4}, b = {2, 3}: U = 2 of 0..4, counts 1,1,2,1,1: p = 2 * 4/6 -> 1
    assert ex.mann_whitney_p([1, 4], [2, 3]) == 1.0
    # 3 vs 3, a = {1, 2, 4}, b = {3, 5, 6}: U = 1; P(U <= 1) = 2/20, two-sided 0.2
    assert abs(ex.mann_whitney_p([1, 2, 4], [3, 5, 6]) - 0.2) < 1e-12
    assert ex.parse_seeds("0-2,5") == [0, 1, 2, 5]


@pytest.mark.parametrize("type_id", ["6R", "3R"])
def test_a_varied_evaluation_is_the_worst_of_its_five_trials(type_id):
    # docs/model.md section 13: each trial is a paper-protocol evaluation with one constant
    # changed; the varied fitness is their minimum, bit for bit
    genomes = [
        gaswalk.Genome.load(REPO / "docs/results/runs" / type_id / f"seed{s}/peak.json")
        for s in range(4)
    ]
    varied = gaswalk.Evaluator(type_id, evaluation="varied").evaluate(genomes, details=True)
    assert varied["trial_names"][0] == "nominal" and len(varied["trial_names"]) == 5
    assert varied["trials"].shape == (4, 5)
    m = gaswalk.model()
    changed = [
        {},
        {"friction_mu": m["friction_mu"] * 0.9375},
        {"friction_mu": m["friction_mu"] * 1.0625},
        {"ground_stiffness": m["ground_stiffness"] * 1.4},
        {"ground_stiffness": m["ground_stiffness"] / 1.4},
    ]
    singles = np.array(
        [gaswalk.Evaluator(type_id, model=c or None).evaluate(genomes) for c in changed]
    ).T
    assert np.array_equal(varied["trials"].astype(np.float32), singles)
    assert np.array_equal(varied["fitness"], singles.min(axis=1))
    assert list(varied["worst_trial"]) == [int(np.argmin(r)) for r in singles]


def test_evaluation_must_be_paper_or_varied():
    with pytest.raises(ValueError, match="evaluation"):
        gaswalk.Evaluator("6R", evaluation="noisy")


def _files(root):
    """Every file under a folder by relative path, without what depends on the machine or
    the clock (timing.csv, machine.json) and the lock files."""
    skip = {"timing.csv", "machine.json", ".lock"}
    return {
        p.relative_to(root).as_posix(): p.read_bytes()
        for p in sorted(root.rglob("*"))
        if p.is_file() and p.name not in skip
    }


@pytest.mark.skipif(not BIN.exists(), reason="needs `cargo build --release` first")
def test_study_evolve_and_report_from_python_write_the_cli_files_byte_for_byte(
    tmp_path, monkeypatch
):
    py, cli = tmp_path / "py", tmp_path / "cli"
    py.mkdir()
    cli.mkdir()
    # the same relative folders, so that any path a file names is the same text
    monkeypatch.chdir(py)
    line = gaswalk.study("results", types="6R,3R", seeds="0-1", generations=2)
    assert "results in results" in line
    gaswalk.evolve("1R", seed=4, out="one/1R/seed4", generations=1)
    assert gaswalk.report("results", figures=False).name == "report.md"
    run = lambda *a: subprocess.run([str(BIN), *a], cwd=cli, check=True, capture_output=True)
    run("study", "--types", "6R,3R", "--seeds", "0-1", "--generations", "2", "--out", "results")
    run("evolve", "--type", "1R", "--seed", "4", "--out", "one/1R/seed4", "--generations", "1")
    run("report", "results", "--no-figures")
    ours, theirs = _files(py), _files(cli)
    assert "results/report/report.md" in ours and "one/1R/seed4/final_best.json" in ours
    assert "results/6R/seed1/checkpoint.json" in ours
    assert sorted(ours) == sorted(theirs)
    differ = [f for f in ours if ours[f] != theirs[f]]
    # (a run.json names its build: the module and the binary must be built from one commit)
    assert not differ, f"files that differ from the CLI's: {differ}"


def test_study_from_python_refuses_bad_input_writing_nothing(tmp_path):
    with pytest.raises(ValueError, match="unknown network type|15R"):
        gaswalk.study(tmp_path / "r", types="15R", seeds="0")
    with pytest.raises(ValueError, match="--batching"):
        gaswalk.study(tmp_path / "r", types="6R", seeds="0", batching="fast")
    with pytest.raises(ValueError, match="shard"):
        gaswalk.study(tmp_path / "r", types="6R", seeds="0", shard=(3, 2))
    with pytest.raises(ValueError, match="no such results folder"):
        gaswalk.report(tmp_path / "nothing")
    assert list(tmp_path.iterdir()) == []
