"""AeroPendulumLoop.fmu (issue 37): the closed loop in one FMU, through fmpy's simulate_fmu as
a user's importer runs it, against the CSVs and metrics.json `fmu-build run` (the
Gauss-Seidel runner over the three FMUs) writes.

Tolerance 1e-12 on every column of the CSVs, at every sample, and on the metrics read from the
last row (what the issue asks; measured: 0, the same bits, in every combination below). Under
Model Exchange the master's solver (Euler, and CVode once) integrates the plant between the
instants and the FMU sets its states at each instant: the samples are the runner's too.
Cost: about 0.2 s per 60 s run in Co-Simulation, 0.85 s under Model Exchange with Euler (2 s
with CVode), so FMI 2.0 Co-Simulation runs all twelve combinations, and FMI 3.0 Co-Simulation
and each standard's Model Exchange one controller per scenario (every scenario, both
controllers over the two); Model Exchange stops at 42 s, past the last event (D's at 40.1 s),
and its metrics at the stop time are those of 42 s (the Co-Simulation runs check metrics.json).
"""

import json
import re
import shutil
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy import extract
from fmpy.fmi2 import FMU2Slave

from conftest import DIST, ROOT, fmu3_path, fmu_path, recording_callbacks, restore_default_logger

RUNNER = ROOT / "target" / "release" / "fmu-build"
METRICS = ["E_ss", "OS", "t_s", "U_ms", "M_p", "t_rec"]
T = 0.002


@pytest.fixture(scope="module")
def runner(tmp_path_factory):
    """Every scenario, both controllers, through the three FMUs (dist/, FMI 2.0)."""
    out = tmp_path_factory.mktemp("runner")
    r = subprocess.run([str(RUNNER), "run", "--dist", str(DIST), "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    return out


def csv(out, scenario, controller):
    return np.genfromtxt(out / scenario / f"{controller}.csv", delimiter=",", names=True)


def item(variable, name):
    md = read_model_description(fmu_path("AeroPendulumLoop"))
    v = next(v for v in md.modelVariables if v.name == variable)
    return next(int(i.value) for i in v.declaredType.items if i.name == name)


def at_samples(res, t):
    """The row at each sample time (under Model Exchange fmpy records an event's time twice,
    before and after it: the last one, after the event, is the sample)."""
    idx = np.searchsorted(res["time"], t + 1e-9, side="right") - 1
    assert np.allclose(res["time"][idx], t, atol=1e-9, rtol=0)
    return res[idx]


def run_loop(path, fmi_type, scenario, controller, stop_time=60.0, **kw):
    ref_cols = ["theta_ref", "theta", "thetadot", "thetaddot", "I", "u", "u_dist", "tau_d", "e_noise", "e", "eps",
                "m", "alpha", "delta", "brk", "thref_dot", "thref_ddot"]
    return simulate_fmu(path, fmi_type=fmi_type, stop_time=stop_time, output_interval=T,
                        start_values={"scenario": item("scenario", scenario),
                                      "controller": item("controller", controller)},
                        output=ref_cols + METRICS, **kw)


CS = [("2", "CoSimulation", s, c, None) for s in "ABCDEF" for c in ["lqi", "lqrvi"]]
CS += [("3", "CoSimulation", s, c, None) for s, c in zip("ABCDEF", ["lqrvi", "lqi"] * 3)]
ME = [("2", "ModelExchange", s, c, "Euler") for s, c in zip("ABCDEF", ["lqi", "lqrvi"] * 3)]
ME += [("3", "ModelExchange", s, c, "Euler") for s, c in zip("ABCDEF", ["lqrvi", "lqi"] * 3)]
ME += [("2", "ModelExchange", "D", "lqrvi", "CVode")]


@pytest.mark.parametrize("fmi,fmi_type,scenario,controller,solver", CS + ME,
                         ids=[f"fmi{f}-{t[:2]}-{s}-{c}-{v or 'cs'}" for f, t, s, c, v in CS + ME])
def test_the_loop_fmu_equals_the_runner_sample_for_sample(runner, fmi, fmi_type, scenario, controller, solver):
    ref = csv(runner, scenario, controller)
    path = fmu_path("AeroPendulumLoop") if fmi == "2" else fmu3_path("AeroPendulumLoop")
    kw = {"solver": solver, "step_size": T, "stop_time": 42.0} if solver else {}
    if solver:
        ref = ref[:21001]
    res = at_samples(run_loop(path, fmi_type, scenario, controller, **kw), ref["t"])
    assert len(res) == len(ref) == (21001 if solver else 30001)
    for col in ref.dtype.names[1:]:
        got, want = res[col], ref[col]
        if col == "thetaddot" and fmi_type == "ModelExchange" and scenario == "E":
            # After the event at E's payload instant (30 s) the master reads the acceleration
            # with the torque applied; the runner's row has the one before it.
            keep = np.abs(ref["t"] - 30.0) > 1e-9
            got, want = got[keep], want[keep]
        assert np.abs(got - want).max() <= 1e-12, f"{col}: {np.abs(got - want).max():.3e}"
    assert np.abs(res["u"]).max() > 1.0  # a run, not a trivial answer
    if solver:
        return
    # The metrics read from the last row are the run's (metrics.json has the four of Table 2's
    # row for the scenario), and NaN where it has null.
    entry = json.loads((runner / "metrics.json").read_text())[scenario][controller]
    # Beside the metrics each entry holds the run's record (read_back, undefined, ...).
    table = {k: v for k, v in entry.items() if k in METRICS}
    assert len(table) == 4, entry.keys()
    for m in table:
        if table[m] is None:
            assert np.isnan(res[m][-1]), m
        else:
            assert abs(res[m][-1] - table[m]) <= 1e-12, f"{m}: {res[m][-1]} vs {table[m]}"
    assert res["E_ss"][-1] > 1.0


def test_a_communication_step_off_the_sample_grid_gives_the_same_samples(runner):
    """3 ms communication steps on a 2 ms sample grid (and the compliance checker's 0.12 s):
    the loop moves on its own grid, so the instants they share with the runner's are the
    same bits, and the points between instants show the plant advanced there."""
    ref = csv(runner, "D", "lqrvi")
    for interval, every in [(0.003, 3), (0.12, 60)]:
        res = simulate_fmu(fmu_path("AeroPendulumLoop"), stop_time=60.0, output_interval=interval,
                           start_values={"scenario": item("scenario", "D")}, output=["theta", "u", "E_ss"])
        shared = res[np.isclose(np.round(res["time"] / 0.006) * 0.006, res["time"], atol=1e-9, rtol=0)]
        want = ref[np.round(shared["time"] / T).astype(int)]
        assert len(shared) >= 500
        for col in ["theta", "u"]:
            assert np.abs(shared[col] - want[col]).max() <= 1e-12, (interval, col)
        assert abs(res["E_ss"][-1] - json.loads((runner / "metrics.json").read_text())["D"]["lqrvi"]["E_ss"]) <= 1e-12
    # Between two instants: the plant advanced there, between its values at the two (the arm
    # rises through the first second).
    res = simulate_fmu(fmu_path("AeroPendulumLoop"), stop_time=1.0, output_interval=0.003,
                       start_values={"scenario": item("scenario", "D")}, output=["theta"])
    off = res[1::2][1:]  # 0.009, 0.015, ...: between two instants
    k = np.floor(off["time"] / T + 1e-9).astype(int)
    before, after = ref["theta"][k], ref["theta"][k + 1]
    assert np.all((before < off["theta"]) & (off["theta"] < after))


def test_an_external_reference_gives_scenario_a(runner):
    """scenario = external with theta_ref_ext = 60 deg set before initialisation (the tick at
    t0 sees it) and no disturbance is experiment A: the same samples; OS and t_s are NaN (the
    loop knows no event of an external signal), E_ss and U_ms are A's."""
    ref = csv(runner, "A", "lqi")
    res = simulate_fmu(fmu_path("AeroPendulumLoop"), stop_time=60.0, output_interval=T,
                       start_values={"scenario": item("scenario", "external"), "controller": item("controller", "lqi"),
                                     "theta_ref_ext": np.radians(60.0)},
                       output=["theta", "u", "theta_ref"] + METRICS)
    for col in ["theta", "u", "theta_ref"]:
        assert np.abs(res[col] - ref[col]).max() <= 1e-12, col
    table = json.loads((runner / "metrics.json").read_text())["A"]["lqi"]
    assert abs(res["E_ss"][-1] - table["E_ss"]) <= 1e-12 and abs(res["U_ms"][-1] - table["U_ms"]) <= 1e-12
    assert np.isnan(res["OS"][-1]) and np.isnan(res["t_s"][-1])


def test_a_value_the_preset_fixes_is_refused_with_its_name():
    md = read_model_description(fmu_path("AeroPendulumLoop"))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    messages = []
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu_path("AeroPendulumLoop")),
                    modelIdentifier="AeroPendulumLoop", instanceName="preset")
    fmu.instantiate(callbacks=recording_callbacks(messages), loggingOn=True)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([vr["Kt"]], [0.1])
    with pytest.raises(Exception):
        fmu.exitInitializationMode()
    text = "\n".join(m[2] for m in messages)
    assert "Kt = 0.1 is not used under preset = calibrated" in text and "preset = custom" in text, text
    fmu.freeInstance()
    restore_default_logger()
    # With preset = custom it is the plant's.
    res = simulate_fmu(fmu_path("AeroPendulumLoop"), stop_time=0.1, output_interval=T,
                       start_values={"preset": item("preset", "custom"), "Kt": 0.1}, output=["theta"])
    assert res["theta"][-1] > 0


