"""The packaged LqRviController.fmu driven by fmpy: ctrl_lqi.csv and estimators.csv at
1e-12, the LQI with anti-windup in closed loop against closed_loop_A_lqi_aw_*.csv at 1e-9, the
Riccati design, initialisation errors, and sampling inside co-simulation."""

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

from conftest import SLAVES, Golden, Slave, fmu_path, strict_gauss_seidel



@pytest.mark.parametrize("fmi", ["2", "3"])
def test_lqi_matches_ctrl_lqi_csv(fmi):
    """Through the FMI 2.0 FMU (FMU2Slave) and the FMI 3.0 one (FMU3Slave)."""
    g = Golden("ctrl_lqi.csv")
    k = [float(x) for x in g.params["K"].split()]
    s = SLAVES[fmi]("LqRviController", instance="lqi")
    T = g.param("T")
    ins = ["theta", "thetadot", "thetaddot", "theta_ref"]
    outs = ["e", "eps", "u_raw", "u"]
    got = []
    # Row 0 in initialisation mode (the tick at t0); row i set before the step (t_i-1, t_i]:
    # outputs are read only after a step (FMI 2.0 section 4.2.4, SPEC.md section 6).
    s.start({"controller": "lqi", "gain_source": "explicit", "k_th": k[0], "k_thd": k[1], "k_thdd": k[2],
             "k_eps": k[3], "u_max": g.param("umax"), "T": g.param("T")}, exit=False)
    for i, row in enumerate(g.data):
        s.set_reals(ins, [row[g.columns.index(n)] for n in ins])
        if i == 0:
            s.fmu.exitInitializationMode()
        else:
            s.step((i - 1) * T, T)
        got.append(s.get(outs))
    s.close()
    got = np.array(got)
    for j, col in enumerate(outs):
        err = np.abs(got[:, j] - g[col]).max()
        assert err <= 1e-12, f"{col}: {err:.3e}"


def _replay_lqi(fmi, g, rows, delay):
    """ctrl_lqi.csv's LQI with its gains, fed `rows` (theta, thetadot, thetaddot, theta_ref)
    under `sensor_delay = delay`: e, eps, u per tick."""
    k = [float(x) for x in g.params["K"].split()]
    s = SLAVES[fmi]("LqRviController", instance="delay")
    T = g.param("T")
    s.start({"controller": "lqi", "gain_source": "explicit", "k_th": k[0], "k_thd": k[1], "k_thdd": k[2],
             "k_eps": k[3], "u_max": g.param("umax"), "T": T, "sensor_delay": delay}, exit=False)
    got = []
    for i, row in enumerate(rows):
        s.set_reals(["theta", "thetadot", "thetaddot", "theta_ref"], list(row))
        if i == 0:
            s.fmu.exitInitializationMode()
        else:
            s.step((i - 1) * T, T)
        got.append(s.get(["e", "eps", "u"]))
    s.close()
    return np.array(got)


@pytest.mark.parametrize("fmi", ["2", "3"])
@pytest.mark.parametrize("delay", [1, 2])
def test_sensor_delay_is_the_measurement_shifted(fmi, delay):
    """sensor_delay = d (issue 25.3) gives exactly the undelayed controller fed theta,
    thetadot and thetaddot d ticks late (the first measurement held before it), the
    reference on time; and it is not the undelayed run itself."""
    g = Golden("ctrl_lqi.csv")
    rows = np.array([[row[g.columns.index(n)] for n in ["theta", "thetadot", "thetaddot", "theta_ref"]]
                     for row in g.data])
    late = rows.copy()
    for i in range(len(rows)):
        late[i, :3] = rows[max(i - delay, 0), :3]
    delayed = _replay_lqi(fmi, g, rows, delay)
    shifted = _replay_lqi(fmi, g, late, 0)
    assert np.abs(delayed - shifted).max() == 0.0
    assert np.abs(delayed - _replay_lqi(fmi, g, rows, 0)).max() > 1e-6


