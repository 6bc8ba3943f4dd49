"""libcosim (the Open Simulation Platform's co-simulation library, libcosimpy 0.0.6 bundling
libcosim 0.11.2) as a third master (issue 26.1, first part): every FMI 2.0 FMU loads with the
variables libcosim can see, and the plant and the signal source alone step as fmpy steps them.

libcosim's step size is an integer number of nanoseconds: `from_step_size(0.002)` truncates to
0 and the process dies in the first step, so every execution here is built with 2_000_000.
libcosim ignores FMI 2.0 Enumeration variables (it logs a warning per variable), which the
tests hold as the known limitation; issue 26's item 3 is about how a user configures the
controller there."""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import fmu_path, item

# Pinned in tests/requirements.txt; imported plainly so that a missing install fails.
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

STEP_NS = 2_000_000  # 2 ms, the controller's sample period

log_output_level(CosimLogLevel.ERROR)


class Execution:
    """A libcosim execution of one FMU, its slave kept alive beside it (libcosimpy frees a
    slave whose Python object is collected, under the execution's feet)."""

    def __init__(self, name):
        self.path = fmu_path(name)
        self.md = read_model_description(self.path)
        self.vrs = {v.name: v.valueReference for v in self.md.modelVariables}
        self.ex = CosimExecution.from_step_size(step_size=STEP_NS)
        self.slave = CosimLocalSlave(fmu_path=self.path, instance_name=name.lower())
        self.index = self.ex.add_local_slave(self.slave)
        self.observer = CosimObserver.create_last_value()
        self.ex.add_observer(self.observer)

    def set(self, values):
        for name, v in values.items():
            self.ex.real_initial_value(self.index, self.vrs[name], float(v))

    def run(self, steps, outputs):
        """Steps `steps` times; the outputs after each step."""
        vrs = [self.vrs[n] for n in outputs]
        rows = []
        for _ in range(steps):
            assert self.ex.step(), self.ex.status()
            rows.append(self.observer.last_real_values(self.index, vrs))
        return np.array(rows)


@pytest.mark.parametrize("name", ["AeroPendulum", "LqRviController", "ScenarioSignals", "RigAdapter"])
def test_every_fmu_loads_with_every_variable_but_the_enumerations(name):
    """libcosim instantiates each FMU and sees each of its variables by value reference and
    name, except the Enumerations, which libcosim 0.11.2 does not support."""
    e = Execution(name)
    seen = {v.name.decode() if isinstance(v.name, bytes) else v.name: v.reference for v in e.ex.slave_variables(e.index)}
    declared = {v.name: v.valueReference for v in e.md.modelVariables if v.type != "Enumeration"}
    assert seen == declared
    enums = [v.name for v in e.md.modelVariables if v.type == "Enumeration"]
    assert enums and not set(enums) & set(seen), "the enumerations are the limitation issue 26.3 is about"


def test_the_plant_alone_equals_fmpy():
    """Kt = 0.20706, u = 6 V, 5 s: libcosim's theta after each step is fmpy's simulate_fmu at the
    same instants (the same FMU stepped the same way; the rest is rounding)."""
    e = Execution("AeroPendulum")
    e.set({"Kt": 0.20706, "u": 6.0})
    got = e.run(2500, ["theta", "thetadot"])
    ref = simulate_fmu(e.path, start_values={"Kt": 0.20706, "u": 6.0}, output=["theta", "thetadot"],
                       step_size=0.002, stop_time=5.0, output_interval=0.002)
    for j, col in enumerate(["theta", "thetadot"]):
        err = np.abs(got[:, j] - ref[col][1:]).max()
        assert err <= 1e-12, f"{col}: {err:.3e}"
    assert abs(got[-1, 0]) > 0.5, "the arm moved"


def test_the_signal_source_alone_equals_fmpy():
    """The scenario signals with their default start values (experiment A's +60 deg step),
    2 s: theta_ref after each step is fmpy's."""
    e = Execution("ScenarioSignals")
    got = e.run(1000, ["theta_ref"])
    ref = simulate_fmu(e.path, output=["theta_ref"], step_size=0.002, stop_time=2.0, output_interval=0.002)
    assert np.abs(got[:, 0] - ref["theta_ref"][1:]).max() <= 1e-12
    assert got[-1, 0] == pytest.approx(np.radians(60.0))


