"""Shared fixtures: where the packaged FMUs and the golden files are."""

import functools
import json
import os
import pathlib

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
# The FMUs `fmu-build build` packed, as its catalogue lists them (dist/catalogue.json).
CATALOGUE = json.loads((DIST / "catalogue.json").read_text()) if (DIST / "catalogue.json").exists() else []
FMUS = [e["identifier"] for e in CATALOGUE]
# `fmu-build build --portable --out target/dist-portable` (tests/run.sh): glibc 2.17 binaries.
PORTABLE = ROOT / "target" / "dist-portable"
GOLDEN = pathlib.Path(os.environ.get("VTOL_GOLDEN_DIR", ROOT.parent / "shared" / "golden"))


@functools.lru_cache(maxsize=None)
def item(fmu, variable, name):
    """The number of an Enumeration item, by name, as the FMU's modelDescription declares it."""
    md = read_model_description(fmu_path(fmu))
    v = next(v for v in md.modelVariables if v.name == variable)
    return next(int(i.value) for i in v.declaredType.items if i.name == name)


def fmu_path(name, build="host"):
    """A packaged FMU (host or portable build); fails (never skips) when it has not been built."""
    p = (DIST if build == "host" else PORTABLE) / f"{name}.fmu"
    how = "" if build == "host" else " --portable --out target/dist-portable"
    assert p.exists(), f"{p} missing: run `cargo run --release -p fmu-build -- build{how}`"
    return str(p)


class Golden:
    """A golden CSV: `# key = value` parameters, a header line, rows of doubles."""

    def __init__(self, name):
        self.params = {}
        lines = (GOLDEN / name).read_text().splitlines()
        body = []
        for line in lines:
            if line.startswith("#"):
                if "=" in line:
                    k, v = line[1:].split("=", 1)
                    self.params[k.strip()] = v.strip()
            else:
                body.append(line)
        self.columns = body[0].split(",")
        self.data = np.array([[float(x) for x in r.split(",")] for r in body[1:] if r.strip()])

    def __getitem__(self, col):
        return self.data[:, self.columns.index(col)]

    def param(self, name):
        return float(self.params[name])


@pytest.fixture
def golden():
    return Golden


# Every logger thunk ever registered stays alive: see recording_callbacks.
_KEEP_ALIVE = []


def restore_default_logger():
    """Points fmpy's process-wide logger proxy back at fmpy's own default logger."""
    from ctypes import byref
    from fmpy.fmi2 import defaultCallbacks, fmi2CallbackLoggerTYPE, printLogMessage
    from fmpy.logging import addLoggerProxy
    defaultCallbacks.logger = fmi2CallbackLoggerTYPE(printLogMessage)
    _KEEP_ALIVE.append(defaultCallbacks.logger)
    addLoggerProxy(byref(defaultCallbacks))


def recording_callbacks(messages):
    """fmi2CallbackFunctions whose logger appends (status, category, message) to `messages`.

    fmpy's native logger proxy (addLoggerProxy) keeps the Python logger of the *last*
    callbacks it was given in one process-wide variable, and every FMU's messages go there.
    When that logger is freed (after simulate_fmu(logger=...) returns, or a slave is
    dropped), the next message from any FMU crashes the process. So every thunk is kept
    alive, and closing a slave points the proxy back at fmpy's default logger.
    """
    from ctypes import byref
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                           fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
    from fmpy.logging import addLoggerProxy
    from fmpy import calloc, free

    def log(env, name, status, category, message):
        messages.append((status, category.decode(), message.decode()))

    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(log)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    _KEEP_ALIVE.append(cb.logger)
    addLoggerProxy(byref(cb))
    _KEEP_ALIVE.append(cb)
    return cb


class Slave:
    """An FMU2Slave with value references looked up by name."""

    def __init__(self, name="AeroPendulum", instance="fmpy", logging_on=True, build="host"):
        path = fmu_path(name, build)
        self.md = read_model_description(path)
        self.vrs = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.declared = {v.name: v.declaredType for v in self.md.modelVariables}
        self.dir = extract(path)
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=instance)
        self.messages = []
        self.callbacks = recording_callbacks(self.messages)
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging_on)

    def set(self, params):
        """Start values by name; an Enumeration takes its item name (e.g. "lqi")."""
        for k, v in params.items():
            if isinstance(v, str):
                v = next(int(i.value) for i in self.declared[k].items if i.name == v)
            self._set_scalar(k, v)

    def _set_scalar(self, k, v):
        if self.types[k] in ("Integer", "Enumeration"):
            self.fmu.setInteger([self.vrs[k]], [int(v)])
        else:
            self.fmu.setReal([self.vrs[k]], [float(v)])

    def set_reals(self, names, values):
        self.fmu.setReal([self.vrs[n] for n in names], [float(v) for v in values])

    def step(self, t, h):
        self.fmu.doStep(t, h)

    def start(self, params, exit=True, start_time=0.0):
        self.fmu.setupExperiment(startTime=start_time)
        self.fmu.enterInitializationMode()
        self.set(params)
        if exit:
            self.fmu.exitInitializationMode()

    def get(self, names):
        return self.fmu.getReal([self.vrs[n] for n in names])

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        restore_default_logger()