@pytest.mark.parametrize("source,tau,suffix", [("backward", 0.0, "0.0"), ("dirty", 0.02, "0.02")])
def test_estimators_match_estimators_csv_through_u(source, tau, suffix):
    """With explicit gains e_j and no integral weight, u = -(estimate j) exactly."""
    g = Golden("estimators.csv")
    T = g.param("T")
    for gain, col in [("k_th", "x_quant2400"), ("k_thd", f"xd_tau{suffix}"), ("k_thdd", f"xdd_tau{suffix}")]:
        s = Slave("LqRviController", "est")
        gains = {"k_th": 0.0, "k_thd": 0.0, "k_thdd": 0.0, "k_eps": 0.0, gain: 1.0}
        s.start({"controller": "lqi", "gain_source": "explicit", "u_max": 1e9, "derivative_source": source,
                 "tau": tau, "encoder_cpr": int(g.param("cpr")), **gains}, exit=False)
        u = []
        for i, x in enumerate(g["x"]):
            s.fmu.setReal([s.vrs["theta"]], [x])
            if i == 0:
                s.fmu.exitInitializationMode()
            else:
                s.fmu.doStep((i - 1) * T, T)
            u.append(-s.get(["u"])[0])
        s.close()
        err = np.abs(np.array(u) - g[col]).max()
        assert err <= 1e-12, f"{col}: {err:.3e}"


def test_riccati_gains_and_residual():
    s = Slave("LqRviController", "ric")
    s.start({}, exit=False)
    names = ["gain_th", "gain_thd", "gain_thdd", "gain_eps", "riccati_residual"]
    before = s.get(names)  # calculated parameters are readable in initialisation mode
    s.fmu.exitInitializationMode()
    after = s.get(names)
    want = [2.54521808, 3.88411585, 0.22732573, -6.67148948]
    assert np.allclose(after[:4], want, rtol=0, atol=1e-7), after
    assert after[4] <= 1e-10
    assert before == after
    s.close()


@pytest.mark.parametrize("params,name", [
    ({"R": 0.0}, "R = 0"), ({"Kt": 0.0}, "Kt = 0"), ({"J": 0.0}, "J = 0"), ({"Lm": 0.0}, "Lm = 0"),
    ({"q_eps": 0.0}, "q_eps = 0"),
])
def test_impossible_designs_fail_initialisation_naming_the_parameter(params, name):
    s = Slave("LqRviController", "bad")
    s.start(params, exit=False)
    with pytest.raises(FMICallException):
        s.fmu.exitInitializationMode()
    text = " | ".join(m[2] for m in s.messages)
    assert "fmi2ExitInitializationMode" in text and name in text, text
    s.fmu.freeInstance()


@pytest.mark.parametrize("name", ["q_th", "q_thdd", "R", "Kt", "J", "Rm", "Lm", "B", "K"])
def test_negative_design_values_are_refused_by_their_declared_minimum(name):
    # The declared min = 0 (modelDescription.xml) refuses them at fmi2SetReal, in any master.
    s = Slave("LqRviController", "bad")
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    with pytest.raises(FMICallException):
        s.fmu.setReal([s.vrs[name]], [-1.0])
    text = " | ".join(m[2] for m in s.messages)
    assert name in text and "-1" in text, text
    s.fmu.freeInstance()


@pytest.mark.parametrize("name", ["T", "u_max", "thd_max", "thdd_max"])
def test_zero_is_refused_at_the_set_where_the_range_is_declared_exclusive(name):
    # Declared > 0 (min = 0, exclusive): 0 is refused by fmi2SetReal with the range "(0, inf)".
    s = Slave("LqRviController", "bad")
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    with pytest.raises(FMICallException):
        s.fmu.setReal([s.vrs[name]], [0.0])
    text = " | ".join(m[2] for m in s.messages)
    assert f"'{name}'" in text and "outside (0, inf)" in text, text
    s.fmu.freeInstance()


def run_constant(h, n_steps, controller="lqrvi"):
    """Constant inputs (a 60 deg reference, the arm at 10 deg), stepped by h."""
    s = Slave("LqRviController", "h")
    s.start({"controller": controller})
    s.fmu.setReal([s.vrs["theta_ref"], s.vrs["theta"]], [np.radians(60), np.radians(10)])
    t = 0.0
    for _ in range(n_steps):
        s.fmu.doStep(t, h)
        t += h
    out = s.get(["u", "eps", "m"])
    s.close()
    return out


def test_steps_spanning_several_samples_run_every_tick():
    fine = run_constant(0.002, 8 * 50)
    coarse = run_constant(0.016, 50)   # accumulated t carries fmpy-like float jitter
    assert fine == coarse


def test_steps_that_are_not_multiples_of_t_are_handled_exactly():
    # 0.003 s steps: 0.012 s = 4 steps covers the instants 2, 4, ..., 12 ms (six ticks, after
    # the one at t0), like six 2 ms steps.
    assert run_constant(0.003, 4) == run_constant(0.002, 6)


