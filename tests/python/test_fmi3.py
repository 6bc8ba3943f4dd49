"""The FMI 3.0 FMUs (dist/fmi3/) through fmpy: validation, the XSDs, symbols, FMU3Slave and
FMU3Model by hand, simulate_fmu, and every result against the same model's FMI 2.0 FMU (the
same declarations and model code behind both front ends). The golden files run through both
standards in test_plant_fmpy.py and test_controller_fmpy.py (conftest's SLAVES).

Tolerances: an FMI 3.0 run against its
FMI 2.0 twin bit for bit (same code, same calls); directional derivatives against central
differences at 1e-6 relative.
"""

import json
import pathlib
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from conftest import FMUS, ROOT, Slave, Slave3, fmu3_path, fmu_path

SCHEMA = pathlib.Path(__import__("fmpy").__file__).parent / "schema" / "fmi3"
BUS = ["u", "u_dist", "tau_d", "theta", "thetadot", "thetaddot"]
KEEP = []


@pytest.mark.parametrize("name", FMUS)
def test_every_fmi3_fmu_validates_in_fmpy_and_against_the_fmi3_xsd(name):
    assert validate_fmu(fmu3_path(name)) == []
    with zipfile.ZipFile(fmu3_path(name)) as z:
        xml = z.read("modelDescription.xml")
        names = z.namelist()
    assert f"binaries/x86_64-linux/{name}.so" in names and "terminalsAndIcons/icon.png" in names
    md = ROOT / "target" / f"fmi3-{name}.xml"
    md.write_bytes(xml)
    r = subprocess.run(["xmllint", "--noout", "--schema", str(SCHEMA / "fmi3ModelDescription.xsd"), str(md)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    # The same variables as the FMI 2.0 FMU, under the same value references, plus `time`.
    v2 = {v.name: v.valueReference for v in read_model_description(fmu_path(name)).modelVariables}
    v3 = {v.name: v.valueReference for v in read_model_description(fmu3_path(name)).modelVariables}
    assert {k: v for k, v in v3.items() if k in v2} == v2
    extra = set(v3) - set(v2)
    assert "time" in extra and all(e == "time" or e.startswith("z[") for e in extra), extra


@pytest.mark.parametrize("name", ["AeroPendulum", "RigAdapter"])
def test_the_loop_bus_is_one_terminal_on_the_plant_and_on_the_rig(name):
    with zipfile.ZipFile(fmu3_path(name)) as z:
        text = z.read("terminalsAndIcons/terminalsAndIcons.xml")
    path = ROOT / "target" / f"fmi3-{name}-terminals.xml"
    path.write_bytes(text)
    r = subprocess.run(["xmllint", "--noout", "--schema", str(SCHEMA / "fmi3TerminalsAndIcons.xsd"), str(path)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    import xml.etree.ElementTree as ET
    root = ET.fromstring(text)
    terminals = root.findall("Terminals/Terminal")
    assert [t.get("name") for t in terminals] == ["loop"] and terminals[0].get("matchingRule") == "bus"
    members = [(m.get("memberName"), m.get("variableName")) for m in terminals[0]]
    assert members == [(b, b) for b in BUS]
    # Each member has the same causality on the model and on the rig: one terminal swaps them.
    causality = {v.name: v.causality for v in read_model_description(fmu3_path(name)).modelVariables}
    assert [causality[b] for b in BUS] == ["input"] * 3 + ["output"] * 3


@pytest.mark.parametrize("name", FMUS)
def test_each_binary_exports_the_75_fmi3_functions_and_no_fmi2_one(name):
    d = extract(fmu3_path(name))
    so = pathlib.Path(d) / "binaries" / "x86_64-linux" / f"{name}.so"
    out = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True).stdout
    syms = [line.split()[-1] for line in out.splitlines() if " T " in line]
    header = (pathlib.Path(__import__("fmpy").__file__).parent / "c-code" / "fmi3FunctionTypes.h").read_text()
    import re
    declared = set(re.findall(r"(fmi3[A-Z]\w*)TYPE", header))
    assert len(declared) == 75
    assert set(s for s in syms if s.startswith("fmi3")) == declared
    assert not [s for s in syms if s.startswith("fmi2")]
    # Beside them only RigAdapter's two documented extension functions (rig_adapter::extension).
    extra = sorted(s for s in syms if not s.startswith("fmi3"))
    assert extra == (RIG_EXTENSIONS if name == "RigAdapter" else []), extra


RIG_EXTENSIONS = ["rigAdapterCancelArming", "rigAdapterEmergencyStop", "rigAdapterKeepPortOpen"]


@pytest.mark.parametrize("name,start,inputs", [
    ("AeroPendulum", {"Kt": 0.20706}, {"u": 6.0}),
    ("LqRviController", {"theta_ref": np.radians(60)}, {"theta": 0.3}),
    ("ScenarioSignals", {}, {}),
])
def test_simulate_fmu_co_simulation_equals_the_fmi2_fmu_bit_for_bit(name, start, inputs):
    kw = dict(start_values={**start, **inputs}, stop_time=3.0, step_size=0.002, output_interval=0.01,
              fmi_type="CoSimulation")
    r3 = simulate_fmu(fmu3_path(name), **kw)
    r2 = simulate_fmu(fmu_path(name), **kw)
    assert r3.dtype.names == r2.dtype.names and len(r3) == len(r2) > 100
    for col in r2.dtype.names:
        assert np.array_equal(r3[col], r2[col]), col


@pytest.mark.parametrize("solver", ["CVode", "Euler"])
def test_the_plant_as_fmi3_model_exchange_equals_fmi2_model_exchange(solver):
    kw = dict(start_values={"Kt": 0.20706, "u": 6.0, "gravity": 2, "tau_c": 0.03, "tau_s": 0.05},
              stop_time=3.0, output_interval=0.01, fmi_type="ModelExchange", solver=solver, step_size=0.001,
              output=["theta", "thetadot", "I"])
    r3 = simulate_fmu(fmu3_path("AeroPendulum"), **kw)
    r2 = simulate_fmu(fmu_path("AeroPendulum"), **kw)
    assert len(r3) == len(r2) > 100
    for col in ["theta", "thetadot", "I"]:
        assert np.abs(r3[col] - r2[col]).max() <= 1e-9, col
    assert r3["theta"][-1] > 0.2  # it moved (the same answer is not the trivial one)


@pytest.mark.parametrize("name,start", [
    ("LqRviController", {"theta_ref": np.radians(60), "theta": 0.2}),
    ("ScenarioSignals", {"scenario": 3}),  # C: the held noise on e changes every sample
])
def test_the_sampled_fmus_as_fmi3_model_exchange_equal_fmi2_model_exchange(name, start):
    """The controller's ticks and the signals' steps are time events in both standards."""
    kw = dict(start_values=start, stop_time=2.0, output_interval=0.01, fmi_type="ModelExchange", solver="Euler",
              step_size=0.001)
    r3 = simulate_fmu(fmu3_path(name), **kw)
    r2 = simulate_fmu(fmu_path(name), **kw)
    assert r3.dtype.names == r2.dtype.names and len(r3) == len(r2) > 100
    for col in r2.dtype.names:
        assert np.array_equal(r3[col], r2[col]), col
    moving = [c for c in r2.dtype.names if c != "time" and np.ptp(r2[c]) > 0]
    assert moving, "some output changes over the run"


def test_enumerations_go_through_int64_and_time_is_the_independent_variable():
    s = Slave3("LqRviController")
    s.start({"controller": "lqi"})
    vr = s.vrs["controller"]
    assert s.fmu.getInt64([vr]) == [1]
    with pytest.raises(FMICallException):
        s.fmu.getInt32([vr])  # an Enumeration is an Int64 in FMI 3.0
    with pytest.raises(FMICallException):
        s.fmu.setFloat64([s.vrs["time"]], [1.0])
    s.fmu.doStep(0.0, 0.01)
    assert s.fmu.getFloat64([s.vrs["time"]]) == [pytest.approx(0.01, abs=1e-15)]
    with pytest.raises(FMICallException):
        s.fmu.getFloat64([s.vrs["u"]], nValues=2)  # nValues must match the scalars named
    assert "nValues = 2" in s.log()
    s.close()


def test_illegal_calls_and_refused_values_are_errors_that_change_nothing():
    s = Slave3()
    with pytest.raises(FMICallException):
        s.fmu.doStep(0.0, 0.002)  # before initialisation
    assert "fmi3DoStep: Illegal call sequence." in s.log()
    s.start({"Kt": 0.20706})
    with pytest.raises(FMICallException):
        s.fmu.fmi3SetTime(s.fmu.component, 1.0)  # a Model Exchange function on a Co-Simulation instance
    assert "a CoSimulation instance" in s.log()
    u = s.vrs["u"]
    s.fmu.setFloat64([u], [2.0])
    with pytest.raises(FMICallException):
        s.fmu.setFloat64([u], [float("nan")])
    s.fmu.doStep(0.0, 0.002)
    # The refused NaN changed nothing: the step ran with u = 2.
    ref = Slave3(instance="ref")
    ref.start({"Kt": 0.20706})
    ref.fmu.setFloat64([u], [2.0])
    ref.fmu.doStep(0.0, 0.002)
    assert s.get(["theta", "thetadot"]) == ref.get(["theta", "thetadot"])
    with pytest.raises(FMICallException):
        s.fmu.fmi3EnterConfigurationMode(s.fmu.component)
    assert "no structural parameters" in s.log()
    for x in (s, ref):
        x.close()


def test_event_mode_is_refused_where_the_fmu_declares_none():
    md = read_model_description(fmu3_path("AeroPendulum"))
    f = FMU3Slave(guid=md.guid, unzipDirectory=extract(fmu3_path("AeroPendulum")),
                  modelIdentifier="AeroPendulum", instanceName="ev")
    msgs = []

    def log(env, status, category, message):
        msgs.append(message.decode())

    KEEP.append(log)
    with pytest.raises(Exception):
        f.instantiate(eventModeUsed=True, loggingOn=True, logMessage=log)
    assert any("hasEventMode" in m for m in msgs), msgs


def test_fmu_state_round_trips_through_serialization_into_a_new_instance():
    a = Slave3(instance="a")
    a.start({"Kt": 0.20706, "u": 5.0})
    for k in range(100):
        a.fmu.doStep(k * 0.002, 0.002)
    blob = a.fmu.serializeFMUState(a.fmu.getFMUState())
    b = Slave3(instance="b")
    b.fmu.setFMUState(b.fmu.deserializeFMUState(blob))
    for x in (a, b):
        for k in range(100, 150):
            x.fmu.doStep(k * 0.002, 0.002)
    assert a.get(["theta", "thetadot", "thetaddot"]) == b.get(["theta", "thetadot", "thetaddot"])
    # The FMI 2.0 FMU's state bytes name another model description: refused.
    s2 = Slave()
    s2.start({"Kt": 0.20706})
    blob2 = s2.fmu.serializeFMUstate(s2.fmu.getFMUstate())
    s2.close()
    with pytest.raises(FMICallException):
        b.fmu.deserializeFMUState(bytes(blob2))
    assert "FMU state belongs to" in b.log()
    for x in (a, b):
        x.close()


def test_model_exchange_by_hand_and_exact_directional_and_adjoint_derivatives():
    s = Slave3(interface="me")
    f = s.fmu
    f.enterInitializationMode(startTime=0.0)
    s.set({"Kt": 0.20706, "gravity": "sin", "theta_0": 0.4})
    f.exitInitializationMode()
    need, terminate, _, values_changed, _, _ = f.updateDiscreteStates()
    assert not need and not terminate
    f.enterContinuousTimeMode()
    nx, nz = f.getNumberOfContinuousStates(), f.getNumberOfEventIndicators()
    assert (nx, nz) == (3, 2)
    states = ["theta", "thetadot", "I"]
    ders = [v.valueReference for v in s.md.modelVariables if v.derivative is not None]
    xs = [s.vrs[n] for n in states]
    f.setFloat64([s.vrs["u"]], [3.0])
    x0 = np.zeros(nx)
    f.getContinuousStates(x0.ctypes.data_as(__import__("ctypes").POINTER(__import__("ctypes").c_double)), nx)

    def rhs(x):
        import ctypes
        xa = np.ascontiguousarray(x, dtype=float)
        f.setContinuousStates(xa.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), nx)
        dx = np.zeros(nx)
        f.getContinuousStateDerivatives(dx.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), nx)
        return dx

    jac = np.array([f.getDirectionalDerivative(ders, xs, list(np.eye(nx)[j])) for j in range(nx)]).T
    adj = np.array([f.getAdjointDerivative(ders, xs, list(np.eye(nx)[i])) for i in range(nx)])
    assert np.array_equal(jac, adj)  # seed^T J row by row is J
    fd = np.zeros((nx, nx))
    for j in range(nx):
        h = 1e-6 * max(1.0, abs(x0[j]))
        e = np.eye(nx)[j] * h
        fd[:, j] = (rhs(x0 + e) - rhs(x0 - e)) / (2 * h)
    rhs(x0)
    assert np.allclose(jac, fd, rtol=1e-6, atol=1e-6), (jac, fd)
    z = np.zeros(nz)
    f.getEventIndicators(z.ctypes.data_as(__import__("ctypes").POINTER(__import__("ctypes").c_double)), nz)
    assert np.all(z != 0)
    # The event indicators are variables in FMI 3.0; the getter and the variables agree.
    assert f.getFloat64([s.vrs["z[1]"], s.vrs["z[2]"]]) == list(z)
    f.terminate()
    f.freeInstance()


@pytest.mark.parametrize("args", [[], ["--master", "jacobi"], ["--plant-model", "rig-like"]],
                         ids=["gauss-seidel", "jacobi", "rig-like"])
def test_run_a_to_f_through_fmi3_equals_fmi2_bit_for_bit(tmp_path, args):
    exe = ROOT / "target" / "release" / "fmu-build"
    for fmi in ("2", "3"):
        subprocess.run([str(exe), "run", "--fmi", fmi, "--out", str(tmp_path / fmi), *args], check=True,
                       capture_output=True, text=True, cwd=ROOT)
    # The metrics bit for bit; the run's record differs exactly where the standards do.
    m2, m3 = (json.loads((tmp_path / f / "metrics.json").read_text()) for f in ("2", "3"))
    c2, c3 = m2.pop("config"), m3.pop("config")
    assert json.dumps(m2) == json.dumps(m3)
    assert (c2["fmi"], c3["fmi"]) == ("FMI 2.0", "FMI 3.0")
    assert {k: v for k, v in c2.items() if k not in ("fmi", "fmus")} == {k: v for k, v in c3.items()
                                                                        if k not in ("fmi", "fmus")}
    for csv in sorted((tmp_path / "2").glob("*/*.csv")):
        assert csv.read_bytes() == (tmp_path / "3" / csv.relative_to(tmp_path / "2")).read_bytes(), csv
    report = (tmp_path / "3" / "report.md").read_text()
    assert "FMI 3.0" in report
