"""Cross-tool agreement: our runner (fmu-build run) against a hand-written fmpy FMU2Slave
Gauss-Seidel loop, fmpy's simulate_ssp (Jacobi from a zero start) on AeroPendulumLoop.ssp, and
a container FMU made by fmucontainer from the .ssp (Jacobi from initial values resolved in
initialisation mode, our `--master jacobi`); plus the .ssd against the SSP 1.0 XSD."""

import json
import xml.etree.ElementTree as ET
import pathlib
import shutil
import subprocess
import zipfile

import fmpy
import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, read_ssd

from conftest import DIST, ROOT, Slave, item, strict_gauss_seidel

RUNNER = ROOT / "target" / "release" / "fmu-build"
SSP = DIST / "AeroPendulumLoop.ssp"
T = 0.002


def run_runner(out, *args):
    r = subprocess.run([str(RUNNER), "run", "--out", str(out), "--dist", str(DIST), *args],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


@pytest.fixture(scope="module")
def gauss_seidel(tmp_path_factory):
    out = tmp_path_factory.mktemp("gs")
    stdout = run_runner(out, "--scenario", "A,D", "--controller", "both")
    return out, stdout


@pytest.fixture(scope="module")
def zero_start(tmp_path_factory):
    out = tmp_path_factory.mktemp("zero_start")
    run_runner(out, "--scenario", "A,D", "--controller", "both", "--master", "jacobi-zero-start")
    return out


@pytest.fixture(scope="module")
def jacobi(tmp_path_factory):
    out = tmp_path_factory.mktemp("jacobi")
    run_runner(out, "--scenario", "A,D", "--controller", "lqrvi", "--master", "jacobi")
    return out


def load(out, scenario, controller):
    return np.genfromtxt(out / scenario / f"{controller}.csv", delimiter=",", names=True)


def bound_parameters():
    """The preset bound in the .ssd (fmpy's simulate_ssp ignores bindings: pass them)."""
    ssd = read_ssd(str(SSP))
    return ssd.system.parameterBindings[0].parameterValues[0]


def parameters_for(scenario, controller):
    ps = bound_parameters()
    for p in ps.parameters:
        if p.name == "signals.scenario":
            p.value = str(item("ScenarioSignals", "scenario", scenario))
        if p.name == "controller.controller":
            p.value = str(item("LqRviController", "controller", controller))
    return ps


def hand_written_gauss_seidel(scenario, controller):
    """Signals and plant step first, then the controller sees them at t + h: no delay, in
    the call order FMI 2.0 allows (conftest.strict_gauss_seidel)."""
    ps = parameters_for(scenario, controller)
    start = {"signals": {}, "controller": {}, "plant": {}}
    for p in ps.parameters:
        comp, var = p.name.split(".", 1)
        start[comp][var] = float(p.value)
    sig = Slave("ScenarioSignals", "signals")
    ctl = Slave("LqRviController", "controller")
    plant = Slave("AeroPendulum", "plant")
    for s, name in [(sig, "signals"), (ctl, "controller"), (plant, "plant")]:
        s.start(start[name], exit=False)
    rows = list(strict_gauss_seidel(sig, ctl, plant, 30000, T))
    for s in (sig, ctl, plant):
        s.close()
    return np.array([r[5] for r in rows]), np.array([r[8] for r in rows])


@pytest.mark.parametrize("scenario", ["A", "D"])
@pytest.mark.parametrize("controller", ["lqi", "lqrvi"])
def test_hand_written_fmpy_loop_matches_the_runner(gauss_seidel, scenario, controller):
    out, _ = gauss_seidel
    ours = load(out, scenario, controller)
    theta, u = hand_written_gauss_seidel(scenario, controller)
    assert len(theta) == len(ours)
    assert np.abs(theta - ours["theta"]).max() <= 1e-12
    assert np.abs(u - ours["u"]).max() <= 1e-12


@pytest.mark.parametrize("scenario", ["A", "D"])
@pytest.mark.parametrize("controller", ["lqi", "lqrvi"])
def test_simulate_ssp_matches_the_runner_with_jacobi_from_a_zero_start(zero_start, scenario, controller):
    """simulate_ssp starts every connection at 0 (the controller first sees the reference
    after the first step): `--master jacobi-zero-start` is that start-up."""
    ours = load(zero_start, scenario, controller)
    res = simulate_ssp(str(SSP), stop_time=60.0, step_size=T, parameter_set=parameters_for(scenario, controller))
    # fmpy records, at the row of t_k, the connector values after the step to t_k+1.
    n = len(res)
    assert n == len(ours) - 1
    for fmpy_col, ours_col in [("plant.theta", "theta"), ("controller.u", "u"), ("plant.thetadot", "thetadot")]:
        err = np.abs(res[fmpy_col] - ours[ours_col][1:]).max()
        assert err <= 1e-12, f"{fmpy_col}: {err:.3e}"


@pytest.mark.parametrize("scenario", ["A", "D"])
def test_fmucontainer_from_the_ssp_equals_the_runner_with_jacobi(jacobi, scenario, tmp_path):
    """fmucontainer packs the .ssp's FMUs into one FMU. Its SSD reader ignores
    ParameterBindings, so the bound preset is added as container start values through the
    toolbox's own API. Its links start from the initial outputs rather than from 0, as our
    `--master jacobi` resolves them in initialisation mode (simulate_ssp's connections start at
    0, which puts it two samples behind both): the container equals our Jacobi run, in A and
    in D, whose disturbances start at given times."""
    from fmu_manipulation_toolbox.assembly import Assembly
    shutil.copy(SSP, tmp_path / SSP.name)
    assembly = Assembly(SSP.name, default_step_size=T, fmu_directory=tmp_path)
    folder = SSP.with_suffix(".dir").name
    sources = {c.name: pathlib.Path(c.source).name for c in read_ssd(str(SSP)).system.elements}
    for p in parameters_for(scenario, "lqrvi").parameters:
        comp, var = p.name.split(".", 1)
        assembly.root.add_start_value(f"{folder}/{sources[comp]}", var, p.value)
    assembly.make_fmu()
    container = tmp_path / "AeroPendulumLoop.fmu"
    assert container.exists()
    res = simulate_fmu(str(container), stop_time=60.0, step_size=T, output_interval=T,
                       output=["aeropendulum.theta", "lqrvicontroller.u"])
    ours = load(jacobi, scenario, "lqrvi")
    assert len(res) == len(ours)
    assert np.abs(res["aeropendulum.theta"] - ours["theta"]).max() <= 1e-12
    assert np.abs(res["lqrvicontroller.u"] - ours["u"]).max() <= 1e-12


def test_ssd_validates_against_the_ssp_1_0_schema(tmp_path):
    with zipfile.ZipFile(SSP) as z:
        names = z.namelist()
        assert names[0] == "SystemStructure.ssd"
        assert sorted(names[1:]) == ["resources/AeroPendulum.fmu", "resources/LqRviController.fmu",
                                     "resources/ScenarioSignals.fmu"]
        z.extract("SystemStructure.ssd", tmp_path)
    xsd = pathlib.Path(fmpy.__file__).parent / "ssp" / "schema" / "SystemStructureDescription.xsd"
    r = subprocess.run(["xmllint", "--noout", "--schema", str(xsd), str(tmp_path / "SystemStructure.ssd")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = (tmp_path / "SystemStructure.ssd").read_text()
    assert 'unit="rad"' in text and "oms:FixedStepMaster" in text
    # libcosim's fixed step (issue 26.2) beside OMSimulator's, and each component's own bindings
    # (libcosim reads those; OMSimulator the system's) with the same values.
    assert '<osp:FixedStepAlgorithm baseStepSize="0.002"/>' in text
    root = ET.fromstring(text)
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
    def values(node, prefix=""):
        return {prefix + p.get("name"): p[0].get("value")
                for p in node.findall("ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/"
                                      "ssv:ParameterSet/ssv:Parameters/ssv:Parameter", ns)}
    system = values(root.find("ssd:System", ns))
    components = {}
    for c in root.findall("ssd:System/ssd:Elements/ssd:Component", ns):
        components.update(values(c, c.get("name") + "."))
    assert system and components == system


def test_the_rig_ssd_validates_against_the_ssp_1_0_schema_too(tmp_path):
    with zipfile.ZipFile(DIST / "AeroPendulumRigLoop.ssp") as z:
        z.extract("SystemStructure.ssd", tmp_path)
    xsd = pathlib.Path(fmpy.__file__).parent / "ssp" / "schema" / "SystemStructureDescription.xsd"
    r = subprocess.run(["xmllint", "--noout", "--schema", str(xsd), str(tmp_path / "SystemStructure.ssd")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "osp:FixedStepAlgorithm" in (tmp_path / "SystemStructure.ssd").read_text()


def test_runner_outputs_and_metrics_json(gauss_seidel):
    out, stdout = gauss_seidel
    assert "Scenario A" in stdout and "LQI paper" in stdout and "10.78" in stdout
    metrics = json.loads((out / "metrics.json").read_text())
    assert set(metrics) == {"A", "D", "config", "claims", "outcome"}
    assert set(metrics["A"]["lqi"]) == {"E_ss", "OS", "t_s", "U_ms", "read_back"}
    assert set(metrics["D"]["lqrvi"]) == {"E_ss", "M_p", "t_rec", "U_ms", "read_back"}
    assert metrics["outcome"]["status"] == "complete" and metrics["outcome"]["partial"] == []
    # E_ss and U_ms recomputed from the CSV (samples k = 0..n-1) agree to 1e-12.
    for sc in ["A", "D"]:
        for c in ["lqi", "lqrvi"]:
            d = load(out, sc, c)[:-1]
            e_ss = np.degrees(np.sqrt(np.mean((d["theta_ref"] - d["theta"]) ** 2)))
            u_ms = np.mean(d["u"] ** 2)
            assert metrics[sc][c]["E_ss"] == pytest.approx(e_ss, rel=1e-12)
            assert metrics[sc][c]["U_ms"] == pytest.approx(u_ms, rel=1e-12)
    for sc in ["A", "D"]:
        assert (out / sc / "plot.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    report = (out / "report.md").read_text()
    assert "## Why rows differ from the article" in report and "| E_ss [deg] |" in report


@pytest.mark.parametrize("args,says", [
    (["--duration", "nan"], "not a positive, finite number"),
    (["--duration", "0"], "not a positive, finite number"),
    (["--dist", "/nonexistent/dist"], "fmu-build -- build"),
    (["--rvi-form", "sideways"], "possible values: recursive, output_modulation"),
])
def test_the_runner_refuses_what_it_cannot_run(tmp_path, args, says):
    r = subprocess.run([str(RUNNER), "run", "--out", str(tmp_path), *args], capture_output=True, text=True)
    assert r.returncode != 0
    assert says in r.stderr, r.stderr
    assert not (tmp_path / "metrics.json").exists()


@pytest.fixture(scope="module")
def rig_like(tmp_path_factory):
    out = tmp_path_factory.mktemp("rig_like")
    stdout = run_runner(out, "--scenario", "A", "--controller", "both", "--plant-model", "rig-like",
                        "--master", "jacobi-zero-start")
    return out, stdout


@pytest.mark.parametrize("controller", ["lqi", "lqrvi"])
def test_the_rig_like_plant_is_the_stated_options_under_jacobi(rig_like, controller):
    """Issue 14.2: `--plant-model rig-like` is exactly SPEC.md section 3's options, set by name
    in fmpy's simulate_ssp (a Jacobi master: the one sample of delay) on the model SSP, at
    simulate_ssp's start-up (connections at 0 before the first step)."""
    out, stdout = rig_like
    assert "plant the rig-like model (AeroPendulum.fmu), master jacobi-zero-start" in stdout
    ours = load(out, "A", controller)
    ps = parameters_for("A", controller)
    extra = {"plant.gravity": item("AeroPendulum", "gravity", "sin"), "plant.tau_c": 0.03, "plant.tau_s": 0.05,
             "plant.v_db": 0.5, "controller.encoder_cpr": 2400,
             "controller.derivative_source": item("LqRviController", "derivative_source", "dirty"),
             "controller.tau": 0.02}
    for name, value in extra.items():
        ps.parameters.append(Parameter(name=name, type="Real", value=str(value)))
    res = simulate_ssp(str(SSP), stop_time=60.0, step_size=T, parameter_set=ps)
    for fmpy_col, ours_col in [("plant.theta", "theta"), ("controller.u", "u")]:
        err = np.abs(res[fmpy_col] - ours[ours_col][1:]).max()
        assert err <= 1e-12, f"{fmpy_col}: {err:.3e}"
    # And it is not the linear plant.
    linear = simulate_ssp(str(SSP), stop_time=60.0, step_size=T, parameter_set=parameters_for("A", controller))
    assert np.abs(linear["plant.theta"] - res["plant.theta"]).max() > 1e-3
