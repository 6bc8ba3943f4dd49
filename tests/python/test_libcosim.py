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

from conftest import fmu_path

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
