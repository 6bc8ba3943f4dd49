"""A hand-written fmpy master for the Model Exchange loop (issue 15.5): AeroPendulum as ME
integrated by CVode (fmpy's own CVodeSolver), LqRviController as ME whose ticks are time
events (nextEventTime every T), ScenarioSignals as Co-Simulation. At each sample instant the
master enters Event Mode, gives the controller the plant's outputs at that instant, lets it
tick (fmi2NewDiscreteStates), reads u and hands it to the plant: the zero-delay sampled loop,
which FMI 2.0 Co-Simulation cannot give without the forbidden call order. It reproduces
`fmu-build run` (the Gauss-Seidel runner) for scenario A over 60 s, CVode at rtol 1e-10
against the runner's exact ZOH: LQI within 1e-7 rad and 1e-5 V; LQ-RVI within 2e-5 rad and
2e-4 V (its modulator, sech(alpha edot^2), amplifies the solver's error: measured 5.2e-6 rad)."""

from ctypes import POINTER, c_double

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model
from fmpy.sundials import CVodeSolver

from conftest import DIST, ROOT, Slave, item
from test_cross_tool import run_runner, load

T = 0.002
KT = 0.20706
GAINS = [9.57 / 7.14, 3.26 / 7.14, 1.08 / 7.14, -11.24 / 7.14]


class Me:
    def __init__(self, name):
        path = str(DIST / f"{name}.fmu")
        self.md = read_model_description(path)
        self.vrs = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Model(guid=self.md.guid, unzipDirectory=extract(path),
                             modelIdentifier=self.md.modelExchange.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()

    def set(self, **values):
        for k, v in values.items():
            self.fmu.setReal([self.vrs[k]], [float(v)])

    def get(self, *names):
        return self.fmu.getReal([self.vrs[n] for n in names])

    def event_iteration(self):
        while True:
            needed, terminate, _, _, defined, t_next = self.fmu.newDiscreteStates()
            assert not terminate
            if not needed:
                return t_next if defined else None


class NoInput:
    def apply(self, t, continuous=True, discrete=False, after_event=False):
        pass


@pytest.mark.parametrize("controller", ["lqi", "lqrvi"])
def test_the_model_exchange_loop_reproduces_the_gauss_seidel_runner(tmp_path, controller):
    out = tmp_path / "runner"
    run_runner(out, "--scenario", "A", "--controller", controller)
    ours = load(out, "A", controller)
    sig = Slave("ScenarioSignals", "signals")
    sig.start({"scenario": "A"}, exit=False)
    plant, ctl = Me("AeroPendulum"), Me("LqRviController")
    plant.set(Kt=KT)
    ctl.fmu.setInteger([ctl.vrs["controller"]], [item("LqRviController", "controller", controller)])
    ctl.fmu.setInteger([ctl.vrs["gain_source"]], [item("LqRviController", "gain_source", "explicit")])
    ctl.set(**dict(zip(["k_th", "k_thd", "k_thdd", "k_eps"], GAINS)))
    sig_out = [sig.vrs[n] for n in ["theta_ref", "u_dist", "tau_d", "e_noise"]]
    sig.fmu.exitInitializationMode()
    r, ud, td, en = sig.fmu.getReal(sig_out)
    plant.fmu.exitInitializationMode()
    plant.event_iteration()
    th, thd, thdd = plant.get("theta", "thetadot", "thetaddot")
    ctl.set(theta_ref=r, theta=th, thetadot=thd, thetaddot=thdd, e_noise=en)
    ctl.fmu.exitInitializationMode()
    t_event = ctl.event_iteration()
    assert t_event == pytest.approx(T)
    u = ctl.get("u")[0]
    plant.set(u=u, u_dist=ud, tau_d=td)
    plant.fmu.enterContinuousTimeMode()
    ctl.fmu.enterContinuousTimeMode()
    solver = CVodeSolver(nx=3, nz=2, get_x=plant.fmu.getContinuousStates, set_x=plant.fmu.setContinuousStates,
                         get_dx=plant.fmu.getDerivatives, get_z=plant.fmu.getEventIndicators,
                         get_nominals=plant.fmu.getNominalsOfContinuousStates, set_time=plant.fmu.setTime,
                         input=NoInput(), startTime=0.0, maxStep=T, relativeTolerance=1e-10)
    rows = [(0.0, th, u)]
    t = 0.0
    n = len(ours) - 1
    for k in range(n):
        t_next = t_event
        state_event, roots, t_reached = solver.step(t, t_next)
        assert not state_event, "no friction here: no state event"
        t = t_next
        plant.fmu.setTime(t)
        # Event Mode for both at the controller's time event.
        plant.fmu.enterEventMode()
        ctl.fmu.enterEventMode()
        sig.fmu.doStep(currentCommunicationPoint=k * T, communicationStepSize=T)
        r, ud, td, en = sig.fmu.getReal(sig_out)
        plant.set(u_dist=ud, tau_d=td)
        plant.event_iteration()
        th, thd, thdd = plant.get("theta", "thetadot", "thetaddot")
        ctl.fmu.setTime(t)
        ctl.set(theta_ref=r, theta=th, thetadot=thd, thetaddot=thdd, e_noise=en)
        t_event = ctl.event_iteration()
        assert t_event == pytest.approx((k + 2) * T, abs=1e-9)
        u = ctl.get("u")[0]
        plant.set(u=u)
        plant.fmu.enterContinuousTimeMode()
        ctl.fmu.enterContinuousTimeMode()
        solver.reset(t)
        rows.append((t, th, u))
    for f in (plant.fmu, ctl.fmu, sig.fmu):
        f.terminate()
        f.freeInstance()
    rows = np.array(rows)
    tol_theta, tol_u = (1e-7, 1e-5) if controller == "lqi" else (2e-5, 2e-4)
    assert np.abs(rows[:, 1] - ours["theta"]).max() <= tol_theta
    assert np.abs(rows[:, 2] - ours["u"]).max() <= tol_u
