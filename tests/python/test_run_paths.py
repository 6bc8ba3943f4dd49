"""Issue 34.4 and 34.6, through the CLI from a directory other than the checkout: relative
paths are the current directory's; a run's outputs are committed as a whole (a run that
recorded nothing leaves the folder as it was, a subset run removes what an earlier run wrote
and this one did not, a user's own files are never touched); a corrupt binary is named, not
a signal; a paced run honours a signal at any pace; tune refuses what its search would
overwrite and limits that cannot run."""

import os
import shutil
import signal
import subprocess
import time
import zipfile

import pytest

from conftest import DIST, ROOT

RUNNER = ROOT / "target" / "release" / "fmu-build"


def fb(cwd, *args, timeout=120):
    return subprocess.run([str(RUNNER), *args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def files(folder):
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def test_relative_paths_are_the_current_directorys_and_the_checkout_is_not_touched(tmp_path):
    checkout_out = ROOT / "out"
    before = sorted(p.as_posix() for p in checkout_out.rglob("*")) if checkout_out.exists() else None
    dist = tmp_path / "fmus"
    shutil.copytree(DIST, dist)
    work = tmp_path / "work"
    work.mkdir()
    r = fb(work, "run", "--scenario", "A", "--controller", "lqi", "--duration", "2", "--out", "relout",
           "--dist", "../fmus")
    assert r.returncode == 0, r.stderr
    assert (work / "relout" / "metrics.json").exists() and (work / "relout" / "A" / "lqi.csv").exists()
    assert "-> relout" in r.stdout
    # Without --dist: the FMUs of the checkout the tool was built from; --out's default is ./out.
    r = fb(work, "run", "--scenario", "A", "--controller", "lqi", "--duration", "2")
    assert r.returncode == 0, r.stderr
    assert (work / "out" / "metrics.json").exists()
    after = sorted(p.as_posix() for p in checkout_out.rglob("*")) if checkout_out.exists() else None
    assert after == before, "a run from another folder wrote into the checkout's out/"


def test_a_subset_run_replaces_the_previous_runs_files_and_keeps_the_users(tmp_path):
    run = lambda *a: fb(tmp_path, "run", "--out", "o", "--duration", "2", *a)  # noqa: E731
    assert run("--scenario", "A,C").returncode == 0
    (tmp_path / "o" / "notes.txt").write_text("mine")
    (tmp_path / "o" / "C" / "my-plot.png").write_bytes(b"mine")
    r = run("--scenario", "A", "--controller", "lqi")
    assert r.returncode == 0, r.stderr
    left = files(tmp_path / "o")
    assert "A/lqi.csv" in left and "A/lqrvi.csv" not in left and "C/lqi.csv" not in left and "C/plot.png" not in left
    assert left["notes.txt"] == b"mine" and left["C/my-plot.png"] == b"mine"
    manifest = (tmp_path / "o" / ".fmu-build-run.manifest").read_text().split()
    assert sorted(manifest) == sorted(k for k in left if k not in ("notes.txt", "C/my-plot.png",
                                                                  ".fmu-build-run.manifest"))
    assert not [p for p in (tmp_path / "o").iterdir() if p.name.startswith("unfinished-run-")]


def test_a_run_that_records_nothing_leaves_the_folder_as_it_was(tmp_path):
    assert fb(tmp_path, "run", "--out", "o", "--scenario", "A", "--duration", "2").returncode == 0
    before = files(tmp_path / "o")
    bad = tmp_path / "fmus"
    shutil.copytree(DIST, bad)
    # A controller that cannot initialise (no stabilising Riccati design): nothing is recorded.
    r = fb(tmp_path, "run", "--out", "o", "--scenario", "A", "--duration", "2", "--dist", str(bad),
           "--controller-set", "gain_source=riccati", "--controller-set", "q_eps=0")
    assert r.returncode != 0
    assert "nothing was recorded, and o is as it was" in r.stderr, r.stderr
    assert "0 runs" not in r.stdout and "simulated" not in r.stdout
    assert files(tmp_path / "o") == before


def test_a_run_stopped_midway_says_so_first_and_keeps_what_it_measured(tmp_path):
    p = subprocess.Popen([str(RUNNER), "run", "--out", "o", "--scenario", "A,C", "--controller", "lqi",
                          "--duration", "30", "--realtime", "10", "--view", "lines"], cwd=tmp_path,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    csv = tmp_path / "o" / f"unfinished-run-{p.pid}" / "A" / "lqi.csv"
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and not (csv.exists() and len(csv.read_text().splitlines()) > 200):
        time.sleep(0.05)
    p.send_signal(signal.SIGTERM)
    out, err = p.communicate(timeout=30)
    assert p.returncode != 0
    import json
    m = json.loads((tmp_path / "o" / "metrics.json").read_text())
    assert m["outcome"]["status"] == "stopped" and m["outcome"]["partial"] == ["A/lqi"]
    assert m["A"]["lqi"]["partial"] is True
    report = (tmp_path / "o" / "report.md").read_text()
    assert report.split("\n", 3)[2].startswith("**STOPPED: A lqi: stopped at t = "), report[:300]
    assert "A/lqi.csv (partial: t = 0 to" in report
    assert "C" not in m


@pytest.mark.parametrize("pace", ["0.01", "1"])
def test_a_paced_run_honours_sigterm_at_any_pace(tmp_path, pace):
    p = subprocess.Popen([str(RUNNER), "run", "--out", "o", "--scenario", "A", "--controller", "lqi",
                          "--duration", "10", "--realtime", pace, "--view", "lines"], cwd=tmp_path,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    staging = tmp_path / "o" / f"unfinished-run-{p.pid}" / "A" / "lqi.csv"
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and not staging.exists():
        time.sleep(0.02)
    time.sleep(0.3)
    t0 = time.monotonic()
    p.send_signal(signal.SIGTERM)
    p.communicate(timeout=30)
    # One 20 ms pacing slice, plus the outputs' writing, on a busy machine.
    assert time.monotonic() - t0 < 3.0
    assert p.returncode != 0 and (tmp_path / "o" / "report.md").exists()


def test_a_truncated_binary_is_named_not_a_signal(tmp_path):
    dist = tmp_path / "fmus"
    shutil.copytree(DIST, dist)
    src = DIST / "AeroPendulum.fmu"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dist / "AeroPendulum.fmu", "w") as zout:
        for info in zin.infolist():
            data = zin.read(info)
            zout.writestr(info, data[: len(data) // 3] if info.filename.endswith(".so") else data)
    r = fb(tmp_path, "run", "--dist", str(dist), "--out", "o", "--scenario", "A")
    assert r.returncode == 1, (r.returncode, r.stderr)
    assert "AeroPendulum.fmu: its binary binaries/linux64/AeroPendulum.so cannot be loaded" in r.stderr
    assert "lies beyond the end of the file" in r.stderr and "truncated" in r.stderr, r.stderr
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


@pytest.mark.parametrize("args,says", [
    (["--controller-set", "q_th=5"], "q_th is searched: every trial sets it"),
    (["--controller-set", "alpha_max=5"], "alpha_max is searched"),
    (["--controller-set", "gain_source=explicit"], "gain_source is riccati in every trial"),
    (["--controller-set", "controller=lqi"], "controller is the tuned law"),
    (["--threshold", "nan"], "not a positive, finite cost"),
    (["--threshold", "-1"], "not a positive, finite cost"),
    (["--k-max", "0"], "at least 1"),
    (["--starts", "0"], "at least 1"),
])
def test_tune_refuses_what_its_search_would_overwrite_and_limits_that_cannot_run(tmp_path, args, says):
    r = fb(tmp_path, "tune", "--no-compare", "--out", "t", *args, timeout=30)
    assert r.returncode != 0 and says in r.stderr, r.stderr
    assert not (tmp_path / "t").exists()


def test_sensitivity_refuses_what_it_varies(tmp_path):
    r = fb(tmp_path, "sensitivity", "--controller-set", "Ka=3", "--out", "s", timeout=30)
    assert r.returncode != 0 and "varied by the sensitivity runs (its nominal value: --ka)" in r.stderr, r.stderr
    assert not os.path.exists(tmp_path / "s")
