"""The benchmark's baseline is the same controller: the PythonFMU LQI of
fmu-build/bench/lqi_python.py, built with pythonfmu, gives our LqRviController's u (LQI,
derivatives from the inputs) to 1e-12 on varying inputs, both run in fmpy."""

import math
import subprocess
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from conftest import ROOT, Slave

SCRIPT = ROOT / "fmu-build" / "bench" / "lqi_python.py"
INPUTS = ["theta_ref", "theta", "thetadot", "thetaddot", "e_noise"]


def test_the_pythonfmu_lqi_computes_what_ours_computes(tmp_path):
    r = subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(SCRIPT), "-d", str(tmp_path)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    path = str(tmp_path / "LqiPython.fmu")
    md = read_model_description(path)
    pvr = {v.name: v.valueReference for v in md.modelVariables}
    py = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
                   instanceName="python")
    ours = Slave("LqRviController", "ours")
    ours.start({"controller": "lqi", "derivative_source": "inputs", "encoder_cpr": 0})
    gains = ours.get(["gain_th", "gain_thd", "gain_thdd", "gain_eps", "T", "u_max"])
    py.instantiate()
    py.setupExperiment(startTime=0.0)
    py.enterInitializationMode()
    py.setReal([pvr[n] for n in ["k_th", "k_thd", "k_thdd", "k_eps", "T", "u_max"]], gains)
    py.exitInitializationMode()
    h = gains[4]
    worst, saturated = 0.0, 0
    for k in range(3000):
        t = k * h
        x = [1.0, math.sin(0.7 * t), 0.7 * math.cos(0.7 * t), -0.49 * math.sin(0.7 * t), 1e-3 * math.sin(13 * t)]
        ours.fmu.setReal([ours.vrs[n] for n in INPUTS], x)
        ours.fmu.doStep(t, h)
        u_ours = ours.get(["u"])[0]
        py.setReal([pvr[n] for n in INPUTS], x)
        py.doStep(t, h)
        u_py = py.getReal([pvr["u"]])[0]
        worst = max(worst, abs(u_ours - u_py))
        saturated += abs(u_ours) >= gains[5]
    py.terminate()
    py.freeInstance()
    ours.close()
    assert worst <= 1e-12, worst
    assert saturated < 3000, "the comparison must not sit on the saturation"