@pytest.fixture(scope="module")
def cycle_host(tmp_path_factory):
    cc = shutil.which("cc") or shutil.which("gcc")
    assert cc, "no C compiler (cc) on this machine"
    exe = tmp_path_factory.mktemp("cycle") / "cycle_host"
    src = ROOT / "fmu-build" / "bench" / "cycle_host.c"
    out = subprocess.run([cc, "-O2", "-Wall", "-Wextra", "-Werror", "-o", str(exe), str(src), "-ldl", "-lm"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return exe


def test_the_c_host_of_the_bench_runs_the_loop(runner, cycle_host, tmp_path):
    """The bench's C host (fmu-build/bench/cycle_host.c: dlopen, fmi2Instantiate ..
    fmi2DoStep, no importer library) runs experiment A with LQ-RVI, the FMU's defaults, for
    60 s with no input, and the sum of theta it prints is the runner's (to its %g digits);
    nothing goes to stdout."""
    with zipfile.ZipFile(fmu_path("AeroPendulumLoop")) as z:
        so = z.extract("binaries/linux64/AeroPendulumLoop.so", tmp_path)
    md = read_model_description(fmu_path("AeroPendulumLoop"))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    run = subprocess.run([str(cycle_host), so, md.guid, "30000", "", f"{vr['theta']},{vr['E_ss']}"],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout == ""
    m = re.match(r"30000 cycles, sum of the first output ([-+0-9.e]+)\n", run.stderr)
    assert m, run.stderr
    want = csv(runner, "A", "lqrvi")["theta"][1:].sum()
    assert abs(float(m.group(1)) - want) <= 1e-5 * abs(want), (m.group(1), want)