# A loop loaded from an SSP runs in a child process: libcosim aborts the whole process on an
# error it does not catch (an FMU that refuses initialisation, a bad SSD), which would take
# the test session with it.
SSP_RUN = r"""
import json, sys
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
log_output_level(CosimLogLevel.ERROR)
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimObserver import CosimObserver
path, steps = sys.argv[1], int(sys.argv[2])
ex = CosimExecution.from_ssp_file(path)  # no step size: the SSD's osp:FixedStepAlgorithm
idx = {i.name.decode(): i.index for i in ex.slave_infos()}
refs = {n: {v.name.decode(): (v.reference, v.type) for v in ex.slave_variables(i)} for n, i in idx.items()}
obs = CosimObserver.create_last_value()
ex.add_observer(obs)
rows = []
for _ in range(steps):
    assert ex.step()
    rows.append([obs.last_real_values(idx[c], [refs[c][v][0]])[0] for c, v in [("plant", "theta"), ("controller", "u")]])
ints = {}
for c, names in [("controller", ["controller", "rvi_form", "gain_source"]), ("signals", ["scenario"])]:
    have = [n for n in names if n in refs[c]]
    if steps and have:
        ints.update(zip(have, obs.last_integer_values(idx[c], [refs[c][n][0] for n in have])))
reals = {}
if steps:
    for c, v in [("controller", "k_th"), ("controller", "k_eps"), ("plant", "Kt")]:
        if v in refs[c]:
            reals[f"{c}.{v}"] = obs.last_real_values(idx[c], [refs[c][v][0]])[0]
status = ex.status()
print(json.dumps({"slaves": sorted(idx), "step_ns": None, "time_ns": status.current_time, "rows": rows,
                  "integers": ints, "reals": reals, "integer_variables": sorted(
                      f"{c}.{n}" for c in refs for n, (_, t) in refs[c].items() if int(t) == 1)}))
"""


