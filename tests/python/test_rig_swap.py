"""Swapping the model for the rig: RigAdapter has the plant's loop interface, the rig SSP
differs from the model SSP only in the plant component, and `fmu-build run --plant rig`
against the emulator on a pseudo-terminal stays near the model run."""

import re
import subprocess
import time
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description

from conftest import DIST, ROOT, fmu_path, item
from test_hardware_day import rig_completed

LOOP_PORTS = ["u", "u_dist", "tau_d", "theta", "thetadot", "thetaddot"]


def interface(name):
    md = read_model_description(fmu_path(name))
    return {v.name: (v.causality, v.unit, v.displayUnit) for v in md.modelVariables
            if v.causality in ("input", "output")}


def test_rig_adapter_has_the_plant_interface():
    model, rig = interface("AeroPendulum"), interface("RigAdapter")
    for port in LOOP_PORTS:
        assert rig[port] == model[port], port
    # Every input of either is an input of the other: a master swaps them without rewiring.
    assert {k for k, v in rig.items() if v[0] == "input"} == {k for k, v in model.items() if v[0] == "input"}
    md = read_model_description(fmu_path("RigAdapter"))
    assert md.coSimulation.canGetAndSetFMUstate is False


def test_rig_ssp_differs_only_in_the_plant_component():
    def ssd(name):
        with zipfile.ZipFile(DIST / name) as z:
            return z.read("SystemStructure.ssd").decode(), sorted(z.namelist())
    model, model_files = ssd("AeroPendulumLoop.ssp")
    rig, rig_files = ssd("AeroPendulumRigLoop.ssp")
    # The same system but for the plant's FMU and its bindings: the rig loop binds only what
    # RigAdapter declares (none of the model's Kt, m_p, l_p; the port is the user's).
    # The bindings stand twice (issue 26.2): the system's, named "plant.Kt", and each
    # component's own, named "Kt" inside the plant component.
    model_without_plant_bindings = re.sub(r' *<ssv:Parameter name="plant\.[^"]*">\s*<ssv:Real value="[^"]*"/>\s*'
                                          r'</ssv:Parameter>\n', "", model)
    plant_component = r'(<ssd:Component name="plant"(?:(?!</ssd:Component>).)*?)\n *<ssd:ParameterBindings>.*?' \
                      r'</ssd:ParameterBindings>'
    assert re.search(plant_component, model, flags=re.S) and not re.search(plant_component, rig, flags=re.S)
    model_without_plant_bindings = re.sub(plant_component, r"\1", model_without_plant_bindings, flags=re.S)
    assert model_without_plant_bindings != model
    # And the controller: the model loop binds LQ-RVI (the article's experiment), the rig loop
    # LQI (the baseline that works under a Jacobi master on the rig; LQ-RVI one binding away),
    # in the system's bindings and in the controller component's.
    for law in [r'(<ssv:Parameter name="controller\.controller">\s*<ssv:Integer value=")(\d+)(")',
                r'(<ssv:Parameter name="controller">\s*<ssv:Integer value=")(\d+)(")']:
        assert re.search(law, model).group(2) == str(item("LqRviController", "controller", "lqrvi"))
        assert re.search(law, rig).group(2) == str(item("LqRviController", "controller", "lqi"))
        rig = re.sub(law, lambda m: m.group(1) + re.search(law, model).group(2) + m.group(3), rig)
    # The parameter sets are named for what they bind (issue 37: the rig's was named LQ-RVI).
    assert rig.count('name="calibrated_lqi_A"') == 3 and 'calibrated_lqrvi' not in rig
    assert model.count('name="calibrated_lqrvi_A"') == 4
    rig = rig.replace('name="calibrated_lqi_A"', 'name="calibrated_lqrvi_A"')
    assert (rig.replace("AeroPendulumRigLoop", "AeroPendulumLoop").replace("RigAdapter.fmu", "AeroPendulum.fmu")
            == model_without_plant_bindings)
    assert sorted(f.replace("RigAdapter", "AeroPendulum") for f in rig_files) == model_files
    rig_vars = {v.name for v in read_model_description(str(DIST / "RigAdapter.fmu")).modelVariables}
    bound = re.findall(r'<ssv:Parameter name="plant\.([^"]*)"', rig)
    assert all(b in rig_vars for b in bound), bound


