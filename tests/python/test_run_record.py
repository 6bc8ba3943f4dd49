"""Issue 23, first items: every output of `fmu-build run` says exactly what ran, from one
record of the run (metrics.json's "config"), and settings that do nothing or cannot run are
refused or warned about with the reason. Through the CLI, as a user calls it."""

import json
import re
import subprocess

import pytest

from conftest import DIST, ROOT

RUNNER = ROOT / "target" / "release" / "fmu-build"


def run(tmp_path, *args, ok=True, duration="6"):
    r = subprocess.run([str(RUNNER), "run", "--dist", str(DIST), "--out", str(tmp_path), "--duration", duration, *args],
                       capture_output=True, text=True)
    if ok:
        assert r.returncode == 0, r.stderr
    return r


def outputs(tmp_path):
    return (json.loads((tmp_path / "metrics.json").read_text()), (tmp_path / "report.md").read_text())


CASES = {
    "linear": ([], "linear gravity (K theta, Eq. 10), no Coulomb friction, no stiction, no dead zone"),
    "rig-like": (["--plant-model", "rig-like"], "sin gravity (K sin theta), Coulomb friction tau_c = 0.03 N m, "
                 "Karnopp stiction tau_s = 0.05 N m, a motor dead zone v_db = 0.5 V"),
    "jacobi": (["--master", "jacobi"], "linear gravity (K theta, Eq. 10)"),
    "jacobi from a zero start": (["--master", "jacobi-zero-start"], "linear gravity (K theta, Eq. 10)"),
    "increment": (["--rvi-form", "increment"], "linear gravity (K theta, Eq. 10)"),
    "lqi only": (["--controller", "lqi"], "linear gravity (K theta, Eq. 10)"),
    "gravity sin, Riccati": (["--plant-set", "gravity=sin", "--controller-set", "gain_source=riccati"],
                             "sin gravity (K sin theta), no Coulomb friction"),
}