def ssp_run(path, steps, tmp_path):
    import json
    import subprocess
    import sys
    script = tmp_path / "ssp_run.py"
    script.write_text(SSP_RUN)
    r = subprocess.run([sys.executable, str(script), str(path), str(steps)], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("ssp,steps", [("AeroPendulumLoop.ssp", 5), ("AeroPendulumRigLoop.ssp", 0)])
def test_both_ssps_load_without_a_step_size_and_their_component_bindings_apply(ssp, steps, tmp_path):
    """Issue 26.2: `from_ssp_file` without a step size reads the SSD's osp:FixedStepAlgorithm
    (2 ms); the model loop's real-valued bindings, on its components, reach the FMUs (the
    rig loop is only loaded: stepping it needs a rig)."""
    from conftest import DIST
    r = ssp_run(DIST / ssp, steps, tmp_path)
    assert r["slaves"] == ["controller", "plant", "signals"]
    if steps:
        assert r["time_ns"] == steps * STEP_NS
        assert r["reals"]["plant.Kt"] == 0.20706
        assert r["reals"]["controller.k_th"] == pytest.approx(9.57 / 7.14, rel=1e-12)


def test_the_calibrated_lqrvi_experiment_a_runs_in_libcosim_from_the_integer_ssp_alone(tmp_path):
    """Issue 26.3: `fmu-build build --integer-enumerations` (dist-integer/) declares the
    enumerations as Integers, so the SSP's bindings choose LQ-RVI, the explicit calibrated gains,
    the recursive reading and scenario A in libcosim too, from the SSP alone. Its loop is our
    `--master jacobi`: both resolve the initial values in initialisation mode (the controller's
    u at t = 0 already answers theta_ref at t = 0; issue 26.4), so the two agree sample for
    sample."""
    import csv
    import subprocess
    from conftest import ROOT
    integer = ROOT / "dist-integer"
    r = ssp_run(integer / "AeroPendulumLoop.ssp", 10000, tmp_path)
    assert r["integers"] == {"controller": 2, "rvi_form": 1, "gain_source": 2, "scenario": 1}
    assert "controller.controller" in r["integer_variables"]
    ours = tmp_path / "ours"
    run = subprocess.run([str(ROOT / "target/release/fmu-build"), "run", "--scenario", "A", "--controller", "lqrvi",
                          "--master", "jacobi", "--duration", "20", "--out", str(ours)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    rows = list(csv.DictReader((ours / "A" / "lqrvi.csv").open()))
    theta = np.array([float(w["theta"]) for w in rows])
    u = np.array([float(w["u"]) for w in rows])
    got = np.array(r["rows"])
    # libcosim's row k is after its step k + 1 (t = (k + 1) T); ours starts at t = 0.
    assert len(got) == len(theta) - 1
    assert np.abs(got[:, 0] - theta[1:]).max() <= 1e-9
    assert np.abs(got[:, 1] - u[1:]).max() <= 1e-9
    # LQ-RVI as printed under a sample of delay is slow (33 deg after 20 s): it moved, though.
    assert 20.0 < np.degrees(theta[-1]) < 60.0


def test_the_integer_flavour_changes_only_how_enumerations_are_declared():
    """Same GUID, value references, names, causalities and start values as the standard
    FMUs; every Enumeration is an Integer from 1 to its item count, the items listed in its
    description."""
    from conftest import DIST, ROOT
    for name in ["AeroPendulum", "LqRviController", "ScenarioSignals", "RigAdapter"]:
        std = read_model_description(str(DIST / f"{name}.fmu"))
        flat = read_model_description(str(ROOT / "dist-integer" / f"{name}.fmu"))
        assert flat.guid == std.guid
        assert len(flat.modelVariables) == len(std.modelVariables)
        for a, b in zip(std.modelVariables, flat.modelVariables):
            assert (a.name, a.valueReference, a.causality, a.variability, a.start) == \
                   (b.name, b.valueReference, b.causality, b.variability, b.start)
            if a.type == "Enumeration":
                items = a.declaredType.items
                assert b.type == "Integer" and (int(b.min), int(b.max)) == (1, len(items))
                assert all(f"{i + 1} = {it.name}" in b.description for i, it in enumerate(items))
            else:
                assert b.type == a.type


BY_HAND = r"""
import json, sys
from fmpy import read_model_description
from fmpy.ssp.ssd import read_ssd
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
log_output_level(CosimLogLevel.ERROR)
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave
dist, law, steps, scenario = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
ssd = read_ssd(f"{dist}/AeroPendulumLoop.ssp")
ex = CosimExecution.from_step_size(2_000_000)
slaves, index, vrs = {}, {}, {}
for c in ssd.system.elements:
    path = f"{dist}/{c.source.split('/')[-1]}"
    slaves[c.name] = CosimLocalSlave(fmu_path=path, instance_name=c.name)
    index[c.name] = ex.add_local_slave(slaves[c.name])
    vrs[c.name] = {v.name: v.valueReference for v in read_model_description(path).modelVariables}
# The loop's connections: the SSD's, which fmu-build writes from its one connection table.
for k in ssd.system.connections:
    ex.connect_real_variables(index[k.startElement], vrs[k.startElement][k.startConnector],
                              index[k.endElement], vrs[k.endElement][k.endConnector])
# The calibrated preset as the SSD binds it, on the integer flavour (Enumerations as Integers).
for p in ssd.system.parameterBindings[0].parameterValues[0].parameters:
    comp, var = p.name.split(".", 1)
    if p.name in ("controller.controller", "signals.scenario"):
        continue  # chosen below
    if p.type == "Integer":
        ex.integer_initial_value(index[comp], vrs[comp][var], int(p.value))
    else:
        ex.real_initial_value(index[comp], vrs[comp][var], float(p.value))
ex.integer_initial_value(index["controller"], vrs["controller"]["controller"], law)
ex.integer_initial_value(index["signals"], vrs["signals"]["scenario"], scenario)
obs = CosimObserver.create_last_value()
ex.add_observer(obs)
rows = []
for _ in range(steps):
    assert ex.step()
    rows.append([obs.last_real_values(index["plant"], [vrs["plant"]["theta"]])[0],
                 obs.last_real_values(index["controller"], [vrs["controller"]["u"]])[0]])
print(json.dumps(rows))
"""


@pytest.mark.parametrize("law,name,scenario,seconds", [(1, "lqi", "A", 10), (2, "lqrvi", "A", 10),
                                                      (2, "lqrvi", "D", 42)])
def test_the_loop_built_by_hand_runs_a_and_d_equal_to_the_runner(law, name, scenario, seconds, tmp_path):
    """Issue 26.1: the three FMUs (integer flavour) connected by hand in libcosim from the
    SSD's connections, the calibrated preset set as initial values and the law chosen: each
    law's experiment A equals our Jacobi run (the same start-up, see above) to 1e-9; so does D,
    whose voltage pulses at 20 s and 40 s would show any shift of one loop against the other."""
    import csv
    import json
    import subprocess
    import sys
    from conftest import ROOT
    script = tmp_path / "by_hand.py"
    script.write_text(BY_HAND)
    steps = round(seconds / 0.002)
    r = subprocess.run([sys.executable, str(script), str(ROOT / "dist-integer"), str(law), str(steps),
                        str(item("ScenarioSignals", "scenario", scenario))],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    got = np.array(json.loads(r.stdout.strip().splitlines()[-1]))
    ours = tmp_path / "ours"
    run = subprocess.run([str(ROOT / "target/release/fmu-build"), "run", "--scenario", scenario, "--controller",
                          name, "--master", "jacobi", "--duration", str(seconds), "--out", str(ours)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    rows = list(csv.DictReader((ours / scenario / f"{name}.csv").open()))
    theta = np.array([float(w["theta"]) for w in rows])
    u = np.array([float(w["u"]) for w in rows])
    assert len(got) == len(theta) - 1
    assert np.abs(got[:, 0] - theta[1:]).max() <= 1e-9
    assert np.abs(got[:, 1] - u[1:]).max() <= 1e-9
    assert np.degrees(np.abs(theta).max()) > 10.0
