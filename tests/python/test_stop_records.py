"""Issue 35.2: the stop records are true. Through the CLI against rig-sim (the firmware in
simavr) and the emulator, reading the frames the rig received from their traces: which
request stopped the run, at which step, whether STOP or ESTOP went out (the adapter's own
record, read back after the run), and what was written, in the exit status, the message and
metrics.json; a request during the ESCs' arming ends it within a heartbeat."""

import json
import os
import re
import signal
import subprocess
import threading
import time

from test_hardware_day import CYCLES_PER_S, RIG_SETTINGS, Rig, host_cmds, run_cmd, tmux

STOPPED, EMERGENCY = 4, 3


def wait_for(pred, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if pred():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def test_a_stop_during_the_arming_ends_it_within_a_heartbeat(tmp_path):
    sim = Rig("rig-sim", tmp_path)
    settings = [("arm_delay=3" if a == "arm_delay=0.05" else a) for a in RIG_SETTINGS]
    out = tmp_path / "out"
    try:
        p = subprocess.Popen(run_cmd(sim.port, out, "--scenario", "A", "--controller", "lqi", "--duration", "10",
                                     settings=settings), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # The arming has begun: the rig receives ARM commands (flags 1).
        wait_for(lambda: any(f == 1 for _, f, _, _ in host_cmds(sim.trace.read_text().splitlines())), 30, "ARM")
        time.sleep(0.5)
        os.kill(sim.proc.pid, signal.SIGUSR1)
        os.kill(p.pid, signal.SIGINT)
        t0 = time.monotonic()
        _, stderr = p.communicate(timeout=30)
        took = time.monotonic() - t0
        lines = sim.lines()
    finally:
        sim.close()
    assert p.returncode == STOPPED, (p.returncode, stderr)
    mark = next(int(l.split()[0]) for l in lines if l.endswith(" mark"))
    cmds = host_cmds(lines)
    first_stop = next(c for c, f, a, b in cmds if c > mark and f == 0)
    # One heartbeat (10 ms) and the scheduling of two busy cores, far from the 2.5 s it took.
    assert (first_stop - mark) / CYCLES_PER_S <= 0.1, (first_stop - mark) / CYCLES_PER_S
    assert all(f == 0 for c, f, a, b in cmds if c >= first_stop), "never armed again"
    assert took < 5.0, took
    assert "by SIGINT" in stderr and "cancelled by the master during the ESCs' arming time" in stderr, stderr
    m = json.loads((out / "metrics.json").read_text())
    assert m["outcome"]["status"] == "stopped" and m["outcome"]["by"] == "SIGINT"
    assert m["outcome"]["rig_stop_frames"]["A/lqi"]["stop_frames"] >= 3
    assert m["outcome"]["rig_stop_frames"]["A/lqi"]["estop_frames"] == 0


def test_sigint_mid_run_records_the_request_the_step_and_the_stop_frames(tmp_path):
    emu = Rig("emulator", tmp_path)
    out = tmp_path / "out"
    try:
        p = subprocess.Popen(run_cmd(emu.port, out, "--scenario", "A", "--controller", "lqi", "--duration", "10"),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        csv = out / f"unfinished-run-{p.pid}" / "A" / "lqi.csv"
        wait_for(lambda: csv.exists() and len(csv.read_text().splitlines()) > 500, 30, "rows")
        p.send_signal(signal.SIGINT)
        _, stderr = p.communicate(timeout=30)
        lines = emu.lines()
    finally:
        emu.close()
    assert p.returncode == STOPPED, stderr
    m = re.search(r"stopped at t = ([\d.]+) s \(step (\d+) of 5000\) by SIGINT", stderr)
    assert m, stderr
    metrics = json.loads((out / "metrics.json").read_text())
    o = metrics["outcome"]
    assert o["status"] == "stopped" and o["by"] == "SIGINT" and o["partial"] == ["A/lqi"]
    frames = o["rig_stop_frames"]["A/lqi"]
    assert frames["stop_frames"] >= 3 and frames["estop_frames"] == 0 and frames["stop_verified"] == 1, frames
    cmds = host_cmds(lines)
    assert not [c for c in cmds if c[1] & 2], "no ESTOP went out"
    assert all(f == 0 for _, f, _, _ in cmds[-3:])
    report = (out / "report.md").read_text()
    assert "the rig adapter wrote STOP x" in report and "telemetry then showed the motors disarmed" in report


def test_a_second_sigint_is_an_emergency_only_while_something_is_live(tmp_path):
    """Two SIGINTs 50 ms apart: while the instances are live the second is the emergency
    (exit 3, ESTOP on the wire, as the message says); once they are freed it stops nothing
    more (exit 4, no ESTOP, the outputs written). Either way the record is what happened."""
    emu = Rig("emulator", tmp_path)
    out = tmp_path / "out"
    try:
        p = subprocess.Popen(run_cmd(emu.port, out, "--scenario", "A", "--controller", "lqi", "--duration", "10"),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        csv = out / f"unfinished-run-{p.pid}" / "A" / "lqi.csv"
        wait_for(lambda: csv.exists() and len(csv.read_text().splitlines()) > 500, 30, "rows")
        p.send_signal(signal.SIGINT)
        time.sleep(0.05)
        p.send_signal(signal.SIGINT)
        _, stderr = p.communicate(timeout=30)
        lines = emu.lines()
    finally:
        emu.close()
    estops = [c for c in host_cmds(lines) if c[1] & 2]
    if p.returncode == EMERGENCY:
        m = re.search(r"RigAdapter wrote ESTOP (\d+) times", stderr)
        assert m and int(m.group(1)) >= 3 and len(estops) >= 3, (stderr, estops)
        assert "the rows written so far are in" in stderr and "fmu-build report" in stderr
    else:
        assert p.returncode == STOPPED, stderr
        # (The second may come after the process began its exit: then there is nothing to say.)
        assert not estops and ("a second stop request" not in stderr or "nothing is running any more" in stderr)
        assert (out / "metrics.json").exists()


def test_the_emergency_key_sends_estop_and_says_so(tmp_path):
    emu = Rig("emulator", tmp_path)
    out = tmp_path / "out"
    cmd = " ".join(run_cmd(emu.port, out, "--scenario", "A", "--controller", "lqi", "--duration", "30")
                   ).replace("--view lines", "--view live") + f" 2> {tmp_path / 'stderr.txt'}; echo EXIT=$? > {tmp_path / 'exit.txt'}"
    try:
        tmux("new-session", "-d", "-s", "estop", "-x", "140", "-y", "44", cmd)
        wait_for(lambda: " armed " in tmux("capture-pane", "-t", "estop", "-p").stdout, 30, "armed")
        time.sleep(1.0)
        tmux("send-keys", "-t", "estop", "e")
        wait_for(lambda: (tmp_path / "exit.txt").exists(), 15, "exit")
        # The runner has exited; the emulator traces what it read as it gets to run.
        estops = lambda: [c for c in host_cmds(emu.trace.read_text().splitlines()) if c[1] & 2]
        try:
            wait_for(lambda: len(estops()) >= 3, 5, "three ESTOP frames in the emulator's trace")
        except AssertionError:
            pass  # the assertion below says what arrived
        lines = emu.lines()
    finally:
        tmux("kill-server", check=False)
        emu.close()
    assert (tmp_path / "exit.txt").read_text().strip() == f"EXIT={EMERGENCY}"
    stderr = (tmp_path / "stderr.txt").read_text()
    m = re.search(r"emergency stop by the emergency-stop key \(e\) at step (\d+) of the current run: RigAdapter "
                  r"wrote ESTOP (\d+) times", stderr)
    assert m and int(m.group(1)) > 0 and int(m.group(2)) >= 3, stderr
    assert len([c for c in host_cmds(lines) if c[1] & 2]) >= 3


def test_a_stop_during_the_rest_wait_cuts_no_run_and_says_so(tmp_path):
    emu = Rig("emulator", tmp_path, duration=200)
    out = tmp_path / "out"
    try:
        p = subprocess.Popen(run_cmd(emu.port, out, "--scenario", "A", "--controller", "both", "--duration", "2"),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        seen = threading.Event()
        err_lines = []

        def read():
            for line in p.stderr:
                err_lines.append(line)
                if "waiting for the arm to come to rest" in line:
                    seen.set()
        reader = threading.Thread(target=read, daemon=True)
        reader.start()
        assert seen.wait(60), "".join(err_lines)
        p.send_signal(signal.SIGINT)
        p.wait(timeout=30)
        reader.join(timeout=10)
    finally:
        emu.close()
    stderr = "".join(err_lines)
    assert p.returncode == STOPPED, stderr
    assert "while waiting for the arm to come to rest" in stderr and "no run was cut short" in stderr, stderr
    assert "marked partial" not in stderr
    o = json.loads((out / "metrics.json").read_text())["outcome"]
    assert o["status"] == "stopped" and o["partial"] == [] and o["runs"] == 1