@pytest.mark.parametrize("name", list(CASES))
def test_the_report_and_the_record_say_what_ran(tmp_path, name):
    args, plant_sentence = CASES[name]
    r = run(tmp_path, "--scenario", "A,C", *args)
    metrics, report = outputs(tmp_path)
    cfg = metrics["config"]
    # The record.
    assert cfg["preset"] == "calibrated" and cfg["duration_s"] == 6.0 and cfg["fmi"] == "FMI 2.0"
    assert cfg["plant"] == "model" and cfg["plant_fmu"] == "AeroPendulum.fmu"
    assert cfg["plant_model"] == ("rig-like" if "rig-like" in args else "linear")
    master = args[args.index("--master") + 1] if "--master" in args else "jacobi" if "rig-like" in args \
        else "gauss-seidel"
    assert cfg["master"] == master
    # The reading the LQ-RVI reported (none where no LQ-RVI ran).
    lqi_only = "lqi" in args
    assert cfg["reading"] == (None if lqi_only else "increment" if "increment" in args else "recursive")
    assert cfg["overrides"] == [f"{'plant' if a == '--plant-set' else 'controller'}.{v}"
                                for a, v in zip(args, args[1:]) if a in ("--plant-set", "--controller-set")]
    assert {f["identifier"] for f in cfg["fmus"]} == {"ScenarioSignals", "LqRviController", "AeroPendulum"}
    assert all(re.fullmatch(r"\{[0-9a-f-]{36}\}", f["guid"]) for f in cfg["fmus"])
    lqi_only = "lqi" in args
    assert set(cfg["gains"]) == ({"lqi"} if lqi_only else {"lqi", "lqrvi"})
    riccati = "gain_source=riccati" in args
    k = cfg["gains"]["lqi"]
    if riccati:
        assert cfg["gain_source"] == "Riccati design" and k["riccati_residual"] < 1e-9
        assert k["k_th"] != pytest.approx(9.57 / 7.14)
    else:
        assert k["k_th"] == pytest.approx(9.57 / 7.14) and k["k_eps"] == pytest.approx(-11.24 / 7.14)
    # The console header (printed once, before the tables) and the report quote it.
    header = re.search(r"^Run: (.*)$", r.stdout, re.M).group(1)
    assert r.stdout.count("Run: ") == 1
    assert f"master {cfg['master']}" in header and f"plant the {cfg['plant_model']} model" in header
    assert f"Run: {header}." in report
    # The labels are what the FMUs reported: each run's read-back law and scenario.
    for s in ("A", "C"):
        for c in cfg["controllers"]:
            rb = metrics[s][c]["read_back"]
            assert rb["controller"]["controller"] == c and rb["signals"]["scenario"] == s
            assert (tmp_path / s / f"{c}.csv").exists()
    if "lqrvi" in cfg["controllers"]:
        assert metrics["A"]["lqrvi"]["read_back"]["controller"]["rvi_form"] == cfg["reading"]
    claims = {c["id"]: c for c in metrics["claims"]}
    for c in metrics["claims"]:
        assert f"- {c['text']}" in report
    assert plant_sentence in report
    # What the master adds to the loop: nothing for Gauss-Seidel; a sample of delay and its
    # start-up for either Jacobi (the comparison with Gauss-Seidel only where that could run).
    if master == "gauss-seidel":
        assert "The master," not in report and "master" not in claims
    else:
        assert f"The master, {master}, steps every FMU from the values of t" in report
        assert ("starts every connection at 0" in report) == (master == "jacobi-zero-start")
        assert ("The default Gauss-Seidel master has none." in report) == ("rig-like" not in args)
    if lqi_only:
        assert "LQ-RVI not run" in report and "not comparable" not in report
        assert "rvi-form" not in report and "modulator" not in report
        assert "| E_ss [deg] | " in report and re.search(r"\| E_ss \[deg\] \| [\d.]+ \| - \|", report)
        assert "LQI only" in header
    else:
        others = [f for f in ("recursive", "output_modulation", "increment") if f != cfg["reading"]]
        assert f"the LQ-RVI ran the {cfg['reading']} reading" in report
        for f in others:
            assert f"`--rvi-form {f}`" in report
        assert f"`--rvi-form {cfg['reading']}`" not in report
        # The spellings the report suggests are the command line's.
        for f in others:
            assert subprocess.run([str(RUNNER), "run", "--rvi-form", f, "--help"], capture_output=True).returncode == 0
    gains = [c for i, c in claims.items() if i.startswith("gains:")]
    if riccati:
        assert all("designed by the Riccati equation" in g["text"] for g in gains)
        assert "sign-corrected" not in report
    else:
        assert all("the published [9.57, 3.26, 1.08, -11.24], sign-corrected" in g["text"] for g in gains)
    # Scenario-specific sentences only for the scenarios that ran.
    assert "noise:C" in claims and "mass:B" not in claims and "payload:E" not in claims
    # 6 s runs are not the article's: shown beside Table 2, not graded.
    assert "not_graded" in claims and "its runs are 6 s long" in claims["not_graded"]["text"]
    assert "within 25 %: yes" not in report and "reproduces (direction" not in report
    # E_ss defined.
    assert "**E_ss** [deg]: the RMS of the tracking error" in report
    assert (tmp_path / "A" / "plot.png").exists()


def test_the_rig_is_described_as_the_rig(tmp_path):
    from test_hardware_day import RIG_SETTINGS, Rig
    emu = Rig("emulator", tmp_path)
    try:
        r = run(tmp_path / "out", "--plant", "rig", "--port", emu.port, "--scenario", "A", "--controller", "lqi",
                "--view", "lines", *RIG_SETTINGS, duration="1")
    finally:
        emu.close()
    metrics, report = outputs(tmp_path / "out")
    assert metrics["config"]["plant"] == "rig" and metrics["config"]["plant_model"] is None
    assert "plant the rig (RigAdapter.fmu)" in r.stdout and "plant model linear" not in r.stdout
    assert "The plant is the rig through RigAdapter.fmu" in report
    assert "Eq. 10" not in report and "holding" not in report
    assert {f["identifier"] for f in metrics["config"]["fmus"]} == {
        "ScenarioSignals", "LqRviController", "RigAdapter", "AeroPendulum"}


