"""Issue 35.1: a sitting is a folder of its own. Through the CLI against the emulator: a rig
run without --out writes a new folder per sitting; an --out that holds a rig sitting is
refused unless --continue, which adds runs with the same settings and never replaces one;
`fmu-build report DIR` rebuilds metrics.json, report.md and the plots from the CSVs and their
records alone, equal to the run's own, and summarises a sitting that an emergency stop ended."""

import json
import shutil
import subprocess
import time

from conftest import DIST, ROOT
from test_hardware_day import RIG_SETTINGS, Rig, rig_completed

RUNNER = ROOT / "target" / "release" / "fmu-build"


def rig_run(cwd, port, *args, timeout=120):
    return subprocess.run([str(RUNNER), "run", "--plant", "rig", "--port", port, "--view", "lines", *RIG_SETTINGS,
                           "--controller", "lqi", "--duration", "2", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout)


def files(folder):
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def test_a_sitting_gets_its_folder_and_is_never_written_over(tmp_path):
    emu = Rig("emulator", tmp_path, duration=200)
    try:
        first = rig_run(tmp_path, emu.port, "--scenario", "A")
        assert rig_completed(first), first.stderr
        sittings = sorted((tmp_path / "out").glob("rig-*"))
        assert len(sittings) == 1 and (sittings[0] / "A" / "lqi.csv").exists(), list((tmp_path / "out").iterdir())
        sitting = sittings[0]
        before = files(sitting)
        # The same folder again: refused, nothing touched.
        again = rig_run(tmp_path, emu.port, "--scenario", "A", "--out", str(sitting))
        assert again.returncode != 0 and "holds a rig sitting (1 run(s) measured: A lqi)" in again.stderr, again.stderr
        assert "--continue" in again.stderr and files(sitting) == before
        model = subprocess.run([str(RUNNER), "run", "--out", str(sitting), "--scenario", "A", "--duration", "2"],
                               capture_output=True, text=True, timeout=60)
        assert model.returncode != 0 and "holds a rig sitting" in model.stderr and files(sitting) == before
        # --continue adds a run with the sitting's settings, and refuses one it has measured.
        more = rig_run(tmp_path, emu.port, "--scenario", "C", "--out", str(sitting), "--continue")
        assert rig_completed(more), more.stderr
        twice = rig_run(tmp_path, emu.port, "--scenario", "C", "--out", str(sitting), "--continue")
        assert twice.returncode != 0 and "C/lqi.csv is already measured in this sitting" in twice.stderr
        other = rig_run(tmp_path, emu.port, "--scenario", "B", "--out", str(sitting), "--continue", "--plant-set",
                        "theta_limit=1.3")
        assert other.returncode != 0 and "has other ones (the start values" in other.stderr, other.stderr
    finally:
        emu.close()
    after = files(sitting)
    assert after["A/lqi.csv"] == before["A/lqi.csv"], "the first run's rows are never rewritten"
    m = json.loads(after["metrics.json"])
    assert set(m) >= {"A", "C"} and m["config"]["plant"] == "rig"
    assert "## Scenario A" in after["report.md"].decode() and "## Scenario C" in after["report.md"].decode()


def test_report_rebuilds_a_runs_outputs_equal_to_its_own(tmp_path):
    r = subprocess.run([str(RUNNER), "run", "--out", "o", "--scenario", "A,D", "--duration", "45"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "o"
    own = {k: v for k, v in files(out).items() if k in ("metrics.json", "report.md", "A/plot.png", "D/plot.png")}
    assert len(own) == 4
    for k in own:
        (out / k).unlink()
    rebuilt = subprocess.run([str(RUNNER), "report", "o"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert rebuilt.returncode == 0, rebuilt.stderr
    for k, v in own.items():
        assert (out / k).read_bytes() == v, k
    assert "rebuilt from 4 run(s)' CSVs and records" in rebuilt.stdout


def test_a_killed_sitting_is_summarised_after_the_fact(tmp_path):
    """kill -9 during the second run of a sitting (as after an emergency exit, the process
    writes nothing more): `fmu-build report` takes in the unfinished run's rows and records
    and summarises the whole sitting, that run marked as the process left it."""
    emu = Rig("emulator", tmp_path, duration=200)
    out = tmp_path / "sitting"
    try:
        first = rig_run(tmp_path, emu.port, "--scenario", "A", "--out", str(out))
        assert rig_completed(first), first.stderr
        p = subprocess.Popen([str(RUNNER), "run", "--plant", "rig", "--port", emu.port, "--view", "lines",
                              *RIG_SETTINGS, "--controller", "lqi", "--duration", "2", "--scenario", "C",
                              "--out", str(out), "--continue"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
        csv = out / f"unfinished-run-{p.pid}" / "C" / "lqi.csv"
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and not (csv.exists() and len(csv.read_text().splitlines()) > 500):
            time.sleep(0.05)
        p.kill()
        p.wait(timeout=30)
    finally:
        emu.close()
    assert (out / f"unfinished-run-{p.pid}").exists()
    rows = len(csv.read_text().splitlines())
    # A new run into the sitting is refused while that run is unfinished, and says how to summarise it.
    refused = subprocess.run([str(RUNNER), "run", "--out", str(out), "--scenario", "A", "--duration", "2"],
                             capture_output=True, text=True, timeout=60)
    assert refused.returncode != 0 and "holds a rig sitting" in refused.stderr
    r = subprocess.run([str(RUNNER), "report", str(out)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 1 and "took in" in r.stderr, r.stderr
    m = json.loads((out / "metrics.json").read_text())
    assert m["C"]["lqi"]["partial"] is True and "the process ended during this run" in m["C"]["lqi"]["stopped"]
    assert m["A"]["lqi"].get("partial") is None and m["outcome"]["status"] == "failed"
    assert len((out / "C" / "lqi.csv").read_text().splitlines()) >= rows - 1
    assert not list(out.glob("unfinished-run-*"))
    assert (out / "C" / "plot.png").exists() and "## Scenario C" in (out / "report.md").read_text()