def swap_run(tmp_path, server, master="gauss-seidel"):
    """Starts `server` (a command that prints the device path first), runs scenario A through
    RigAdapter on it and through the model, and returns both trajectories and the wall time."""
    emu = subprocess.Popen(server, stdout=subprocess.PIPE, text=True)
    try:
        port = emu.stdout.readline().strip()
        assert port.startswith("/dev/")
        common = ["--scenario", "A", "--controller", "lqi", "--duration", "20", "--dist", str(DIST),
                  "--master", master]
        t0 = time.monotonic()
        rig = subprocess.run([str(ROOT / "target/release/fmu-build"), "run", "--plant", "rig", "--port", port,
                              # Generous timing: this VM's ptys pause for up to ~0.1 s.
                              "--plant-set", "arm_delay=0.05", "--plant-set", "max_lateness=0.5",
                              "--plant-set", "comm_timeout=0.5", "--plant-set", "rig_watchdog_ms=400",
                              "--land-rate", "0", "--out", str(tmp_path / "rig"), *common], capture_output=True, text=True)
        wall = time.monotonic() - t0
        assert rig_completed(rig), rig.stdout + rig.stderr
        model = subprocess.run([str(ROOT / "target/release/fmu-build"), "run", "--out", str(tmp_path / "model"),
                                *common], capture_output=True, text=True)
        assert model.returncode == 0, model.stderr
    finally:
        emu.terminate()
        emu.wait()
    assert wall >= 20.0, f"the rig run is paced to real time ({wall:.2f} s for 20 s)"
    a = np.genfromtxt(tmp_path / "rig/A/lqi.csv", delimiter=",", names=True)
    b = np.genfromtxt(tmp_path / "model/A/lqi.csv", delimiter=",", names=True)
    return a, b, rig.stdout


def assert_tracks_the_model(a, b):
    # Bound: encoder resolution plus latency. The quantum is 2 pi / 2400 = 0.0026 rad. The
    # latency: the rig's rates are filtered count differences (20 ms low-pass, set by the
    # runner), the link adds two samples (4 ms), and this VM deschedules a process for up to
    # about 0.15 s now and then (BENCHMARKS.md: a bare sleep loop misses 2 ms deadlines by up
    # to ~0.1 s), while the emulated arm keeps moving. Over that time the arm moves at most
    # max|thetadot| of the model run times the latency. Measured: 0.013 rad on a quiet
    # machine, 0.034 rad with a compile running beside it.
    latency = 0.15 + 0.02 + 0.004
    bound = 2 * np.pi / 2400 + latency * np.abs(b["thetadot"]).max()
    assert np.abs(a["theta"] - b["theta"]).max() <= bound
    # At 20 s the arm has settled (LQI settles A in 14.4 s): both loops sit at the integral's
    # equilibrium, so what is left is encoder resolution, within 4 counts. (At 5 s, still
    # moving, one stall near the end put 0.016 rad between them.) Measured: 0.0008-0.0018 rad.
    assert abs(a["theta"][-1] - b["theta"][-1]) <= 0.01


@pytest.mark.parametrize("master", ["gauss-seidel", "jacobi"])
def test_run_against_the_emulator_tracks_the_model_run(tmp_path, master):
    """Either master: under Jacobi, RigAdapter also takes part in the initial values' resolution
    in initialisation mode (its outputs read, u set, before it arms; u reaches the motors only
    in the first step)."""
    a, b, out = swap_run(tmp_path, [str(ROOT / "target/release/rig-emulator"), "--duration", "40"], master)
    assert_tracks_the_model(a, b)
    # The runner's table names the plant it ran: the rig, not a simulation.
    assert "LQI rig" in out and "LQI sim" not in out, out