@pytest.mark.parametrize("args,says", [
    (["--duration", "-5"], "-5 is not a positive, finite number of seconds"),
    (["--duration", "0.001"], "shorter than one 2 ms step"),
    (["--duration", "1e9"], "more than 1000000000"),
    (["--duration", "1e308"], "more than 1000000000"),
    (["--realtime", "1e-9"], "not a pace from 0.01 to 1000"),
    (["--realtime", "nan"], "not a pace from 0.01 to 1000"),
    (["--rest-timeout", "5"], "it needs --plant rig"),
    (["--controller", "lqi", "--rvi-form", "increment"], "with --controller lqi no LQ-RVI runs"),
    (["--controller", "lqi", "--controller-set", "controller=lqrvi"], "use --controller instead"),
    (["--controller-set", "rvi_form=increment"], "use --rvi-form instead"),
    (["--signals-set", "scenario=4"], "use --scenario instead"),
    (["--plant-set", "u=3"], "sets at every step, so a start value would be overwritten"),
    (["--controller-set", "theta=1"], "sets at every step, so a start value would be overwritten"),
    (["--controller-set", "u=1"], "which the FMU computes"),
    (["--plant-set", "Kt=0"], "outside the declared range of AeroPendulum.Kt, (0, inf)"),
    (["--plant-set", "Kt=-1"], "outside the declared range of AeroPendulum.Kt, (0, inf)"),
    (["--plant-set", "tau_c=nan"], "must be a finite number"),
    (["--plant-set", "gravity=cos"], "not an item of gravity (linear, sin)"),
    (["--plant-set", "nope=1"], "AeroPendulum has no variable 'nope'"),
    (["--scenario", "D,E,F", "--duration", "20"], "ends before D's first pulse at 20 s"),
    (["--duration", "1000000"], "of CSV into"),
    (["--scenario", "A,A"], "names A twice"),
    (["--port", "/dev/ttyACM0"], "it needs --plant rig"),
    (["--plant-model", "rig-like", "--master", "gauss-seidel"], "cannot run --master gauss-seidel"),
    (["--plant", "rig", "--plant-model", "rig-like"], "the rig (--plant rig) has its own physics"),
])
def test_what_cannot_run_is_refused_before_anything_runs(tmp_path, args, says):
    r = subprocess.run([str(RUNNER), "run", "--dist", str(DIST), "--out", str(tmp_path), *args],
                       capture_output=True, text=True, timeout=30)
    assert r.returncode != 0
    assert says in r.stderr, r.stderr
    assert "panicked" not in r.stderr and "memory allocation" not in r.stderr
    assert not (tmp_path / "metrics.json").exists() and not list(tmp_path.iterdir())


@pytest.mark.parametrize("args,says", [
    (["--controller-set", "q_th=1000"], "q_th=1000 does nothing: the preset's gains are explicit"),
    (["--controller-set", "R=0"], "R=0 does nothing: the preset's gains are explicit"),
    (["--controller-set", "gain_source=riccati", "--controller-set", "k_th=3"],
     "k_th=3 does nothing: gain_source = riccati designs the gains"),
])
def test_settings_that_do_nothing_are_warned_about_everywhere(tmp_path, args, says):
    r = run(tmp_path, "--scenario", "A", "--controller", "lqi", *args)
    metrics, report = outputs(tmp_path)
    assert says in r.stderr
    assert any(says in w for w in metrics["config"]["ignored_settings"])
    assert says in report


