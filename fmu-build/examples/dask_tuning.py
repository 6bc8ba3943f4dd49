"""Tuning trials beyond one machine: the trial of `fmu-build tune` evaluated with fmpy on
dask.distributed workers.

A trial is experiment A (+60 deg step) for 40 s: ScenarioSignals, LqRviController (LQ-RVI,
gains by the Riccati design from the trial's Q and R on the preset's Kt) and AeroPendulum in
a Gauss-Seidel loop at 2 ms, with the start values bound in dist/AeroPendulumLoop.ssp (the
calibrated preset). Its cost is Eq. 40: J_e = integral of e^2 + u^2 dt, e in deg, u in V,
exactly as the Rust tuner computes it (the tests check they agree).

    .venv/bin/python fmu-build/examples/dask_tuning.py --trials 32              # LocalCluster
    .venv/bin/python fmu-build/examples/dask_tuning.py --scheduler tcp://host:8786

On a cluster every worker needs fmpy and the FMUs at the same path (a shared filesystem);
this file itself is sent to the workers (Client.upload_file).
"""

import argparse
import json
import math
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]
NAMES = ["q_th", "q_thd", "q_thdd", "q_eps", "R", "Ka", "alpha_max", "delta_max"]
START = [1.0, 1.0, 1.0, 1.0, 0.1, 1.0, 1.0, 0.1]
STEP = 0.002
TRIAL_SECONDS = 40.0


def from_unit(x):
    """The same map as fmu-build/src/tune/space.rs: q and R log-uniform in 1e-3..100, the
    RVI parameters linear in 0..10."""
    x = [min(max(v, 0.0), 1.0) for v in x]
    return [10 ** (-3.0 + 5.0 * v) for v in x[:5]] + [10.0 * v for v in x[5:]]


def to_unit(p):
    """The inverse of from_unit."""
    return [(math.log10(v) + 3.0) / 5.0 for v in p[:5]] + [v / 10.0 for v in p[5:]]


def halton(k):
    """Point k of the 8-dimensional Halton sequence (as space.rs)."""
    out = []
    for b in (2, 3, 5, 7, 11, 13, 17, 19):
        f, r, i = 1.0, 0.0, k + 1
        while i > 0:
            f /= b
            r += f * (i % b)
            i //= b
        out.append(r)
    return out


def bound_start_values(dist):
    """{component: {variable: value}} from the .ssd's parameter bindings."""
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(pathlib.Path(dist) / "AeroPendulumLoop.ssp"))
    start = {"signals": {}, "controller": {}, "plant": {}}
    for p in ssd.system.parameterBindings[0].parameterValues[0].parameters:
        comp, var = p.name.split(".", 1)
        start[comp][var] = float(p.value)
    return start


def trial_cost(params, dist):
    """J_e of one trial, computed with fmpy FMU2Slave instances (runs on a worker)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    start = bound_start_values(dist)
    start["signals"]["scenario"] = 1.0  # A
    ctl = start["controller"]
    ctl.update({"controller": "lqrvi", "gain_source": "riccati", "Kt": start["plant"]["Kt"]})
    ctl.update(dict(zip(NAMES, params)))
    slaves, vrs = {}, {}
    for comp, name in [("signals", "ScenarioSignals"), ("controller", "LqRviController"), ("plant", "AeroPendulum")]:
        path = str(pathlib.Path(dist) / f"{name}.fmu")
        md = read_model_description(path)
        v = {m.name: (m.valueReference, m.type) for m in md.modelVariables}
        items = {m.name: {i.name: int(i.value) for i in m.declaredType.items}
                 for m in md.modelVariables if m.type == "Enumeration"}
        s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=name, instanceName=comp)
        s.instantiate()
        s.setupExperiment(startTime=0.0, stopTime=TRIAL_SECONDS)
        s.enterInitializationMode()
        for k, x in start[comp].items():
            ref, typ = v[k]
            if isinstance(x, str):  # an Enumeration item by name, as the FMU declares it
                x = items[k][x]
            if typ in ("Integer", "Enumeration"):
                s.setInteger([ref], [int(x)])
            else:
                s.setReal([ref], [x])
        slaves[comp], vrs[comp] = s, {k: r for k, (r, _) in v.items()}
    sig, c, pl = slaves["signals"], slaves["controller"], slaves["plant"]
    sv = [vrs["signals"][n] for n in ["theta_ref", "u_dist", "tau_d", "e_noise"]]
    pv = [vrs["plant"][n] for n in ["theta", "thetadot", "thetaddot"]]
    cv = [vrs["controller"][n] for n in ["theta_ref", "theta", "thetadot", "thetaddot", "e_noise"]]
    cu, pu, pd = [vrs["controller"]["u"]], [vrs["plant"]["u"]], [vrs["plant"]["u_dist"], vrs["plant"]["tau_d"]]
    n = round(TRIAL_SECONDS / STEP)
    cost = 0.0
    try:
        # The zero-delay loop in the call order FMI 2.0 allows (section 4.2.4): the signals
        # and the plant end initialisation first, their initial outputs go into the
        # controller before it ends its own (its tick at t0); then each step the plant
        # holds u(t), signals and plant step to t + h, and the controller, given their
        # outputs at t + h, steps over the same interval and gives u(t + h).
        sig.exitInitializationMode()
        pl.exitInitializationMode()
        r, ud, td, en = sig.getReal(sv)
        th, thd, thdd = pl.getReal(pv)
        c.setReal(cv, [r, th, thd, thdd, en])
        c.exitInitializationMode()
        u = c.getReal(cu)[0]
        for k in range(n):
            t = k * STEP
            e_deg = (r - th) * 180.0 / 3.141592653589793
            cost += (e_deg * e_deg + u * u) * STEP
            pl.setReal(pu + pd, [u, ud, td])
            sig.doStep(t, STEP)
            pl.doStep(t, STEP)
            r, ud, td, en = sig.getReal(sv)
            th, thd, thdd = pl.getReal(pv)
            c.setReal(cv, [r, th, thd, thdd, en])
            c.doStep(t, STEP)
            u = c.getReal(cu)[0]
    finally:
        for s in (sig, c, pl):
            s.terminate()
            s.freeInstance()
    return cost


def run_trials(client, points, dist):
    """Evaluates the unit-box points on the cluster; returns [(params, J_e)] in order."""
    params = [from_unit(x) for x in points]
    # The workers import this module to unpickle trial_cost: send it to them.
    client.upload_file(__file__)
    module = __import__(pathlib.Path(__file__).stem)
    futures = client.map(module.trial_cost, params, dist=str(dist), pure=False)
    return list(zip(params, client.gather(futures)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trials", type=int, default=32, help="Halton points to evaluate (the start point too)")
    ap.add_argument("--scheduler", help="dask scheduler address; default: a LocalCluster on this machine")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    ap.add_argument("--dist", default=str(ROOT / "dist"), help="folder of the packaged FMUs")
    ap.add_argument("--out", help="write the trials as JSON here")
    a = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    if a.scheduler:
        client = Client(a.scheduler)
    else:
        client = Client(LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True))
    with client:
        results = run_trials(client, [to_unit(START)] + [halton(k) for k in range(a.trials - 1)], a.dist)
    best = min(results, key=lambda r: r[1])
    print(f"{len(results)} trials; start J_e = {results[0][1]:.4e}; best J_e = {best[1]:.4e} at")
    for n, v in zip(NAMES, best[0]):
        print(f"  {n} = {v:.6g}")
    if a.out:
        pathlib.Path(a.out).write_text(json.dumps([{"params": p, "J_e": j} for p, j in results], indent=1))


if __name__ == "__main__":
    main()
