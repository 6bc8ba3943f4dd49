"""dist/fmi3/AeroPendulumLoop.ssp and dist/fmi3/AeroPendulumRigLoop.ssp (issue 37.2): the loops
of the FMI 3.0 FMUs, from the same connection table as dist/'s.

fmpy's simulate_ssp cannot run them: it loads every component as an FMI 2.0 slave (FMU2Slave:
"Cannot find shared library .../binaries/linux64/ScenarioSignals.so", checked below), so the
SSPs run here in a small master that reads the SSD (components, connections, the system's
bindings) and steps FMU3Slave instances as OMSimulator and libcosim do: Jacobi, with the
initial values resolved in initialisation mode. It equals `fmu-build run --fmi 3 --master
jacobi` to 1e-12 (measured: the same bits) at every sample; the rig SSP runs against the
emulator, paced by the adapter, as the FMI 2.0 rig SSP runs in simulate_ssp."""

import pathlib
import subprocess
import time
import zipfile

import fmpy
import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave
from fmpy.ssp.ssd import read_ssd

from conftest import DIST, FMI3, ROOT, item

RUNNER = ROOT / "target" / "release" / "fmu-build"
T = 0.002
KEEP = []


class SspMaster:
    """The SSD's components as FMU3Slave instances, its connections as wires, its system
    bindings (and `extra`) as start values; stepped as a Jacobi master whose initial values
    are resolved in initialisation mode (one pass per component, as the runner's `jacobi`)."""

    def __init__(self, ssp, extra=None, stop_time=None):
        self.ssd = read_ssd(str(ssp))
        root = pathlib.Path(extract(str(ssp)))
        self.comps = {}
        for e in self.ssd.system.elements:
            path = str(root / e.source)
            md = read_model_description(path)
            vars_ = {v.name: v for v in md.modelVariables}
            fmu = FMU3Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
                            instanceName=e.name)
            log = lambda env, status, category, message: None
            KEEP.append(log)
            fmu.instantiate(loggingOn=False, logMessage=log)
            self.comps[e.name] = (fmu, vars_)
        self.wires = [(c.startElement, c.startConnector, c.endElement, c.endConnector)
                      for c in self.ssd.system.connections]
        self.values = {}
        bound = {p.name: p.value for p in self.ssd.system.parameterBindings[0].parameterValues[0].parameters}
        bound.update(extra or {})
        for fmu, _ in self.comps.values():
            fmu.enterInitializationMode(startTime=0.0, stopTime=stop_time)
        for name, value in bound.items():
            comp, var = name.split(".", 1)
            self.set(comp, var, float(value))

    def set(self, comp, var, value):
        fmu, vars_ = self.comps[comp]
        v = vars_[var]
        if v.type in ("Enumeration", "Int64"):
            fmu.setInt64([v.valueReference], [int(value)])
        elif v.type == "Int32":
            fmu.setInt32([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            fmu.setBoolean([v.valueReference], [bool(value)])
        else:
            fmu.setFloat64([v.valueReference], [value])

    def get(self, comp, var):
        fmu, vars_ = self.comps[comp]
        return fmu.getFloat64([vars_[var].valueReference])[0]

    def fetch(self):
        for a, ca, _, _ in self.wires:
            self.values[(a, ca)] = self.get(a, ca)

    def deliver(self):
        for a, ca, b, cb in self.wires:
            self.set(b, cb, self.values[(a, ca)])

    def run(self, n, record):
        for _ in self.comps:
            self.fetch()
            self.deliver()
        for fmu, _ in self.comps.values():
            fmu.exitInitializationMode()
        self.fetch()
        rows = [[self.get(c, v) for c, v in record]]
        for k in range(n):
            self.deliver()
            for fmu, _ in self.comps.values():
                event, terminate, early, last = fmu.doStep(k * T, T)
                assert not terminate
            self.fetch()
            rows.append([self.get(c, v) for c, v in record])
        for fmu, _ in self.comps.values():
            fmu.terminate()
            fmu.freeInstance()
        return np.array(rows)


def ssd_text(path):
    with zipfile.ZipFile(path) as z:
        return z.read("SystemStructure.ssd"), z.namelist()


@pytest.mark.parametrize("name", ["AeroPendulumLoop.ssp", "AeroPendulumRigLoop.ssp"])
def test_the_fmi3_ssp_is_the_fmi2_system_of_the_fmi3_fmus(name, tmp_path):
    ssd3, files3 = ssd_text(FMI3 / name)
    ssd2, files2 = ssd_text(DIST / name)
    assert ssd3 == ssd2 and files3 == files2 and files3[0] == "SystemStructure.ssd"
    with zipfile.ZipFile(FMI3 / name) as z:
        for f in files3[1:]:
            assert z.read(f) == (FMI3 / pathlib.Path(f).name).read_bytes(), f
            assert b"fmiVersion=\"3.0\"" in zipfile.ZipFile(FMI3 / pathlib.Path(f).name).read("modelDescription.xml")
    (tmp_path / "SystemStructure.ssd").write_bytes(ssd3)
    xsd = pathlib.Path(fmpy.__file__).parent / "ssp" / "schema" / "SystemStructureDescription.xsd"
    r = subprocess.run(["xmllint", "--noout", "--schema", str(xsd), str(tmp_path / "SystemStructure.ssd")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    # The parameter set is named for what it binds (the rig loop binds LQI).
    law = "lqi" if "Rig" in name else "lqrvi"
    assert f'name="calibrated_{law}_A"' in ssd3.decode()


def test_fmpy_simulate_ssp_cannot_load_fmi3_components():
    from fmpy.ssp.simulation import simulate_ssp
    with pytest.raises(Exception, match="binaries/linux64"):
        simulate_ssp(str(FMI3 / "AeroPendulumLoop.ssp"), stop_time=0.01, step_size=T)


@pytest.mark.parametrize("scenario", ["A", "D"])
def test_the_fmi3_loop_ssp_in_a_jacobi_master_equals_the_runner(scenario, tmp_path):
    out = tmp_path / "runner"
    r = subprocess.run([str(RUNNER), "run", "--fmi", "3", "--master", "jacobi", "--scenario", scenario,
                        "--controller", "lqrvi", "--dist", str(DIST), "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    ref = np.genfromtxt(out / scenario / "lqrvi.csv", delimiter=",", names=True)
    master = SspMaster(FMI3 / "AeroPendulumLoop.ssp",
                       {"signals.scenario": item("ScenarioSignals", "scenario", scenario)}, stop_time=60.0)
    rows = master.run(30000, [("plant", "theta"), ("controller", "u"), ("plant", "thetadot"), ("controller", "eps")])
    assert len(rows) == len(ref)
    for j, col in enumerate(["theta", "u", "thetadot", "eps"]):
        assert np.abs(rows[:, j] - ref[col]).max() <= 1e-12, col
    assert rows[-1, 0] > 0.3  # LQ-RVI as printed, under the Jacobi delay, rises slowly


def test_the_fmi3_rig_ssp_runs_against_the_emulator(monkeypatch):
    """As the FMI 2.0 rig SSP in simulate_ssp: the port from RIG_ADAPTER_PORT (the SSP binds
    none), the test machine's timing allowances, 4 s of the bound LQI, paced by the adapter."""
    emu = subprocess.Popen([str(ROOT / "target/release/rig-emulator"), "--duration", "30"], stdout=subprocess.PIPE,
                           text=True)
    try:
        port = emu.stdout.readline().strip()
        assert port.startswith("/dev/")
        monkeypatch.setenv("RIG_ADAPTER_PORT", port)
        extra = {"plant.arm_delay": 0.05, "plant.comm_timeout": 0.5, "plant.max_lateness": 0.5,
                 "plant.rig_watchdog_ms": 400}
        master = SspMaster(FMI3 / "AeroPendulumRigLoop.ssp", extra)
        t0 = time.monotonic()
        rows = master.run(2000, [("plant", "theta"), ("controller", "u")])
        wall = time.monotonic() - t0
    finally:
        emu.terminate()
        emu.wait()
    assert wall >= 4.0, f"paced to real time ({wall:.2f} s for 4 s)"
    assert rows[-1, 0] > 0.3, rows[-1, 0]