def test_tune_refuses_fair_without_compare():
    r = subprocess.run([str(RUNNER), "tune", "--fair", "--no-compare"], capture_output=True, text=True, timeout=30)
    assert r.returncode != 0 and "--no-compare skips" in r.stderr


def test_one_run_is_one_run(tmp_path):
    r = run(tmp_path, "--scenario", "A", "--controller", "lqi")
    assert "1 run of 6 s" in r.stdout and "1 runs" not in r.stdout


def test_a_tuned_controller_runs_from_its_best_json_and_says_so(tmp_path):
    t = subprocess.run([str(RUNNER), "tune", "--k-max", "20", "--coarse", "8", "--no-compare", "--dist", str(DIST),
                        "--out", str(tmp_path / "tune")], capture_output=True, text=True, timeout=300)
    assert t.returncode == 0, t.stderr
    best = json.loads((tmp_path / "tune" / "best.json").read_text())
    assert best["tuned_on"]["plant_model"] == "linear" and best["tuned_on"]["reading"] == "recursive"
    assert set(best["designed_gains"]) == {"k_th", "k_thd", "k_thdd", "k_eps", "riccati_residual"}
    assert isinstance(best["on_range_bound"], list)
    tune_md = (tmp_path / "tune" / "tune.md").read_text()
    assert "Tuned on: preset calibrated, plant model linear, reading recursive" in tune_md
    assert "On a range bound:" in tune_md and "--controller-params" in tune_md
    r = run(tmp_path / "run", "--scenario", "A", "--controller-params", str(tmp_path / "tune" / "best.json"))
    cfg = json.loads((tmp_path / "run" / "metrics.json").read_text())["config"]
    # The LQ-RVI that ran designed exactly the gains best.json says; the LQI kept the preset.
    for k in ("k_th", "k_thd", "k_thdd", "k_eps"):
        assert cfg["gains"]["lqrvi"][k] == pytest.approx(best["designed_gains"][k], rel=1e-12)
    assert cfg["gains"]["lqi"]["k_th"] == pytest.approx(9.57 / 7.14)
    assert "LQ-RVI Riccati design from tuned Q and R" in r.stdout
    assert any(o.startswith("lqrvi.alpha_max=") and o.endswith("(tuned)") for o in cfg["overrides"])
    bad = run(tmp_path / "bad", "--controller-params", str(tmp_path / "run" / "metrics.json"), ok=False)
    assert bad.returncode != 0 and "no \"best\" parameters" in bad.stderr


def test_a_broken_binary_and_a_damaged_archive_are_named(tmp_path):
    import shutil
    import zipfile
    for fmu in DIST.glob("*.fmu"):
        shutil.copy(fmu, tmp_path / fmu.name)
    # A garbage binary inside an otherwise good AeroPendulum.fmu.
    src = DIST / "AeroPendulum.fmu"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(tmp_path / "AeroPendulum.fmu", "w") as zout:
        for info in zin.infolist():
            data = b"garbage" if info.filename.endswith(".so") else zin.read(info)
            zout.writestr(info, data)
    r = subprocess.run([str(RUNNER), "run", "--dist", str(tmp_path), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert r.returncode != 0
    assert "AeroPendulum.fmu: its binary binaries/linux64/AeroPendulum.so cannot be loaded:" in r.stderr, r.stderr
    assert "dlopen failed" not in r.stderr
    # One flipped byte in the middle of LqRviController.fmu.
    shutil.copy(src, tmp_path / "AeroPendulum.fmu")
    data = bytearray((DIST / "LqRviController.fmu").read_bytes())
    data[len(data) // 2] ^= 0xFF
    (tmp_path / "LqRviController.fmu").write_bytes(bytes(data))
    r = subprocess.run([str(RUNNER), "run", "--dist", str(tmp_path), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert r.returncode != 0
    assert "LqRviController.fmu:" in r.stderr and "damaged" in r.stderr and "rebuild it" in r.stderr, r.stderr
