"""ScenarioSignals as Model Exchange (issue 15.2): its steps, pulses, payload and noise
updates are time events (nextEventTime), and fmpy's ME simulation gives exactly the
Co-Simulation outputs between them and lands on every change instant."""

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import fmu_path, item

OUTPUTS = ["theta_ref", "u_dist", "tau_d", "e_noise"]
CHANGES = {"D": [20.0, 20.1, 40.0, 40.1], "F": [30.0], "E": [30.0], "C": [1.0, 2.0, 30.0, 59.0]}


@pytest.mark.parametrize("scenario", ["A", "C", "D", "E", "F"])
def test_model_exchange_outputs_equal_co_simulation_and_hit_every_change(scenario):
    start = {"scenario": item("ScenarioSignals", "scenario", scenario)}
    me = simulate_fmu(fmu_path("ScenarioSignals"), fmi_type="ModelExchange", start_values=start, stop_time=60.0,
                      output_interval=0.05, output=OUTPUTS)
    cs = simulate_fmu(fmu_path("ScenarioSignals"), start_values=start, stop_time=60.0, step_size=0.05,
                      output_interval=0.05, output=OUTPUTS)
    t = me["time"]
    # fmpy records a time event twice (before and after): each change instant is in the result.
    for c in CHANGES.get(scenario, []):
        assert np.any(np.isclose(t, c, atol=1e-9)), (scenario, c)
    # On the output grid, away from the change instants, the values are Co-Simulation's.
    changes = np.array(CHANGES.get(scenario, []) + [0.0])
    for k, tk in enumerate(cs["time"]):
        if np.min(np.abs(changes - tk)) < 1e-6:
            continue
        j = np.nonzero(np.isclose(t, tk, atol=1e-9))[0][-1]
        for o in OUTPUTS:
            assert me[o][j] == cs[o][k], (scenario, tk, o)
    assert np.abs(me["theta_ref"]).max() > 1.0


def test_the_prefilter_is_refused_under_model_exchange_with_the_reason():
    msgs = []
    with pytest.raises(Exception):
        simulate_fmu(fmu_path("ScenarioSignals"), fmi_type="ModelExchange", start_values={"prefilter_tau": 0.3},
                     stop_time=1.0, debug_logging=True, logger=lambda *a: msgs.append(a))
    text = " ".join(str(m[4]) for m in msgs)
    assert "needs continuous states" in text, text
