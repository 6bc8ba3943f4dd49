"""Issue 35.6: the arm lands before the motors stop. After the experiment the reference ramps
from where it ended to 0 at --land-rate and the motors stop once the arm has stayed within
3 deg of rest for --land-hold (or after --land-timeout); the landing's rows go to a CSV of
their own and leave the experiment's rows and metrics as they are. Through the CLI: on the
model (exactly), and on the emulator as a rig run does by default, with a stop request in the
middle of a landing."""

import csv
import json
import math
import re
import shutil
import signal
import subprocess

import pytest

from conftest import DIST, ROOT
from test_hardware_day import Rig, rig_completed
from test_stop_records import wait_for

RUNNER = ROOT / "target" / "release" / "fmu-build"
STEP = 0.002
BAND_DEG = 3.0
STOPPED = 4
# The emulator's timing allowances, as test_hardware_day's, without its --land-rate 0.
TIMING = ["--plant-set", "arm_delay=0.05", "--plant-set", "max_lateness=0.5",
          "--plant-set", "comm_timeout=0.5", "--plant-set", "rig_watchdog_ms=400"]


def run(out, *args, timeout=300):
    return subprocess.run([str(RUNNER), "run", "--dist", str(DIST), "--out", str(out), *args],
                          capture_output=True, text=True, timeout=timeout)


def rows(path):
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def check_landing(folder, scenario, controller, rate_deg, hold, timeout, t_start):
    """The landing's record against its own CSV: the ramp's reference exactly, the
    disturbances off, the end where the hold (or the longest wait) put it, the verdict."""
    record = json.loads((folder / "metrics.json").read_text())[scenario][controller]["landing"]
    landing = rows(folder / scenario / f"{controller}.landing.csv")
    assert record["csv"] == f"{scenario}/{controller}.landing.csv"
    assert (record["rate_deg_s"], record["hold_s"], record["timeout_s"]) == (rate_deg, hold, timeout)
    assert len(landing) == record["steps"]
    start = rows(folder / scenario / f"{controller}.csv")[-1]
    assert start["t"] == pytest.approx(t_start) and record["from_deg"] == pytest.approx(
        math.degrees(start["theta_ref"]))
    from_deg = record["from_deg"]
    for j, r in enumerate(landing, start=1):
        assert r["t"] == pytest.approx(t_start + j * STEP, abs=1e-9)
        left = max(0.0, abs(from_deg) - rate_deg * j * STEP)
        assert math.degrees(r["theta_ref"]) == pytest.approx(math.copysign(left, from_deg), abs=1e-9)
        assert r["u_dist"] == 0.0 and r["tau_d"] == 0.0 and r["e_noise"] == 0.0
    ramp = math.ceil(abs(from_deg) / rate_deg / STEP - 1e-9)
    within = 0
    for r in landing:
        within = within + 1 if abs(math.degrees(r["theta"])) <= BAND_DEG else 0
    last = landing[-1]
    assert record["steps_within_band"] == within
    assert record["theta_end_deg"] == pytest.approx(math.degrees(last["theta"]), abs=1e-12)
    assert record["t_end"] == pytest.approx(last["t"])
    held = len(landing) >= ramp and within > round(hold / STEP)
    if record["cut"] is None:
        # It ended at the hold's first moment, or at the longest wait.
        assert held == (len(landing) < ramp + round(timeout / STEP)), (len(landing), ramp, within)
    assert record["landed"] == (abs(math.degrees(last["theta"])) <= BAND_DEG)
    return record, landing


def test_a_model_run_lands_exactly_and_leaves_the_experiment_as_it_was(tmp_path):
    landed = run(tmp_path / "landed", "--scenario", "A,F", "--land-rate", "20", "--land-hold", "1")
    plain = run(tmp_path / "plain", "--scenario", "A,F")
    assert landed.returncode == 0 and plain.returncode == 0, landed.stderr + plain.stderr
    a, b = json.loads((tmp_path / "landed" / "metrics.json").read_text()), json.loads(
        (tmp_path / "plain" / "metrics.json").read_text())
    for s in "AF":
        for c in ("lqi", "lqrvi"):
            # The experiment's rows and metrics are the same bytes and numbers as without a landing.
            assert (tmp_path / "landed" / s / f"{c}.csv").read_bytes() == (tmp_path / "plain" / s / f"{c}.csv").read_bytes()
            keys = [k for k in b[s][c] if k not in ("read_back",)]
            assert {k: a[s][c][k] for k in keys} == {k: b[s][c][k] for k in keys}
            assert "landing" not in b[s][c] and not (tmp_path / "plain" / s / f"{c}.landing.csv").exists()
            record, _ = check_landing(tmp_path / "landed", s, c, 20.0, 1.0, 30.0, 60.0)
            # The article's presets land both laws on the linear model well inside the wait.
            assert record["landed"] and record["cut"] is None, record
            # The report quotes the record's numbers.
            g = lambda x: f"{x:.3g}"
            label = "LQI" if c == "lqi" else "LQ-RVI"
            line = next(l for l in (tmp_path / "landed" / "report.md").read_text().splitlines()
                        if l.startswith(f"- {label}: landed") and f"{s}/{c}.landing.csv" in l)
            assert f"from {g(record['from_deg'])} deg to 0 at 20 deg/s" in line, line
            assert f"theta was {g(record['theta_end_deg'])} deg when the motors stopped at t = {record['t_end']:.3f} s" in line
    # The summary rebuilt from the folder's files says the same, byte for byte.
    copy = tmp_path / "copy"
    shutil.copytree(tmp_path / "landed", copy)
    for f in ["metrics.json", "report.md"]:
        (copy / f).unlink()
    rebuilt = subprocess.run([str(RUNNER), "report", str(copy)], capture_output=True, text=True)
    assert rebuilt.returncode == 0, rebuilt.stderr
    for f in ["metrics.json", "report.md"]:
        assert (copy / f).read_bytes() == (tmp_path / "landed" / f).read_bytes(), f


