"""Swapping the model for the rig: RigAdapter has the plant's loop interface, the rig SSP
differs from the model SSP only in the plant component, and `fmu-build run --plant rig`
against the emulator on a pseudo-terminal stays near the model run."""

import re
import subprocess
import time
import zipfile

import numpy as np
from fmpy import read_model_description

from conftest import DIST, ROOT, fmu_path

LOOP_PORTS = ["u", "u_dist", "tau_d", "theta", "thetadot", "thetaddot"]


def interface(name):
    md = read_model_description(fmu_path(name))
    return {v.name: (v.causality, v.unit, v.displayUnit) for v in md.modelVariables
            if v.causality in ("input", "output")}


def test_rig_adapter_has_the_plant_interface():
    model, rig = interface("AeroPendulum"), interface("RigAdapter")
    for port in LOOP_PORTS:
        assert rig[port] == model[port], port
    # Every input of either is an input of the other: a master swaps them without rewiring.
    assert {k for k, v in rig.items() if v[0] == "input"} == {k for k, v in model.items() if v[0] == "input"}
    md = read_model_description(fmu_path("RigAdapter"))
    assert md.coSimulation.canGetAndSetFMUstate is False


def test_rig_ssp_differs_only_in_the_plant_component():
    def ssd(name):
        with zipfile.ZipFile(DIST / name) as z:
            return z.read("SystemStructure.ssd").decode(), sorted(z.namelist())
    model, model_files = ssd("AeroPendulumLoop.ssp")
    rig, rig_files = ssd("AeroPendulumRigLoop.ssp")
    # The same system but for the plant's FMU and its bindings: the rig loop binds only what
    # RigAdapter declares (none of the model's Kt, m_p, l_p; the port is the user's).
    model_without_plant_bindings = re.sub(r' *<ssv:Parameter name="plant\.[^"]*">\s*<ssv:Real value="[^"]*"/>\s*'
                                          r'</ssv:Parameter>\n', "", model)
    assert model_without_plant_bindings != model
    assert (rig.replace("AeroPendulumRigLoop", "AeroPendulumLoop").replace("RigAdapter.fmu", "AeroPendulum.fmu")
            == model_without_plant_bindings)
    assert sorted(f.replace("RigAdapter", "AeroPendulum") for f in rig_files) == model_files
    rig_vars = {v.name for v in read_model_description(str(DIST / "RigAdapter.fmu")).modelVariables}
    bound = re.findall(r'<ssv:Parameter name="plant\.([^"]*)"', rig)
    assert all(b in rig_vars for b in bound), bound


def test_run_against_the_emulator_tracks_the_model_run(tmp_path):
    emu = subprocess.Popen([str(ROOT / "target/release/rig-emulator"), "--duration", "40"],
                           stdout=subprocess.PIPE, text=True)
    try:
        port = emu.stdout.readline().strip()
        assert port.startswith("/dev/")
        common = ["--scenario", "A", "--controller", "lqi", "--duration", "20", "--dist", str(DIST)]
        t0 = time.monotonic()
        rig = subprocess.run([str(ROOT / "target/release/fmu-build"), "run", "--plant", "rig", "--port", port,
                              # Generous timing: this VM's ptys pause for up to ~0.1 s.
                              "--plant-set", "arm_delay=0.05", "--plant-set", "max_lateness=0.5",
                              "--plant-set", "comm_timeout=0.5", "--plant-set", "rig_watchdog_ms=400",
                              "--out", str(tmp_path / "rig"), *common], capture_output=True, text=True)
        wall = time.monotonic() - t0
        assert rig.returncode == 0, rig.stdout + rig.stderr
        model = subprocess.run([str(ROOT / "target/release/fmu-build"), "run", "--out", str(tmp_path / "model"),
                                *common], capture_output=True, text=True)
        assert model.returncode == 0, model.stderr
    finally:
        emu.kill()
        emu.wait()
    assert wall >= 20.0, f"the rig run is paced to real time ({wall:.2f} s for 20 s)"
    a = np.genfromtxt(tmp_path / "rig/A/lqi.csv", delimiter=",", names=True)
    b = np.genfromtxt(tmp_path / "model/A/lqi.csv", delimiter=",", names=True)
    # Bound: encoder resolution plus latency. The quantum is 2 pi / 2400 = 0.0026 rad. The
    # latency: the rig's rates are filtered count differences (20 ms low-pass, set by the
    # runner), the link adds two samples (4 ms), and this VM deschedules a process for up to
    # about 0.15 s now and then (BENCHMARKS.md: a bare sleep loop misses 2 ms deadlines by up
    # to ~0.1 s), while the emulated arm keeps moving. Over that time the arm moves at most
    # max|thetadot| of the model run times the latency. Measured: 0.013 rad on a quiet
    # machine, 0.034 rad with a compile running beside it.
    latency = 0.15 + 0.02 + 0.004
    bound = 2 * np.pi / 2400 + latency * np.abs(b["thetadot"]).max()
    assert np.abs(a["theta"] - b["theta"]).max() <= bound
    # At 20 s the arm has settled (LQI settles A in 14.4 s): both loops sit at the integral's
    # equilibrium, so what is left is encoder resolution, within 4 counts. (At 5 s, still
    # moving, one stall near the end put 0.016 rad between them.) Measured: 0.0008-0.0018 rad.
    assert abs(a["theta"][-1] - b["theta"][-1]) <= 0.01
