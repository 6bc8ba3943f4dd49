"""The packaged AeroPendulum.fmu driven by fmpy, against the golden trajectories.

Tolerances (../shared/golden/README.md): 1e-12 relative to the column's largest magnitude
for the ZOH files, 1e-12 absolute for the RK4 files.
"""

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import SLAVES, Golden, Slave, fmu_path, item

CASES = [
    ("plant_zoh_table1.csv", {}, ["theta", "thetadot", "thetaddot"], True),
    ("plant_zoh_cal.csv", {"Kt": 0.20706}, ["theta", "thetadot", "thetaddot"], True),
    ("plant_rk4_cal.csv", {"Kt": 0.20706, "rk4_max_substep": 0.0002, "integrator": "rk4"},
     ["theta", "thetadot", "thetaddot"], False),
    ("plant_physical_sin_cal.csv", {"Kt": 0.20706, "rk4_max_substep": 0.0001, "gravity": "sin"},
     ["theta", "thetadot", "I"], False),
]
GOLDEN_COLS = {"I": ["theta", "omega", "current"]}


@pytest.mark.parametrize("fmi", ["2", "3"])
@pytest.mark.parametrize("file,params,cols,relative", CASES, ids=[c[0] for c in CASES])
def test_plant_matches_golden_in_fmpy(file, params, cols, relative, fmi):
    """Through the FMI 2.0 FMU (FMU2Slave) and the FMI 3.0 one (FMU3Slave)."""
    g = Golden(file)
    T = g.param("T")
    s = SLAVES[fmi]()
    s.start(params)
    sim = []
    for k, v in enumerate(g["V"]):
        sim.append(s.get(cols))
        s.set_reals(["u"], [v])
        s.step(k * T, T)
    s.close()
    sim = np.array(sim)
    for j, col in enumerate(GOLDEN_COLS.get(cols[2], ["theta", "thetadot", "thetaddot"])):
        want = g[col]
        scale = max(np.abs(want).max(), 1e-300) if relative else 1.0
        err = np.abs(sim[:, j] - want).max() / scale
        assert err <= 1e-12, f"{file} {col}: error {err:.3e}"


def test_zoh_is_exact_for_fmpy_default_step_sizes():
    """fmpy picks the step itself (0.06 here, the last one with float jitter); the exact
    ZOH gives the same theta at those instants as 500 Hz stepping."""
    inp = np.array([(0.0, 6.0), (60.0, 6.0)], dtype=[("time", float), ("u", float)])
    coarse = simulate_fmu(fmu_path("AeroPendulum"), start_values={"Kt": 0.20706}, input=inp,
                          output=["theta"], stop_time=60.0)
    fine = simulate_fmu(fmu_path("AeroPendulum"), start_values={"Kt": 0.20706}, input=inp,
                        output=["theta"], stop_time=60.0, step_size=0.002, output_interval=0.002)
    assert len(coarse) < len(fine) / 10
    ft = fine["time"]
    for t, theta in zip(coarse["time"], coarse["theta"]):
        k = int(round(t / 0.002))
        assert abs(ft[k] - t) < 1e-9
        assert abs(fine["theta"][k] - theta) <= 1e-12 * max(1.0, abs(theta)), t


def test_simulate_fmu_runs_the_nonlinear_plant_with_logging():
    msgs = []
    res = simulate_fmu(fmu_path("AeroPendulum"),
                       start_values={"Kt": 0.20706, "gravity": item("AeroPendulum", "gravity", "sin"), "tau_c": 0.01, "tau_s": 0.02, "v_db": 0.3},
                       output=["theta", "I"], stop_time=2.0, step_size=0.002,
                       debug_logging=True, logger=lambda *a: msgs.append(a))
    assert np.all(np.isfinite(res["theta"]))
    assert any(b"RK4" in (m[4] if isinstance(m[4], bytes) else str(m[4]).encode()) for m in msgs), msgs


@pytest.mark.parametrize("name", ["Kt", "J", "Rm", "Lm"])
def test_bad_parameters_are_refused_at_the_set_with_the_name_and_the_range(name):
    # Kt, J, Rm and Lm are declared > 0 (min = 0, exclusive: the reference and the message say
    # "(0, inf)"), so 0 is refused at fmi2SetReal like a negative value, in fmpy as in any master.
    for value in [0.0, -1.0]:
        msgs = []
        with pytest.raises(Exception):
            simulate_fmu(fmu_path("AeroPendulum"), start_values={name: value}, stop_time=0.1,
                         debug_logging=True, logger=lambda *a: msgs.append(a))
        text = " ".join(str(m[4]) for m in msgs)
        assert f"'{name}'" in text and "outside (0, inf)" in text and "fmi2SetReal" in text, text


def test_set_output_or_nan_is_refused_and_loses_nothing():
    s = Slave(instance="misuse")
    s.start({"Kt": 0.20706})
    from fmpy.fmi1 import FMICallException
    with pytest.raises(FMICallException):
        s.fmu.setReal([s.vrs["theta"]], [1.0])
    assert "'theta'" in s.messages[-1][2] and "output" in s.messages[-1][2], s.messages
    s.fmu.setReal([s.vrs["u"]], [4.0])
    with pytest.raises(FMICallException):
        s.fmu.setReal([s.vrs["u"]], [float("nan")])
    s.fmu.doStep(0.0, 0.5)
    i_after = s.get(["I"])[0]
    assert 0 < i_after < 4.0 / 3.0 + 1e-9, "u kept its value 4 V, the NaN was refused"
    with pytest.raises(FMICallException):
        s.fmu.doStep(0.25, 0.1)  # not the end of the previous step
    with pytest.raises(FMICallException):
        s.fmu.doStep(0.5, 0.0)
    s.fmu.doStep(0.5, 0.1)
    s.close()