def test_simulate_fmu_with_its_default_step_size():
    """fmpy picks the output interval itself; the result must still be 500 Hz sampling."""
    res = simulate_fmu(fmu_path("LqRviController"), start_values={"theta_ref": np.radians(60)},
                       output=["u", "eps"], stop_time=4.0)
    eps = res["eps"][-1]
    # Arm held at 0: e = 60 deg; LQ-RVI's modulator sees edot = 0 after the step, so eps
    # integrates e at 500 Hz: the ticks at 2 ms .. 4 s (at t0 the reference's impulse rate
    # gives m = 0).
    assert eps == pytest.approx(np.radians(60) * 0.002 * 2000 * 1.0, rel=1e-3)


def sech(x):
    e = np.exp(-abs(x))
    return 2.0 * e / (1.0 + e * e)


def test_increment_reading_integrates_at_the_modulated_rate():
    """rvi_form = increment (SPEC.md section 3): eps[k] = eps[k-1] + m (e + Ka brk) T, checked
    against the law written out here, with the reference derivatives as inputs and a braking
    reference (rate and acceleration of opposite signs)."""
    T, ka, amax, dmax, thd_max, thdd_max = 0.002, 8.18, 0.5, 25.6, 1.0, 10.0
    r, th, thd, rd, rdd = 1.0, 0.4, 0.1, 0.3, -2.0
    s = Slave("LqRviController", "increment")
    s.start({"controller": "lqrvi", "rvi_form": "increment", "reference_derivative": "inputs",
             "Ka": ka, "alpha_max": amax, "delta_max": dmax, "thd_max": thd_max, "thdd_max": thdd_max,
             "T": T}, exit=False)
    s.fmu.setReal([s.vrs[n] for n in ["theta_ref", "theta", "thetadot", "theta_ref_dot", "theta_ref_ddot"]],
                  [r, th, thd, rd, rdd])
    s.fmu.exitInitializationMode()
    eps = [s.get(["eps"])[0]]
    for k in range(9):
        s.fmu.doStep(k * T, T)
        eps.append(s.get(["eps"])[0])
    m_fmu = s.get(["m"])[0]
    s.close()
    alpha = amax * (0.01 + sech(abs(rd) / thd_max))
    delta = dmax * (0.01 + sech(abs(rdd) / thdd_max))
    q = rdd * rd
    brk = rdd * np.tanh(delta * q) ** 2 if q < 0 else 0.0
    m = sech(alpha * (rd - thd) ** 2)
    assert 0.0 < m < 1.0 and brk != 0.0
    assert m_fmu == pytest.approx(m, rel=1e-14)
    inc = m * ((r - th) + ka * brk) * T
    want = [(k + 1) * inc for k in range(10)]
    assert np.allclose(eps, want, rtol=1e-12, atol=0), (eps, want)


@pytest.mark.parametrize("anti_windup", ["clamping", "back_calculation"])
def test_the_lqi_with_anti_windup_matches_its_closed_loop_golden(anti_windup):
    """SPEC.md section 3's LQI with anti-windup (controller = lqi_aw): the packaged signals,
    controller and plant FMUs in the zero-delay loop on experiment A, the golden's explicit
    high-gain design; theta, thetadot, thetaddot and u at every one of its 2000 rows (1e-9,
    golden/README.md). The plain LQI with the same gains winds up and leaves it."""
    g = Golden(f"closed_loop_A_lqi_aw_{anti_windup}.csv")
    assert g.params["anti_windup"] == anti_windup
    k = [float(x) for x in g.params["K"].split()]
    T = g.param("T")

    def loop(controller):
        sig, ctl, plant = Slave("ScenarioSignals", "s"), Slave("LqRviController", "c"), Slave("AeroPendulum", "p")
        sig.start({"scenario": "A"}, exit=False)
        ctl.start({"controller": controller, "anti_windup": anti_windup, "t_track": g.param("t_track"),
                   "gain_source": "explicit", "k_th": k[0], "k_thd": k[1], "k_thdd": k[2], "k_eps": k[3],
                   "u_max": g.param("umax"), "T": T}, exit=False)
        plant.start({"Kt": g.param("plant_Kt")}, exit=False)
        rows = np.array(list(strict_gauss_seidel(sig, ctl, plant, len(g.data) - 1, T)))
        for s in (sig, ctl, plant):
            s.close()
        return rows

    rows = loop("lqi_aw")
    assert np.abs(rows[:, 1] - g["r"]).max() == 0.0
    for j, col in [(5, "theta"), (6, "thetadot"), (7, "thetaddot"), (8, "u")]:
        err = np.abs(rows[:, j] - g[col]) / np.maximum(np.abs(g[col]), 1.0)
        assert err.max() <= 1e-9, f"{col}: {err.max():.3e}"
    plain = loop("lqi")
    assert np.abs(plain[:, 8] - g["u"]).max() > 0.1
