"""What a strict FMI 2.0 master sees (issue 12): the controller's sample clock under
accumulated time and large start times, outputs that change only in fmi2DoStep and are never
revised, the initial unknowns at startTime, status queries, logging categories, parameter
ranges and corrupted FMU states. Each test reproduced its defect on the code before the fix."""

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

from conftest import DIST, Slave, strict_gauss_seidel

T = 0.002
SSP = DIST / "AeroPendulumLoop.ssp"
DISCARD, ERROR = 2, 3


def ssp_parameters():
    return read_ssd(str(SSP)).system.parameterBindings[0].parameterValues[0]


def test_simulate_ssp_from_one_day_equals_the_run_from_zero_sample_for_sample():
    """simulate_ssp accumulates time (t += h). From startTime = 86400 s the drift reached
    2e-9 s within 0.58 s, and the controller's old 1e-6 T tolerance then put u one sample
    late (1710 of 2001 samples differed). Scenario A is time-invariant after t = 0, so both
    runs must be the same numbers."""
    cols = ["plant.theta", "plant.thetadot", "controller.u"]
    a = simulate_ssp(str(SSP), start_time=0.0, stop_time=4.0, step_size=T, parameter_set=ssp_parameters())
    b = simulate_ssp(str(SSP), start_time=86400.0, stop_time=86404.0, step_size=T,
                     parameter_set=ssp_parameters())
    assert len(a) == len(b) >= 2000
    for c in cols:
        assert np.array_equal(a[c], b[c]), f"{c}: {np.count_nonzero(a[c] != b[c])} samples differ"
    assert np.abs(a["plant.theta"]).max() > 0.1, "the arm moved"


def strict_loop(h, seconds=1.0, master="gauss-seidel"):
    """Controller and plant (scenario A, calibrated gains) in a master that reads outputs only
    after a step. Returns the times and every u read."""
    params = {}
    for p in ssp_parameters().parameters:
        comp, var = p.name.split(".", 1)
        params.setdefault(comp, {})[var] = float(p.value)
    sig, ctl, plant = (Slave(n, i) for n, i in [("ScenarioSignals", "s"), ("LqRviController", "c"),
                                                  ("AeroPendulum", "p")])
    for s, name in [(sig, "signals"), (ctl, "controller"), (plant, "plant")]:
        s.start(params[name], exit=False)
    n = round(seconds / h)
    if master == "gauss-seidel":
        rows = [(r[0], r[8]) for r in strict_gauss_seidel(sig, ctl, plant, n, h)]
    else:
        for s in (sig, ctl, plant):
            s.fmu.exitInitializationMode()
        rows = [(0.0, ctl.get(["u"])[0])]
        th, thd, thdd, u, r = 0.0, 0.0, 0.0, 0.0, 0.0
        for k in range(n):
            t = k * h
            sig.fmu.doStep(t, h)
            ctl.fmu.setReal([ctl.vrs[x] for x in ["theta_ref", "theta", "thetadot", "thetaddot"]],
                            [r, th, thd, thdd])
            ctl.fmu.doStep(t, h)
            plant.fmu.setReal([plant.vrs["u"]], [u])
            plant.fmu.doStep(t, h)
            r = sig.get(["theta_ref"])[0]
            th, thd, thdd = plant.get(["theta", "thetadot", "thetaddot"])
            u = ctl.get(["u"])[0]
            # A master that breaks section 4.2.4 (set, then get) still sees u unrevised.
            ctl.fmu.setReal([ctl.vrs["theta"]], [th + 0.5])
            assert ctl.get(["u"])[0] == u
            rows.append(((k + 1) * h, u))
    for s in (sig, ctl, plant):
        s.close()
    return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])


@pytest.mark.parametrize("master", ["gauss-seidel", "jacobi"])
def test_u_is_held_between_samples_and_never_revised(master):
    """With h = T / 2 the old controller showed a provisional tick after each step and a
    different one after the next (u = -0.127928 read at 0.002 s, -0.255856 at 0.003 s).
    Now every u read inside a sample [t_k, t_k+1) is the same, for h = T / 2, T and 3 T."""
    t_ref, u_ref = strict_loop(T, master=master)
    t_half, u_half = strict_loop(T / 2, master=master)
    k = np.floor(t_half / T + 1e-9).astype(int)
    for i in range(1, len(t_half)):
        if k[i] == k[i - 1]:
            assert u_half[i] == u_half[i - 1], f"u revised inside sample {k[i]} at t = {t_half[i]}"
    if master == "gauss-seidel":
        # Zero delay at any step size: the sample at t_k equals the h = T run's (the linear
        # plant's zero-order hold is exact for any step, so only rounding differs).
        on_grid = np.isclose(t_half / T, np.round(t_half / T))
        assert np.abs(u_half[on_grid] - u_ref).max() <= 1e-12
    t_3, u_3 = strict_loop(3 * T, seconds=0.996, master=master)
    assert len(u_3) == 167 and np.all(np.isfinite(u_3))
    assert len(set(u_3[1:20])) == 19, "a new tick at every communication point"


def test_the_controller_ticks_once_per_sample_over_long_accumulated_runs():
    """200,000 accumulated steps of T through FMU2Slave (the Rust suite runs 1e6 through the
    C ABI): eps of a constant error grows by e T per step, with no sample skipped or doubled."""
    s = Slave("LqRviController", "long")
    t, n = 86400.0, 200_000
    s.start({"controller": "lqi"}, exit=False, start_time=t)
    s.fmu.setReal([s.vrs["theta_ref"]], [1e-3])
    s.fmu.exitInitializationMode()
    for _ in range(n):
        s.fmu.doStep(t, T)
        t += T
    eps = s.get(["eps"])[0]
    s.close()
    assert eps == pytest.approx(1e-3 * T * (n + 1), rel=1e-9)