def test_run_against_the_firmware_in_simavr_tracks_the_model_run(tmp_path):
    """The same swap, against the unmodified firmware ELF in simavr (rig-sim): the whole chain
    controller FMU -> RigAdapter FMU -> pty -> UART -> firmware -> Timer1 pulses -> ESCs ->
    plant -> encoder lines -> firmware -> telemetry."""
    elf = ROOT / "target/firmware/rig_firmware.elf"
    assert elf.exists(), "tests/run.sh builds the firmware ELF into target/firmware"
    trace = tmp_path / "trace.txt"
    a, b, _ = swap_run(tmp_path, [str(ROOT / "target/release/rig-sim"), "--elf", str(elf), "--duration", "40",
                                  "--trace", str(trace)])
    assert_tracks_the_model(a, b)
    # The adapter's lifecycle, as the firmware received it: HELLO (1.0 form), the 1.1 HELLO
    # with the captured zero and the limit, ARM, commands, then STOP x3 and the pulses off.
    time.sleep(0.2)
    lines = trace.read_text().splitlines()
    host = [l.split(" ", 2) for l in lines if " host " in l]
    hellos = [h[2] for h in host if h[2].startswith("hello ")]
    assert len(hellos) >= 2 and "zero=none" in hellos[0], hellos
    assert re.search(r"angle_limit=5\d\d zero=-?\d+$", hellos[-1]), hellos[-1]
    acks = [l for l in lines if " rig ack " in l]
    assert "proto=1.1" in acks[-1] and "cpr=2400" in acks[-1] and "angle_limit=5" in acks[-1], acks[-1]
    cmds = [h[2] for h in host if h[2].startswith("cmd ")]
    assert any("flags=1 a=1000 b=1000" in c for c in cmds), "armed with the off pulse"
    assert any("flags=1" in c and "a=1000 b=1000" not in c for c in cmds), "driven"
    assert all("flags=0 a=1000 b=1000" in c for c in cmds[-3:]), cmds[-3:]
    pulses = [l for l in lines if " pulse " in l]
    assert pulses[-1].endswith("pulse a=1000 b=1000"), pulses[-1]
    last_tlm = [l for l in lines if " rig tlm " in l][-1]
    status = int(re.search(r"status=(\d+)", last_tlm).group(1))
    assert status & 1 == 0, f"still armed after terminate: {last_tlm}"


def test_rig_ssp_in_fmpy_takes_the_port_from_rig_adapter_port(tmp_path, monkeypatch):
    """fmpy's simulate_ssp cannot set a String (nor does the SSP bind the port): RigAdapter,
    with port left at its default, takes it from RIG_ADAPTER_PORT. Against the firmware in
    simavr, for 4 s of the rig loop SSP, paced in real time by the adapter."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, read_ssd
    ssp = DIST / "AeroPendulumRigLoop.ssp"
    elf = ROOT / "target/firmware/rig_firmware.elf"
    sim = subprocess.Popen([str(ROOT / "target/release/rig-sim"), "--elf", str(elf), "--duration", "30"],
                           stdout=subprocess.PIPE, text=True)
    try:
        port = sim.stdout.readline().strip()
        assert port.startswith("/dev/")
        monkeypatch.setenv("RIG_ADAPTER_PORT", port)
        ps = read_ssd(str(ssp)).system.parameterBindings[0].parameterValues[0]
        # LQI (the SSP's default controller is LQ-RVI, which simulate_ssp's Jacobi delay slows).
        for p in ps.parameters:
            if p.name == "controller.controller":
                p.value = str(item("LqRviController", "controller", "lqi"))
        # The test machine's timing allowances (as in the runner tests above).
        for name, value in [("arm_delay", 0.05), ("comm_timeout", 0.5), ("max_lateness", 0.5),
                            ("rig_watchdog_ms", 400)]:
            ps.parameters.append(Parameter(name=f"plant.{name}", type="Real", value=str(value)))
        t0 = time.monotonic()
        res = simulate_ssp(str(ssp), stop_time=4.0, step_size=0.002, parameter_set=ps)
        wall = time.monotonic() - t0
    finally:
        sim.terminate()
        sim.wait()
    assert wall >= 4.0, f"paced to real time ({wall:.2f} s for 4 s)"
    theta = res["plant.theta"]
    assert len(theta) >= 1999
    # Scenario A's +60 deg step: the arm has risen well off its rest position.
    assert theta[-1] > 0.3, theta[-1]