@pytest.mark.parametrize("args, says", [
    (["--land-hold", "3"], "there is no landing (--land-rate 0, the model's default)"),
    (["--land-rate", "10", "--land-hold", "10", "--land-timeout", "5"], "--land-timeout 5 s is shorter than --land-hold 10 s"),
    (["--land-rate", "-1"], "-1 is not a landing rate from 0 (no landing) to 180 deg/s"),
    (["--land-rate", "10", "--land-hold", "61"], "61 is not a time from 0 to 60 s"),
])
def test_a_landing_that_cannot_be_is_refused(tmp_path, args, says):
    r = run(tmp_path / "out", "--scenario", "A", *args)
    assert r.returncode != 0 and says in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()


def test_a_rig_run_lands_by_default_before_the_motors_stop(tmp_path):
    emu = Rig("emulator", tmp_path)
    out = tmp_path / "out"
    try:
        r = run(out, "--plant", "rig", "--port", emu.port, "--view", "lines", *TIMING, "--scenario", "A",
                "--controller", "lqi", "--duration", "1", "--allow-short")
    finally:
        emu.close()
    assert rig_completed(r), r.stderr
    # The status lines say it is landing, and how long it may still take.
    assert re.search(r"A lqi: landing t = [\d.]+ s \([\d.]+ s left at most\)", r.stderr), r.stderr
    record, landing = check_landing(out, "A", "lqi", 10.0, 2.0, 30.0, 1.0)
    assert record["landed"] and record["cut"] is None, record
    stop = json.loads((out / "metrics.json").read_text())["outcome"]["rig_stop_frames"]["A/lqi"]
    # The motors were stopped after the landing, and telemetry showed them disarmed.
    assert stop["stop_frames"] >= 1 and stop["stop_verified"] == 1, stop
    assert len(rows(out / "A" / "lqi.csv")) == 501
    assert "LQI: landed before the motors stopped" in r.stdout


def test_a_stop_request_during_the_landing_is_recorded_and_keeps_the_experiment(tmp_path):
    emu = Rig("emulator", tmp_path)
    out = tmp_path / "out"
    try:
        p = subprocess.Popen([str(RUNNER), "run", "--dist", str(DIST), "--out", str(out), "--plant", "rig",
                              "--port", emu.port, "--view", "lines", *TIMING, "--scenario", "A", "--controller",
                              "lqi", "--duration", "1", "--allow-short", "--land-rate", "2"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        staged = out / f"unfinished-run-{p.pid}" / "A" / "lqi.landing.csv"
        wait_for(lambda: staged.exists() and len(staged.read_text().splitlines()) > 300, 60, "landing rows")
        p.send_signal(signal.SIGINT)
        stdout, stderr = p.communicate(timeout=30)
    finally:
        emu.close()
    assert p.returncode == STOPPED, stderr
    m = json.loads((out / "metrics.json").read_text())
    o = m["outcome"]
    # The experiment is whole; the landing was cut, by the request, which the record names.
    assert o["status"] == "stopped" and o["by"] == "SIGINT" and o["partial"] == [], o
    assert "partial" not in m["A"]["lqi"] and len(rows(out / "A" / "lqi.csv")) == 501
    record, landing = check_landing(out, "A", "lqi", 2.0, 2.0, 30.0, 1.0)
    assert record["cut_by_request"] is True and "by SIGINT" in record["cut"], record
    assert re.search(r"stopped at t = [\d.]+ s \(the landing's step \d+ of at most \d+\) by SIGINT", record["cut"])
    assert o["rig_stop_frames"]["A/lqi"]["stop_frames"] >= 1
    report = (out / "report.md").read_text()
    assert "**STOPPED: A lqi: the landing: stopped at t = " in report, report
    assert "the LANDING WAS CUT SHORT (stopped at t = " in report and "A/lqi.csv (complete)" in report
    assert "no run was cut short" in stderr, stderr
