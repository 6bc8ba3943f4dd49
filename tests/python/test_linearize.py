"""`fmu-build linearize` (issue 15.4): the plant trimmed at 60 deg with sin gravity, its A, B,
C, D against central differences of fmpy's FMU2Model (fmi2GetDerivatives and fmi2GetReal at
perturbed states and inputs), and the design model it prints for the controller."""

import json
import math
import subprocess
from ctypes import POINTER, c_double

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model

from conftest import DIST, ROOT, item

KT = 0.20706


def test_the_plant_at_60_degrees_with_sin_gravity_against_finite_differences(tmp_path):
    out = tmp_path / "lin.json"
    r = subprocess.run([str(ROOT / "target/release/fmu-build"), "linearize", str(DIST / "AeroPendulum.fmu"),
                        "--at", "theta=60deg", "--at", "gravity=sin", "--at", f"Kt={KT}", "--free", "u",
                        "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "A = d der(x) / d x" in r.stdout and "fmu-build run --controller-set gain_source=riccati" in r.stdout
    lin = json.loads(out.read_text())
    assert lin["states"] == ["theta", "thetadot", "I"] and lin["inputs"] == ["u", "u_dist", "tau_d"]
    x, u = np.array(lin["x"]), np.array(lin["u"])
    # The trim: at rest at 60 deg, the current holds K sin(60 deg), the voltage drives it.
    K, Rm = 0.32, 3.0
    assert x[0] == math.radians(60) and abs(x[1]) < 1e-12
    assert abs(x[2] - K * math.sin(math.radians(60)) / KT) < 1e-9
    assert abs(u[0] - Rm * x[2]) < 1e-9 and lin["trim_residual"] < 1e-9
    # The design model: the local stiffness K cos(theta).
    assert abs(lin["design_model"]["K"] - K * math.cos(math.radians(60))) < 1e-12
    # Central differences through fmpy's Model Exchange class.
    path = str(DIST / "AeroPendulum.fmu")
    md = read_model_description(path)
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.modelExchange.modelIdentifier,
                    instanceName="fd")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setInteger([vrs["gravity"]], [item("AeroPendulum", "gravity", "sin")])
    fmu.setReal([vrs["Kt"]], [KT])
    fmu.exitInitializationMode()
    fmu.newDiscreteStates()
    fmu.enterContinuousTimeMode()
    inputs = [vrs[n] for n in lin["inputs"]]
    outputs = [vrs[n] for n in lin["outputs"]]

    def evaluate(dx, du):
        xs = np.ascontiguousarray(x + dx, dtype=float)
        fmu.setContinuousStates(xs.ctypes.data_as(POINTER(c_double)), 3)
        fmu.setReal(inputs, (u + du).tolist())
        der = np.zeros(3)
        fmu.getDerivatives(der.ctypes.data_as(POINTER(c_double)), 3)
        y = np.array(fmu.getReal(outputs))
        return der, y

    der0, _ = evaluate(np.zeros(3), np.zeros(3))
    assert np.abs(der0).max() < 1e-9, "fmpy sees the trim too"
    h = 1e-6
    A, B, C, D = (np.array(lin[k]) for k in "ABCD")
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        (dp, yp), (dm, ym) = evaluate(e, np.zeros(3)), evaluate(-e, np.zeros(3))
        assert np.allclose(A[:, j], (dp - dm) / (2 * h), rtol=1e-6, atol=1e-6), (j, A[:, j])
        assert np.allclose(C[:, j], (yp - ym) / (2 * h), rtol=1e-6, atol=1e-6), (j, C[:, j])
        (dp, yp), (dm, ym) = evaluate(np.zeros(3), e), evaluate(np.zeros(3), -e)
        assert np.allclose(B[:, j], (dp - dm) / (2 * h), rtol=1e-6, atol=1e-6), (j, B[:, j])
        assert np.allclose(D[:, j], (yp - ym) / (2 * h), rtol=1e-6, atol=1e-6), (j, D[:, j])
    fmu.terminate()
    fmu.freeInstance()


def test_the_printed_design_runs_in_the_loop(tmp_path):
    """The second of the two commands: the run with the linearisation's design model."""
    r = subprocess.run([str(ROOT / "target/release/fmu-build"), "linearize", str(DIST / "AeroPendulum.fmu"),
                        "--at", "theta=60deg", "--at", "gravity=sin", "--at", f"Kt={KT}", "--free", "u",
                        "--out", str(tmp_path / "lin.json")], capture_output=True, text=True)
    line = next(l for l in r.stdout.splitlines() if "in the loop: fmu-build run" in l)
    args = line.split("fmu-build ", 1)[1].split()
    run = subprocess.run([str(ROOT / "target/release/fmu-build"), *args, "--scenario", "A", "--controller", "lqi",
                          "--duration", "20", "--dist", str(DIST), "--out", str(tmp_path / "run")],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())["A"]["lqi"]
    assert metrics["t_s"] is not None and metrics["t_s"] < 20.0, metrics
