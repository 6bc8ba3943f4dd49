"""`fmu-build tune` and `fmu-build sensitivity` through the packaged FMUs, the cost checked by an
independent fmpy loop, and the dask example on a LocalCluster giving the same trial costs."""

import csv
import importlib.util
import json
import math
import subprocess
import sys

import pytest

from conftest import DIST, ROOT

RUNNER = ROOT / "target" / "release" / "fmu-build"
EXAMPLE = ROOT / "fmu-build" / "examples" / "dask_tuning.py"


def example():
    """The example as a module (registered first: it ships itself to workers by value)."""
    if "dask_tuning" not in sys.modules:
        spec = importlib.util.spec_from_file_location("dask_tuning", EXAMPLE)
        mod = importlib.util.module_from_spec(spec)
        sys.modules["dask_tuning"] = mod
        spec.loader.exec_module(mod)
    return sys.modules["dask_tuning"]


def runner(*args):
    r = subprocess.run([str(RUNNER), *args, "--dist", str(DIST)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


@pytest.fixture(scope="module")
def tuned(tmp_path_factory):
    out = tmp_path_factory.mktemp("tune")
    stdout = runner("tune", "--k-max", "24", "--coarse", "8", "--starts", "2", "--no-compare", "--out", str(out))
    with open(out / "history.csv") as f:
        rows = list(csv.DictReader(f))
    return out, stdout, rows, json.loads((out / "best.json").read_text())


def params_of(row, names):
    return [float(row[n]) for n in names]


def test_tune_runs_k_max_trials_from_the_articles_start(tuned):
    out, stdout, rows, best = tuned
    ex = example()
    assert len(rows) == 24 and best["trials"] == 24
    assert rows[0]["phase"] == "start"
    assert params_of(rows[0], ex.NAMES) == pytest.approx(ex.START, rel=1e-12)
    assert {r["phase"] for r in rows} >= {"start", "coarse", "nm-1"}
    bests = [float(r["best_J_e"]) for r in rows]
    assert all(b2 <= b1 for b1, b2 in zip(bests, bests[1:]))
    assert best["J_e"] == pytest.approx(min(float(r["J_e"]) for r in rows), rel=1e-12)
    assert best["J_e"] < best["J_e_start"]
    assert best["threshold"] == pytest.approx(0.01 * best["J_e_start"], rel=1e-12)
    assert (out / "history.png").stat().st_size > 10_000
    assert "J_e fell from" in stdout


def test_the_cost_agrees_with_an_independent_fmpy_loop(tuned):
    _, _, rows, best = tuned
    ex = example()
    for params, want in [(ex.START, best["J_e_start"]), ([best["best"][n] for n in ex.NAMES], best["J_e"])]:
        got = ex.trial_cost(params, DIST)
        assert got == pytest.approx(want, rel=1e-9), (params, got, want)


def test_the_dask_example_gives_the_rust_trial_costs_on_a_local_cluster(tuned):
    from dask.distributed import Client, LocalCluster

    _, _, rows, _ = tuned
    ex = example()
    coarse = [r for r in rows if r["phase"] == "coarse"]
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        results = ex.run_trials(client, [ex.halton(k) for k in range(3)], DIST)
    assert len(results) == 3
    for params, cost in results:
        match = [r for r in coarse if params_of(r, ex.NAMES) == pytest.approx(params, rel=1e-12)]
        assert len(match) == 1, params
        assert cost == pytest.approx(float(match[0]["J_e"]), rel=1e-9)


def test_sensitivity_prints_table_3_beside_the_article(tmp_path):
    stdout = runner("sensitivity", "--out", str(tmp_path))
    assert "| Ka = 8.1800 | E_ss [deg] |" in stdout and "8.85" in stdout
    grid = json.loads((tmp_path / "sensitivity.json").read_text())
    metrics = ("E_ss", "OS", "t_s", "U_ms")
    nominal = [{m: grid[p]["nominal"][m] for m in metrics} for p in ("Ka", "alpha_max", "delta_max")]
    assert nominal[0] == nominal[1] == nominal[2]
    assert [grid[p]["nominal"]["value"] for p in ("Ka", "alpha_max", "delta_max")] == [8.18, 36.8, 25.6]
    assert grid["alpha_max"]["+10%"]["value"] == pytest.approx(1.1 * 36.8, rel=1e-12)
    assert grid["alpha_max"]["+10%"]["E_ss"] != nominal[0]["E_ss"]
    # SPEC's backward-difference reference rate of a step is an impulse at k = 0 and 0 after,
    # so q = thref_ddot * thref_dot is never negative and the braking term never acts:
    # Ka and delta_max cannot change experiment A.
    for p in ("Ka", "delta_max"):
        assert grid[p]["+10%"]["E_ss"] == grid[p]["-10%"]["E_ss"] == nominal[0]["E_ss"]
    # The nominal case is experiment A as `fmu-build run` computes it.
    out = tmp_path / "run"
    runner("run", "--scenario", "A", "--controller", "lqrvi", "--out", str(out))
    metrics = json.loads((out / "metrics.json").read_text())["A"]["lqrvi"]
    assert nominal[0]["E_ss"] == metrics["E_ss"]
    assert math.isfinite(nominal[0]["U_ms"])


def test_tune_stops_at_the_threshold(tmp_path):
    # The start costs about 9.94e3; a threshold just below it is met within the coarse sample.
    stdout = runner("tune", "--k-max", "200", "--coarse", "16", "--starts", "1", "--threshold", "9.5e3",
                    "--no-compare", "--out", str(tmp_path))
    best = json.loads((tmp_path / "best.json").read_text())
    assert best["J_e"] <= 9.5e3 < best["J_e_start"]
    assert best["trials"] < 200 and "threshold" in best["stopped"], best
    assert "stopped: J_e reached the threshold" in stdout


@pytest.mark.parametrize("fair", [False, True])
def test_the_comparison_says_what_it_compares(tmp_path, fair):
    """Issue 14.4: by default the tuned LQ-RVI meets the preset's (untuned) LQI, and the
    heading says so; --fair tunes the LQI with the same search and budget first."""
    args = ["tune", "--k-max", "8", "--coarse", "3", "--starts", "1", "--out", str(tmp_path)]
    stdout = runner(*args, *(["--fair"] if fair else []))
    label = (tmp_path / "compare.md").read_text()
    if fair:
        assert "both tuned (same search, same budget, same cost)" in label
        assert "LQI tuned by the same search (8 trials)" in stdout
    else:
        assert "the preset's LQI (not tuned: use --fair" in label
    assert label.strip().rstrip(".").split(": ", 1)[1] in stdout
    assert (tmp_path / "compare" / "metrics.json").exists()


def test_tune_warns_when_the_optimum_switches_the_modulator_off(tmp_path):
    """Starting the search in the corner where alpha_max = 0 wins: the warning names it."""
    stdout_err = subprocess.run([str(RUNNER), "tune", "--k-max", "30", "--coarse", "8", "--starts", "1",
                                 "--no-compare", "--out", str(tmp_path), "--dist", str(DIST)],
                                capture_output=True, text=True)
    assert stdout_err.returncode == 0, stdout_err.stderr
    best = json.loads((tmp_path / "best.json").read_text())
    off = best["best"]["alpha_max"] < 0.01
    assert ("switched the modulator off" in stdout_err.stderr) == off, (best, stdout_err.stderr)
    assert ("switched the modulator off" in (tmp_path / "tune.md").read_text()) == off