FMI3 = DIST / "fmi3"
# Every FMI 3.0 log callback ever made stays alive (ctypes frees a thunk with its last reference).
_KEEP_FMI3_LOGGERS = []


def fmu3_path(name):
    """A packaged FMI 3.0 FMU; fails (never skips) when it has not been built."""
    p = FMI3 / f"{name}.fmu"
    assert p.exists(), f"{p} missing: run `cargo run --release -p fmu-build -- build`"
    return str(p)


class Slave3(Slave):
    """The same, for the FMI 3.0 FMU: an FMU3Slave (or FMU3Model) with a recorded log."""

    def __init__(self, name="AeroPendulum", interface="cs", instance="fmpy3"):
        from fmpy.fmi3 import FMU3Model, FMU3Slave
        path = fmu3_path(name)
        self.md = read_model_description(path)
        self.vrs = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.declared = {v.name: v.declaredType for v in self.md.modelVariables}
        self.dir = extract(path)
        self.messages = []

        def log(env, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        _KEEP_FMI3_LOGGERS.append(log)
        cls, ident = (FMU3Slave, self.md.coSimulation) if interface == "cs" else (FMU3Model, self.md.modelExchange)
        self.fmu = cls(guid=self.md.guid, unzipDirectory=self.dir, modelIdentifier=ident.modelIdentifier,
                       instanceName=instance)
        self.fmu.instantiate(loggingOn=True, logMessage=log)

    def _set_scalar(self, k, v):
        # FMI 3.0: an Enumeration is an Int64, an Integer an Int32, a Real a Float64.
        if self.types[k] == "Enumeration":
            self.fmu.setInt64([self.vrs[k]], [int(v)])
        elif self.types[k] == "Int32":
            self.fmu.setInt32([self.vrs[k]], [int(v)])
        else:
            self.fmu.setFloat64([self.vrs[k]], [float(v)])

    def set_reals(self, names, values):
        self.fmu.setFloat64([self.vrs[n] for n in names], [float(v) for v in values])

    def step(self, t, h):
        """fmi3DoStep, which must report no event, no termination, no early return, and t + h."""
        event, terminate, early, last = self.fmu.doStep(t, h)
        assert (event, terminate, early) == (False, False, False) and abs(last - (t + h)) <= 1e-12

    def start(self, params, exit=True, start_time=0.0):
        self.fmu.enterInitializationMode(startTime=start_time)
        self.set(params)
        if exit:
            self.fmu.exitInitializationMode()

    def get(self, names):
        return self.fmu.getFloat64([self.vrs[n] for n in names])

    def log(self):
        return "\n".join(m[2] for m in self.messages)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


SLAVES = {"2": Slave, "3": Slave3}




SIG_OUT = ["theta_ref", "u_dist", "tau_d", "e_noise"]
PLANT_OUT = ["theta", "thetadot", "thetaddot"]
CTRL_IN = ["theta_ref", "theta", "thetadot", "thetaddot", "e_noise"]


def strict_gauss_seidel(sig, ctl, plant, n, h):
    """The zero-delay loop in the call order FMI 2.0 section 4.2.4 allows (SPEC.md section 6):
    the three slaves come in initialisation mode (`start(..., exit=False)`); signals and plant
    end it, their initial outputs go into the controller, which then ends it (its tick at t0);
    then per step: plant gets u(t) and the disturbances at t, signals and plant step over
    (t, t + h], their outputs at t + h go into the controller, which steps over the same
    interval, and u(t + h) is read. Yields (t, r, u_dist, tau_d, e_noise, theta, thetadot,
    thetaddot, u) at t_k = k h, k = 0..n; no output is read after a set without a step."""
    sv = [sig.vrs[x] for x in SIG_OUT]
    pv = [plant.vrs[x] for x in PLANT_OUT]
    cv = [ctl.vrs[x] for x in CTRL_IN]
    cu, pu, pd = [ctl.vrs["u"]], [plant.vrs["u"]], [plant.vrs["u_dist"], plant.vrs["tau_d"]]
    sig.fmu.exitInitializationMode()
    plant.fmu.exitInitializationMode()
    r, ud, td, en = sig.fmu.getReal(sv)
    th, thd, thdd = plant.fmu.getReal(pv)
    ctl.fmu.setReal(cv, [r, th, thd, thdd, en])
    ctl.fmu.exitInitializationMode()
    u = ctl.fmu.getReal(cu)[0]
    yield 0.0, r, ud, td, en, th, thd, thdd, u
    for k in range(n):
        t = k * h
        plant.fmu.setReal(pu + pd, [u, ud, td])
        sig.fmu.doStep(t, h)
        plant.fmu.doStep(t, h)
        r, ud, td, en = sig.fmu.getReal(sv)
        th, thd, thdd = plant.fmu.getReal(pv)
        ctl.fmu.setReal(cv, [r, th, thd, thdd, en])
        ctl.fmu.doStep(t, h)
        u = ctl.fmu.getReal(cu)[0]
        yield (k + 1) * h, r, ud, td, en, th, thd, thdd, u


@pytest.fixture(autouse=True)
def _default_logger_after_each_test():
    """A test that passed its own logger to simulate_fmu leaves fmpy's proxy pointing at it."""
    yield
    restore_default_logger()
