"""Issue 22, a hardware day the lab can trust, through the CLI as a user runs it, against the
emulator (`rig-emulator --trace`) and the unmodified firmware in simavr (`rig-sim --trace`):
stop on demand, nothing recorded lost, every experiment in one sitting, the live view, warnings
that inform, rig records. Timing bounds are generous where the VM's scheduling enters (RIG.md:
pauses of up to ~0.15 s) and exact where only simulated time does."""

import json
import os
import re
import resource
import shutil
import signal
import subprocess
import time

import numpy as np
import pytest

from conftest import DIST, ROOT, item

RUNNER = ROOT / "target" / "release" / "fmu-build"
EMULATOR = ROOT / "target" / "release" / "rig-emulator"
RIG_SIM = ROOT / "target" / "release" / "rig-sim"
ELF = ROOT / "target" / "firmware" / "rig_firmware.elf"
CYCLES_PER_S = 16e6
# The test machine's timing allowances for the rig adapter (as in test_rig_swap.py).
# The runs stop at the experiment's end (--land-rate 0): the landing that a rig run does by
# default is tested in test_landing.py.
RIG_SETTINGS = ["--plant-set", "arm_delay=0.05", "--plant-set", "max_lateness=0.5",
                "--plant-set", "comm_timeout=0.5", "--plant-set", "rig_watchdog_ms=400", "--land-rate", "0"]


DEGRADED_EXIT = 5


def rig_completed(r):
    """A rig run that completed: exit 0, or 5 where the runner judged the link degraded (late or
    stale steps on a machine busier than a lab's; test_single_bad_and_lost_frames_... asserts
    the verdict itself), every run done."""
    return r.returncode == 0 or (r.returncode == DEGRADED_EXIT and "the rig link was degraded" in r.stderr)


class Rig:
    """A rig server (emulator or firmware in simavr) on a pseudo-terminal, with its trace."""

    def __init__(self, kind, tmp_path, *args, duration=120):
        self.trace = tmp_path / f"{kind}.trace"
        cmd = ([str(EMULATOR)] if kind == "emulator" else [str(RIG_SIM), "--elf", str(ELF)])
        self.proc = subprocess.Popen(cmd + ["--duration", str(duration), "--trace", str(self.trace), *args],
                                     stdout=subprocess.PIPE, text=True)
        self.port = self.proc.stdout.readline().strip()
        assert self.port.startswith("/dev/"), self.port

    def lines(self):
        # Both servers flush their trace every 50 ms, and on a busy machine a server may not
        # run for a while: wait until the trace has stopped growing (at least 0.2 s, at most 3 s).
        time.sleep(0.2)
        deadline, size = time.monotonic() + 3.0, -1
        while time.monotonic() < deadline and self.trace.stat().st_size != size:
            size = self.trace.stat().st_size
            time.sleep(0.15)
        return self.trace.read_text().splitlines()

    def close(self):
        self.proc.terminate()
        self.proc.wait()


@pytest.fixture(params=["emulator", "rig-sim"])
def rig(request, tmp_path):
    r = Rig(request.param, tmp_path)
    yield r
    r.close()


def run_cmd(port, out, *args, settings=RIG_SETTINGS):
    return [str(RUNNER), "run", "--plant", "rig", "--port", port, "--dist", str(DIST), "--out", str(out),
            "--view", "lines", *settings, *args]


def host_cmds(lines):
    """(cycle, flags, a, b) of every command the rig received."""
    out = []
    for line in lines:
        m = re.match(r"(\d+) host cmd seq=\d+ flags=(\d+) a=(\d+) b=(\d+)", line)
        if m:
            out.append(tuple(int(g) for g in m.groups()))
    return out


def csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def test_sigint_stops_within_20_ms_keeps_every_row_and_says_when(tmp_path):
    """SIGINT mid-run against the firmware in simavr: rig-sim marks the instant in its trace
    (SIGUSR1, sent with the SIGINT); the first STOP frame reaches the firmware within 20 ms
    of the mark, the pulses are off within one tick (2 ms) and one PWM period (2.5 ms) of
    the STOP, the CSV holds every row up to the stop, and the exit says when and why."""
    sim = Rig("rig-sim", tmp_path)
    try:
        out = tmp_path / "out"
        p = subprocess.Popen(run_cmd(sim.port, out, "--scenario", "A", "--controller", "lqi", "--duration", "20"),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 30
        # The rows grow in the run's staging folder until it ends (issue 34.4).
        csv_path = out / f"unfinished-run-{p.pid}" / "A" / "lqi.csv"
        # Wait until the run has stepped for about 3 s (rows reach the disk every 50 ms).
        while time.monotonic() < deadline:
            if csv_path.exists() and len(csv_path.read_text().splitlines()) > 1500:
                break
            time.sleep(0.05)
        os.kill(sim.proc.pid, signal.SIGUSR1)
        os.kill(p.pid, signal.SIGINT)
        stdout, stderr = p.communicate(timeout=30)
        lines = sim.lines()
    finally:
        sim.close()
    assert p.returncode != 0
    m = re.search(r"stopped at t = ([\d.]+) s \(step (\d+) of 10000\) by SIGINT", stderr)
    assert m, stderr
    t_stop, steps = float(m.group(1)), int(m.group(2))
    mark = next(int(l.split()[0]) for l in lines if l.endswith(" mark"))
    cmds = host_cmds(lines)
    first_stop = next(c for c, flags, a, b in cmds if c > mark and flags == 0)
    assert (first_stop - mark) / CYCLES_PER_S <= 0.020, (first_stop - mark) / CYCLES_PER_S
    # No armed command after the first STOP.
    assert all(flags == 0 for c, flags, a, b in cmds if c >= first_stop)
    pulses = [(int(l.split()[0]), l) for l in lines if " pulse " in l]
    off = next(c for c, l in pulses if c >= first_stop and l.endswith("pulse a=1000 b=1000"))
    assert (off - first_stop) / CYCLES_PER_S <= 0.002 + 0.0025, (off - first_stop) / CYCLES_PER_S
    # Every row up to the stop, the last one at the stop time; the partial run is marked.
    d = csv(out / "A" / "lqi.csv")
    assert len(d) == steps + 1 and d["t"][-1] == pytest.approx(t_stop, abs=1e-9)
    assert np.all(np.diff(d["t"]) > 0)
    metrics = json.loads((out / "metrics.json").read_text())["A"]["lqi"]
    assert metrics["partial"] is True and metrics["t_end"] == pytest.approx(t_stop)
    assert "PARTIAL" in (out / "report.md").read_text() and "PARTIAL" in stdout


def test_two_signals_during_the_arming_end_it_at_once(tmp_path):
    """Two SIGINTs during the 3 s ESC arming time: the first cancels the arming within a
    heartbeat (RigAdapter's rigAdapterCancelArming: STOP, not armed), so the process ends at
    once, well before the arming would have; if the second finds the instances still live it
    is the emergency (exit 3, ESTOP frames on the line), and the record says which."""
    emu = Rig("emulator", tmp_path)
    try:
        settings = [("arm_delay=3" if a == "arm_delay=0.05" else a) for a in RIG_SETTINGS]
        p = subprocess.Popen(run_cmd(emu.port, tmp_path / "out", "--scenario", "A", "--controller", "lqi",
                                     settings=settings), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(1.5)
        t0 = time.monotonic()
        p.send_signal(signal.SIGINT)
        time.sleep(0.3)
        p.send_signal(signal.SIGINT)
        _, stderr = p.communicate(timeout=10)
        exited_in = time.monotonic() - t0
        lines = emu.lines()
    finally:
        emu.close()
    estops = [c for c in host_cmds(lines) if c[1] == 2]
    assert exited_in < 1.5, exited_in
    if p.returncode == 3:
        assert "emergency stop" in stderr and len(estops) >= 3, (stderr, estops)
    else:
        assert p.returncode == 4 and "cancelled by the master during" in stderr and not estops, (stderr, estops)


# The fault table of RIG.md through the CLI: each mid-run fault keeps the rows measured so
# far, marks the run partial and names the simulated time and the step. (emulator option,
# extra runner option, what the error says)
FAULTS = [
    ("stall", ["--stall", "3,2"], [], "telemetry timeout"),
    ("reset", ["--reset-at", "3"], [], "the rig reset"),
    # At the default comm_timeout the telemetry times out long before the rig's boot ends:
    # the adapter waits for it to come back and still names the reset (issue 35.3).
    ("reset, default comm_timeout", ["--reset-at", "3"], ["--plant-set", "comm_timeout=0.1"], "the rig reset"),
    ("unplug", ["--unplug-at", "3"], [], "link broke"),
    ("ignored commands", ["--ignore-commands-from", "3"], [], "watchdog"),
    ("bad frames in a row", ["--corrupt-all-from", "3"], [], "consecutive bad frames"),
    ("angle limit", [], ["--plant-set", "theta_limit=0.4"], "theta_limit"),
    ("master too slow", [], ["--plant-set", "realtime_factor=1000", "--plant-set", "max_lateness=0.001"],
     "too slow"),
]


@pytest.mark.parametrize("name,emu_args,run_args,says", FAULTS, ids=[f[0] for f in FAULTS])
def test_a_fault_mid_run_keeps_every_row_and_names_the_time(tmp_path, name, emu_args, run_args, says):
    emu = Rig("emulator", tmp_path, *emu_args)
    try:
        out = tmp_path / "out"
        r = subprocess.run(run_cmd(emu.port, out, "--scenario", "A", "--controller", "both", "--duration", "8",
                                   *run_args), capture_output=True, text=True, timeout=60)
    finally:
        emu.close()
    assert r.returncode != 0
    assert says in r.stderr, r.stderr
    # After fmi2Error the runner calls only what FMI 2.0 allows (no fmi2Terminate).
    assert "Illegal call sequence" not in r.stderr, r.stderr
    m = re.search(r"A lqi: step (\d+) of 4000 \(t = ([\d.]+) -> ([\d.]+) s\) failed", r.stderr)
    assert m, r.stderr
    step, t = int(m.group(1)), float(m.group(2))
    d = csv(out / "A" / "lqi.csv")
    # Every row up to the failed step's start, no NaN anywhere (the rig has no NaN column).
    assert len(d) == step and d["t"][-1] == pytest.approx(t, abs=1e-9)
    assert not np.isnan(np.array([d[c] for c in d.dtype.names])).any()
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["A"]["lqi"]["partial"] is True and "lqrvi" not in metrics["A"], "the suite stops at a fault"
    assert (out / "A" / "plot.png").exists() and "PARTIAL" in (out / "report.md").read_text()


def test_no_rig_there_fails_at_initialisation_and_says_so(tmp_path):
    """A rig that is not there: nothing was recorded, so the folder keeps the previous run's
    outputs untouched (issue 34.4) and the error says so."""
    out = tmp_path / "out"
    good = subprocess.run([str(RUNNER), "run", "--dist", str(DIST), "--out", str(out), "--scenario", "A",
                           "--controller", "lqi", "--duration", "2"], capture_output=True, text=True, timeout=60)
    assert good.returncode == 0, good.stderr
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    r = subprocess.run(run_cmd("/dev/nonexistent-rig", out, "--scenario", "A", "--controller", "lqi"),
                       capture_output=True, text=True, timeout=60)
    assert r.returncode != 0
    assert "initialisation failed, nothing was recorded" in r.stderr and "/dev/nonexistent-rig" in r.stderr
    assert f"{out} is as it was" in r.stderr
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before


@pytest.mark.parametrize("kind", ["emulator", "rig-sim"])
def test_two_controllers_and_two_scenarios_in_one_sitting(tmp_path, kind):
    """`--controller both --scenario A,D` on the rig, unattended: between runs the CLI waits
    for the arm to come to rest (showing the angle and rate) before the next zero capture.
    Without --port: the FMU's own choice (RIG_ADAPTER_PORT), named in the log."""
    server = Rig(kind, tmp_path, duration=300)
    try:
        out = tmp_path / "out"
        cmd = [a for a in run_cmd(server.port, out, "--scenario", "A,D", "--controller", "both", "--duration", "3",
                                  "--allow-short") if a not in ("--port", server.port)]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=280,
                           env={**os.environ, "RIG_ADAPTER_PORT": server.port})
    finally:
        server.close()
    assert rig_completed(r), r.stderr[-3000:]
    assert f"using port {server.port} from the environment variable RIG_ADAPTER_PORT" in r.stderr
    assert r.stderr.count("waiting for the arm to come to rest") >= 3, r.stderr[-2000:]
    metrics = json.loads((out / "metrics.json").read_text())
    for sc in ["A", "D"]:
        for c in ["lqi", "lqrvi"]:
            d = csv(out / sc / f"{c}.csv")
            assert len(d) == 1501 and "partial" not in metrics[sc][c]
            # The rig's diagnostics, and the model run beside it, in the CSV.
            for col in ["rtt", "sample_age", "late_steps", "u_applied", "lost_telemetry", "rig_rx_errors",
                        "stale_steps", "theta_model"]:
                assert col in d.dtype.names, col
            assert "I" not in d.dtype.names
            assert metrics[sc][c]["theta_vs_model_max"] < 0.1
    report = (out / "report.md").read_text()
    assert "max |theta_rig - theta_model|" in report


def test_a_master_that_stops_at_fmi2warning_runs_the_rig_loop_60_s(tmp_path):
    """Routine telemetry jitter is not fmi2Warning: a strict fmpy loop (fails on any status
    but fmi2OK) closes controller and RigAdapter around the firmware in simavr for 60 s."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    sim = Rig("rig-sim", tmp_path, duration=90)
    slaves = []
    try:
        def slave(name):
            path = str(DIST / f"{name}.fmu")
            md = read_model_description(path)
            s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=name, instanceName=name)
            s.instantiate(loggingOn=False)
            slaves.append(s)
            return s, {v.name: v.valueReference for v in md.modelVariables}
        ctl, cv = slave("LqRviController")
        rig, rv = slave("RigAdapter")
        k = [g / 7.14 for g in (9.57, 3.26, 1.08, -11.24)]  # the calibrated preset's gains
        for s in (ctl, rig):
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
        ctl.setInteger([cv["controller"], cv["gain_source"]],
                       [item("LqRviController", "controller", "lqi"), item("LqRviController", "gain_source", "explicit")])
        ctl.setReal([cv["k_th"], cv["k_thd"], cv["k_thdd"], cv["k_eps"]], k)
        ctl.setReal([cv["theta_ref"]], [np.radians(60)])
        rig.setString([rv["port"]], [sim.port])
        rig.setReal([rv["arm_delay"], rv["comm_timeout"], rv["max_lateness"], rv["velocity_filter_tau"]],
                    [0.05, 0.5, 0.5, 0.02])
        rig.setInteger([rv["rig_watchdog_ms"]], [400])
        assert rig.fmi2ExitInitializationMode(rig.component) == 0
        y = rig.getReal([rv["theta"], rv["thetadot"], rv["thetaddot"]])
        ctl.setReal([cv["theta"], cv["thetadot"], cv["thetaddot"]], y)
        assert ctl.fmi2ExitInitializationMode(ctl.component) == 0
        h, n = 0.002, 30000
        statuses = []
        for i in range(n):
            t = i * h
            rig.setReal([rv["u"]], ctl.getReal([cv["u"]]))
            statuses.append(rig.fmi2DoStep(rig.component, t, h, 1))
            assert statuses[-1] == 0, f"RigAdapter returned status {statuses[-1]} at t = {t}"
            ctl.setReal([cv["theta"], cv["thetadot"], cv["thetaddot"]],
                        rig.getReal([rv["theta"], rv["thetadot"], rv["thetaddot"]]))
            assert ctl.fmi2DoStep(ctl.component, t, h, 1) == 0
        theta = rig.getReal([rv["theta"]])[0]
        stale = rig.getInteger([rv["stale_steps"]])[0]
        assert rig.fmi2Terminate(rig.component) == 0
    finally:
        for s in slaves:
            try:
                s.freeInstance()
            except Exception:
                pass
        sim.close()
    assert len(statuses) == n and set(statuses) == {0}
    assert theta > 0.8, theta  # LQI has lifted the arm towards 60 deg (1.05 rad)
    assert stale >= 0


def test_memory_stays_flat_over_a_long_run(tmp_path):
    """Rows stream to disk: a run twenty times longer does not grow the runner's memory."""
    import sys

    def peak_kib(duration, out):
        # A fresh parent per run, so ru_maxrss of its children is this run's peak alone.
        probe = ("import resource, subprocess, sys; r = subprocess.run(sys.argv[1:], capture_output=True); "
                 "print(r.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
        r = subprocess.run([sys.executable, "-c", probe, str(RUNNER), "run", "--scenario", "A", "--controller", "lqi",
                            "--duration", str(duration), "--dist", str(DIST), "--out", str(out)],
                           capture_output=True, text=True, check=True)
        rc, kib = map(int, r.stdout.split())
        assert rc == 0
        return kib
    short = peak_kib(60, tmp_path / "short")
    long_ = peak_kib(1200, tmp_path / "long")
    assert len((tmp_path / "long" / "A" / "lqi.csv").read_text().splitlines()) == 600_002
    # Keeping the long run's rows in memory would take 600,001 x 18 x 8 B = 86 MB; measured:
    # the same peak within a few hundred KiB.
    assert long_ - short < 8 * 1024, (short, long_)
    shutil.rmtree(tmp_path / "long")


def test_rig_emulator_traces_what_it_received(tmp_path):
    emu = Rig("emulator", tmp_path)
    try:
        r = subprocess.run(run_cmd(emu.port, tmp_path / "out", "--scenario", "A", "--controller", "lqi",
                                   "--duration", "1"), capture_output=True, text=True, timeout=60)
        lines = emu.lines()
    finally:
        emu.close()
    assert rig_completed(r), r.stderr
    assert any(" host hello " in l for l in lines)
    cmds = host_cmds(lines)
    assert any(f == 1 and a != 1000 for _, f, a, _ in cmds), "driven"
    assert all(f == 0 and a == 1000 and b == 1000 for _, f, a, b in cmds[-3:]), cmds[-3:]
    assert lines[-1].endswith("pulse a=1000 b=1000") or any(l.endswith("pulse a=1000 b=1000") for l in lines[-20:])


def test_the_rig_ssp_binds_lqi_and_tracks_the_model_jacobi_run_in_simulate_ssp(tmp_path, monkeypatch):
    """fmpy's simulate_ssp (Jacobi) runs AeroPendulumRigLoop.ssp as packed (LQI, the
    baseline) against rig-sim for 20 s: the arm reaches the angle at 20 s of the model run at
    simulate_ssp's start-up (`--master jacobi-zero-start`) within the swap test's bound
    (0.01 rad)."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, read_ssd
    ssp = DIST / "AeroPendulumRigLoop.ssp"
    sim = Rig("rig-sim", tmp_path, duration=60)
    try:
        monkeypatch.setenv("RIG_ADAPTER_PORT", sim.port)
        ps = read_ssd(str(ssp)).system.parameterBindings[0].parameterValues[0]
        bound = {p.name: p.value for p in ps.parameters}
        assert bound["controller.controller"] == str(item("LqRviController", "controller", "lqi"))
        for name, value in [("arm_delay", 0.05), ("comm_timeout", 0.5), ("max_lateness", 0.5),
                            ("rig_watchdog_ms", 400), ("velocity_filter_tau", 0.02)]:
            ps.parameters.append(Parameter(name=f"plant.{name}", type="Real", value=str(value)))
        res = simulate_ssp(str(ssp), stop_time=20.0, step_size=0.002, parameter_set=ps)
    finally:
        sim.close()
    model = tmp_path / "model"
    r = subprocess.run([str(RUNNER), "run", "--scenario", "A", "--controller", "lqi", "--master", "jacobi-zero-start",
                        "--duration", "20", "--dist", str(DIST), "--out", str(model)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    b = csv(model / "A" / "lqi.csv")
    assert abs(res["plant.theta"][-1] - b["theta"][-1]) <= 0.01, (res["plant.theta"][-1], b["theta"][-1])


def tmux(*args, check=True):
    # Its own tmux server (VTOL_TEST_TMUX names another, for a loop beside the suite).
    socket = os.environ.get("VTOL_TEST_TMUX", "vtol-test")
    return subprocess.run(["tmux", "-L", socket, *args], capture_output=True, text=True, check=check)


def test_live_view_in_a_real_terminal_stops_on_its_key(tmp_path):
    """The live view in tmux against the firmware in simavr: capture-pane reads the charts,
    the state and the link's health; send-keys presses `s`; the trace shows the STOP and the
    CSV every row up to it."""
    assert shutil.which("tmux"), "tests/run.sh installs tmux"
    sim = Rig("rig-sim", tmp_path)
    out = tmp_path / "out"
    cmd = " ".join([str(RUNNER), "run", "--plant", "rig", "--port", sim.port, "--dist", str(DIST), "--out", str(out),
                    *RIG_SETTINGS, "--scenario", "A", "--controller", "lqi", "--duration", "30",
                    f"2> {tmp_path / 'stderr.txt'}; echo EXIT=$? > {tmp_path / 'exit.txt'}"])
    try:
        tmux("new-session", "-d", "-s", "live", "-x", "140", "-y", "44", cmd)
        screen = ""
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            time.sleep(0.5)
            screen = tmux("capture-pane", "-t", "live", "-p").stdout
            m = re.search(r"t = ([\d.]+) s", screen)
            if " armed " in screen and m and float(m.group(1)) > 4.0:
                break
        (tmp_path / "screen.txt").write_text(screen)
        assert " armed " in screen and "theta [deg]" in screen and "u [V]" in screen and "eps [deg s]" in screen
        assert "late steps" in screen and "sample age" in screen and "lost telemetry" in screen
        assert "rx errors" in screen and "remaining" in screen and "emergency stop" in screen
        assert re.search(r"[\u2800-\u28ff]", screen), "the charts draw (braille points)"
        tmux("send-keys", "-t", "live", "s")
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline and not (tmp_path / "exit.txt").exists():
            time.sleep(0.2)
        lines = sim.lines()
    finally:
        tmux("kill-server", check=False)
        sim.close()
    assert (tmp_path / "exit.txt").read_text().strip() == "EXIT=4"  # stopped by a request, outputs written
    stderr = (tmp_path / "stderr.txt").read_text()
    m = re.search(r"stopped at t = ([\d.]+) s \(step (\d+) of 15000\) by the stop key", stderr)
    assert m, stderr
    cmds = host_cmds(lines)
    assert all(f == 0 and a == 1000 and b == 1000 for _, f, a, b in cmds[-3:]), cmds[-3:]
    d = csv(out / "A" / "lqi.csv")
    assert len(d) == int(m.group(2)) + 1
    # The FMUs' messages, held while the view owned the terminal, are on stderr afterwards.
    assert "[RigAdapter] rig stopped and disarmed" in stderr
    shot = os.environ.get("VTOL_LIVE_SCREENSHOT")
    if shot:
        pathlib_shot = __import__("pathlib").Path(shot)
        pathlib_shot.write_text(screen)


def test_closing_the_terminal_stops_the_run_and_keeps_it(tmp_path):
    """The live view's window closes mid-run (tmux kill-server: SIGHUP, the terminal hung up):
    the run stops at the next communication point, writes everything and exits; nothing
    hangs on the dead terminal and nothing panics printing to it."""
    out = tmp_path / "out"
    cmd = (f"{RUNNER} run --realtime 1 --scenario A --controller lqi --duration 30 --dist {DIST} --out {out} "
           f"2> {tmp_path / 'stderr.txt'}")
    tmux("new-session", "-d", "-s", "hup", "-x", "120", "-y", "40", cmd)
    time.sleep(3)
    tmux("kill-server", check=False)
    deadline = time.monotonic() + 15
    while time.monotonic() < deadline and not (out / "report.md").exists():
        time.sleep(0.2)
    time.sleep(0.5)
    stderr = (tmp_path / "stderr.txt").read_text()
    assert "by SIGHUP" in stderr and "panicked" not in stderr, stderr
    metrics = json.loads((out / "metrics.json").read_text())["A"]["lqi"]
    assert metrics["partial"] is True and 1.0 < metrics["t_end"] < 10.0
    assert subprocess.run(["pgrep", "-f", str(out)], capture_output=True).returncode == 1, "the runner exited"


def test_a_wrong_firmware_fails_at_initialisation_with_its_reason(tmp_path):
    emu = Rig("emulator", tmp_path, "--wrong-version", "2")
    try:
        r = subprocess.run(run_cmd(emu.port, tmp_path / "out", "--scenario", "A", "--controller", "lqi"),
                           capture_output=True, text=True, timeout=60)
    finally:
        emu.close()
    assert r.returncode != 0
    assert "initialisation failed, nothing was recorded" in r.stderr and "protocol 2." in r.stderr, r.stderr


def test_single_bad_and_lost_frames_are_counted_the_run_completes_and_the_link_is_judged(tmp_path):
    """Every 50th telemetry frame dropped and every 70th corrupted: the run completes with every
    row, and its link is judged degraded (2 % lost > 1 %, 1.4 % CRC errors > 0.5 %), in the
    exit status (5), the console, the report (cells marked *) and metrics.json."""
    emu = Rig("emulator", tmp_path, "--drop-every", "50", "--corrupt-every", "70")
    try:
        out = tmp_path / "out"
        r = subprocess.run(run_cmd(emu.port, out, "--scenario", "A", "--controller", "lqi", "--duration", "4"),
                           capture_output=True, text=True, timeout=60)
    finally:
        emu.close()
    assert r.returncode == 5, r.stderr
    assert "the rig link was degraded in A lqi" in r.stderr
    d = csv(out / "A" / "lqi.csv")
    assert len(d) == 2001
    assert d["crc_errors"][-1] >= 10 and d["lost_telemetry"][-1] >= 10, (d["crc_errors"][-1], d["lost_telemetry"][-1])
    m = json.loads((out / "metrics.json").read_text())
    link = m["A"]["lqi"]["link"]
    assert link["verdict"] == "degraded" and link["lost_telemetry"] == d["lost_telemetry"][-1]
    assert any(e.startswith("lost telemetry") for e in link["exceeded"])
    assert any(e.startswith("host CRC errors") for e in link["exceeded"])
    assert m["outcome"]["status"] == "complete" and m["outcome"]["link_degraded"] == ["A/lqi"]
    report = (out / "report.md").read_text()
    assert "LINK DEGRADED" in report and re.search(r"\| E_ss \[deg\] \| [\d.]+\* \|", report), report
    assert re.search(r"E_ss \[deg\]\s+[\d.]+\*", r.stdout), r.stdout


def test_a_killed_runner_loses_at_most_the_last_100_ms(tmp_path):
    """kill -9 runs no code (the rig's own watchdog stops the motors, RIG.md): the rows
    reached the disk every 50 ms before it. The rig run is paced 1:1 to the wall clock, so
    the rows measured by the kill are those on disk at a flush plus the wall time since."""
    def last_t(path):
        lines = [l for l in path.read_text().splitlines()[1:] if l.count(",") >= 20]
        return float(lines[-1].split(",")[0]) if lines else -1.0
    emu = Rig("emulator", tmp_path)
    try:
        out = tmp_path / "out"
        p = subprocess.Popen(run_cmd(emu.port, out, "--scenario", "A", "--controller", "lqi", "--duration", "20"),
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        # The rows grow in the run's staging folder, where a killed run leaves them.
        csv_path = out / f"unfinished-run-{p.pid}" / "A" / "lqi.csv"
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and not (csv_path.exists() and last_t(csv_path) > 2.0):
            time.sleep(0.05)
        # Catch a flush: the moment the file's last row changes.
        t1 = last_t(csv_path)
        while last_t(csv_path) == t1:
            time.sleep(0.002)
        w1, t1 = time.monotonic(), last_t(csv_path)
        time.sleep(0.5)
        w2 = time.monotonic()
        p.kill()
        p.wait()
        kept = last_t(csv_path)
    finally:
        emu.close()
    measured = t1 + (w2 - w1)
    # 100 ms, plus this VM's scheduling slack between the runner's flush and this poll.
    assert measured - kept <= 0.1 + 0.1, (measured, kept)
    # The folder holds an unfinished rig sitting: a new run into it is refused, and `report`
    # takes those rows in and summarises them, every one kept.
    r = subprocess.run([str(RUNNER), "run", "--dist", str(DIST), "--out", str(out), "--scenario", "A",
                        "--controller", "lqi", "--duration", "1"], capture_output=True, text=True, timeout=60)
    assert r.returncode != 0 and "unfinished: `fmu-build report` summarises it" in r.stderr, r.stderr
    assert last_t(csv_path) == kept
    r = subprocess.run([str(RUNNER), "report", str(out)], capture_output=True, text=True, timeout=60)
    assert "took in" in r.stderr and last_t(out / "A" / "lqi.csv") == kept, r.stderr
    m = json.loads((out / "metrics.json").read_text())["A"]["lqi"]
    assert m["partial"] is True and m["t_end"] == pytest.approx(kept)