@pytest.mark.parametrize("start,scenario,name,want", [
    (35.0, "F", "theta_ref", math.radians(90.0)),   # F: the second step at 30 s
    (-1.0, "F", "theta_ref", 0.0),                  # before the first step
    (35.0, "E", "tau_d", None),                     # E: the payload torque from 30 s
    (20.05, "D", "u_dist", 1.0),                    # D: the +1 V pulse on [20, 20.1)
])
def test_signals_initial_outputs_are_at_start_time(start, scenario, name, want):
    """ScenarioSignals computed its initial outputs at t = 0: with startTime = 35 s and F,
    theta_ref read 60 deg in initialisation mode and 90 deg after it."""
    s = Slave("ScenarioSignals", "start")
    s.fmu.setupExperiment(startTime=start)
    s.fmu.enterInitializationMode()
    s.set({"scenario": scenario})
    during = s.get([name])[0]
    s.fmu.exitInitializationMode()
    after = s.get([name])[0]
    s.close()
    assert during == after
    if want is None:
        assert after != 0.0
    else:
        assert after == pytest.approx(want, abs=1e-15)


def raw_status(s, function, *args):
    """Calls an fmi2 function through ctypes without fmpy's exception, returns its status."""
    f = getattr(s.fmu.dll, function)
    return f(s.fmu.component, *args)


def test_status_queries_the_fmu_cannot_answer_return_discard():
    from ctypes import byref, c_double, c_int, c_char_p
    s = Slave("AeroPendulum", "status")
    s.start({})
    s.fmu.doStep(0.0, T)
    i, d, p = c_int(0), c_double(0.0), c_char_p()
    assert raw_status(s, "fmi2GetStatus", 0, byref(i)) == DISCARD            # fmi2DoStepStatus
    assert raw_status(s, "fmi2GetIntegerStatus", 0, byref(i)) == DISCARD
    assert raw_status(s, "fmi2GetStringStatus", 2, byref(p)) == DISCARD      # fmi2PendingStatus
    assert raw_status(s, "fmi2GetRealStatus", 0, byref(d)) == DISCARD        # not a Real status
    assert raw_status(s, "fmi2GetBooleanStatus", 0, byref(i)) == DISCARD     # not a Boolean one
    assert raw_status(s, "fmi2GetRealStatus", 2, byref(d)) == 0 and d.value == pytest.approx(T)
    assert raw_status(s, "fmi2GetBooleanStatus", 3, byref(i)) == 0 and i.value == 0
    assert any(m[0] == DISCARD and m[1] == "logStatusDiscard" for m in s.messages), s.messages
    s.fmu.doStep(T, T)  # the instance is fine
    s.close()


def test_errors_are_not_logged_when_logging_is_off():
    s = Slave("LqRviController", "quiet", logging_on=False)
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.set({"R": 0.0})
    with pytest.raises(FMICallException):
        s.fmu.exitInitializationMode()
    assert s.messages == []
    s.fmu.freeInstance()
    # loggingOn, then fmi2SetDebugLogging(fmi2False, {"logStatusError"}).
    t = Slave("LqRviController", "errors-off")
    t.fmu.setDebugLogging(False, ["logStatusError"])
    t.fmu.setupExperiment(startTime=0.0)
    t.fmu.enterInitializationMode()
    t.set({"R": 0.0})
    with pytest.raises(FMICallException):
        t.fmu.exitInitializationMode()
    assert not [m for m in t.messages if m[0] == ERROR], t.messages
    t.fmu.freeInstance()


def test_a_parameter_outside_its_range_is_discarded_and_not_set():
    s = Slave("LqRviController", "range")
    s.start({}, exit=False)
    before = s.get(["alpha_max"])[0]
    assert raw_status(s, "fmi2SetReal", *real_args(s, "alpha_max", -1.0)) == DISCARD
    assert s.get(["alpha_max"])[0] == before
    assert "outside" in s.messages[-1][2] and s.messages[-1][1] == "logStatusDiscard"
    s.fmu.exitInitializationMode()
    s.close()


def real_args(s, name, value):
    from ctypes import c_double, c_size_t, c_uint
    vr = (c_uint * 1)(s.vrs[name])
    v = (c_double * 1)(value)
    return vr, c_size_t(1), v


def test_every_single_byte_corruption_of_a_state_is_refused():
    """The state had a header but no checksum: 195 of 248 single-byte corruptions loaded."""
    s = Slave("LqRviController", "state")
    s.start({})
    s.fmu.setReal([s.vrs["theta_ref"]], [1.0])
    s.fmu.doStep(0.0, T)
    good = bytes(s.fmu.serializeFMUstate(s.fmu.getFMUstate()))
    accepted = 0
    for i in range(len(good)):
        bad = bytearray(good)
        bad[i] ^= 0x5A
        try:
            s.fmu.deSerializeFMUstate(bytes(bad))
            accepted += 1
        except FMICallException:
            pass
    state = s.fmu.deSerializeFMUstate(good)
    s.fmu.setFMUstate(state)
    s.close()
    assert accepted == 0, f"{accepted} of {len(good)} corruptions accepted"
