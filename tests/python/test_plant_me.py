"""AeroPendulum as Model Exchange (issue 15): fmpy integrates the plant with CVode.

Tolerances: against the golden exact ZOH (linear, calibrated Kt), 1e-8 relative to each
column's largest magnitude with CVode at rtol 1e-12 (the ZOH is exact, so what is left is
the solver's error); against the Co-Simulation RK4 path with fine substeps: sin gravity and
the dead zone (smooth, or a kink) 1e-6 rad and rad/s with 1e-5 s substeps (measured 2e-8);
Coulomb friction and stiction 1e-5 rad and 3e-5 rad/s with 2e-6 s substeps. The RK4 path
finds a stop or a breakaway only to one substep, so it converges to the event-based ME
result at first order: 2.4e-4, 2.1e-5, 3.4e-6 rad for substeps of 1e-4, 1e-5, 2e-6 s."""

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import Golden, fmu_path, item

KT = 0.20706


def held(times, values):
    """A zero-order-held input for fmpy: each value from its time to the next (fmpy makes an
    input event at every repeated time)."""
    rows = []
    for k, v in enumerate(values):
        rows.append((times[k], v, 0.0, 0.0))
        if k + 1 < len(times):
            rows.append((times[k + 1], v, 0.0, 0.0))
    return np.array(rows, dtype=[("time", float), ("u", float), ("u_dist", float), ("tau_d", float)])


def test_model_exchange_with_cvode_matches_the_golden_zoh():
    g = Golden("plant_zoh_cal.csv")
    T = g.param("T")
    n = len(g["V"])
    t = np.arange(n) * T
    res = simulate_fmu(fmu_path("AeroPendulum"), fmi_type="ModelExchange", solver="CVode",
                       start_values={"Kt": KT}, input=held(np.append(t, n * T), np.append(g["V"], g["V"][-1])),
                       stop_time=(n - 1) * T, output_interval=T, relative_tolerance=1e-12,
                       output=["theta", "thetadot", "thetaddot"])
    # fmpy records an input event twice (before and after): keep the last row at each sample.
    times = res["time"]
    keep = [np.nonzero(np.isclose(times, tk, atol=1e-9))[0][-1] for tk in t]
    for col in ["theta", "thetadot", "thetaddot"]:
        want = g[col]
        got = res[col][keep]
        err = np.abs(got - want).max() / np.abs(want).max()
        assert err <= 1e-8, f"{col}: {err:.3e}"


NONLINEAR = [
    # name, options, volts, RK4 substep, tolerance theta, tolerance thetadot
    ("sin gravity", {"gravity": "sin"}, 4.0, 1e-5, 1e-6, 1e-6),
    ("dead zone", {"v_db": 0.5}, 2.0, 1e-5, 1e-6, 1e-6),
    ("Coulomb and stiction", {"tau_c": 0.03, "tau_s": 0.05}, 3.0, 2e-6, 1e-5, 3e-5),
    ("all of them", {"gravity": "sin", "tau_c": 0.03, "tau_s": 0.05, "v_db": 0.5}, 4.0, 2e-6, 1e-5, 3e-5),
]


@pytest.mark.parametrize("name,params,volts,substep,tol_theta,tol_rate", NONLINEAR, ids=[c[0] for c in NONLINEAR])
def test_model_exchange_with_cvode_matches_fine_rk4_co_simulation(name, params, volts, substep, tol_theta, tol_rate):
    """A voltage that drives the arm up, reverses (the arm stops, sticks, breaks away the other
    way) and goes into the dead zone."""
    start = {"Kt": KT}
    for k, v in params.items():
        start[k] = item("AeroPendulum", k, v) if isinstance(v, str) else v
    times = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 6.0])
    values = np.array([volts, -volts, 0.3, volts / 2, 0.0, 0.0])
    inp = held(times, values)
    me = simulate_fmu(fmu_path("AeroPendulum"), fmi_type="ModelExchange", solver="CVode", start_values=start,
                      input=inp, stop_time=5.0, output_interval=0.01, relative_tolerance=1e-10,
                      output=["theta", "thetadot"])
    cs = simulate_fmu(fmu_path("AeroPendulum"), start_values={**start, "rk4_max_substep": substep,
                                                                "integrator": item("AeroPendulum", "integrator", "rk4")},
                      input=inp, stop_time=5.0, step_size=0.01, output_interval=0.01, output=["theta", "thetadot"])
    t = np.round(np.arange(0, 5.0 + 1e-9, 0.01), 9)
    def at(res):
        idx = [np.nonzero(np.isclose(res["time"], tk, atol=1e-9))[0][-1] for tk in t]
        return res[idx]
    a, b = at(me), at(cs)
    assert np.abs(a["theta"]).max() > 0.05, "the arm moved"
    assert np.abs(a["theta"] - b["theta"]).max() <= tol_theta, name
    assert np.abs(a["thetadot"] - b["thetadot"]).max() <= tol_rate, name


def test_stiction_holds_the_arm_under_model_exchange():
    """Below the breakaway torque the arm does not creep: theta stays at 0 to the last digit."""
    res = simulate_fmu(fmu_path("AeroPendulum"), fmi_type="ModelExchange", solver="CVode",
                       start_values={"Kt": KT, "tau_c": 0.03, "tau_s": 0.05},
                       input=held(np.array([0.0, 2.0]), np.array([0.5, 0.5])), stop_time=2.0, output=["theta", "thetadot"])
    # 0.5 V drives Kt I = Kt 0.5 / 3 = 0.035 N m < 0.05 N m.
    assert np.all(res["theta"] == 0.0) and np.all(res["thetadot"] == 0.0)
