"""`fmu-build study --quick` (issue 14): the files, the structure of study.json, every key the
conclusion cites, and numbers checked independently: one tuned trial's J_e recomputed by a
hand-written fmpy loop, and LQ-RVI with its RVI terms off giving exactly the LQI's J_e."""

import csv
import json
import math
import pathlib
import subprocess

import numpy as np
import pytest

from conftest import DIST, ROOT, Slave, strict_gauss_seidel

FORMS = ["recursive", "output_modulation", "increment"]
KT_CALIBRATED = 7.14 * 0.029
T = 0.002


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("out") / "study"
    r = subprocess.run([str(ROOT / "target/release/fmu-build"), "study", "--quick", "--dist", str(DIST),
                        "--out", str(out)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    return out, json.loads((out / "study.json").read_text())


def pointer(doc, key):
    for part in key.strip("/").split("/"):
        doc = doc[int(part)] if isinstance(doc, list) else doc[part]
    return doc


def test_the_study_writes_its_files_and_every_case(study):
    out, doc = study
    assert (out / "study.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    md = (out / "study.md").read_text()
    assert "Tuned LQI against tuned LQ-RVI" in md and "J_e of Eq. 40" in md and "study.png" in md
    assert set(doc["plants"]) == {"linear", "rig-like"}
    for plant in doc["plants"].values():
        assert plant["lqi_eq40"]["trials"] == doc["budget"]["main"]["k_max"]
        assert set(plant["readings"]) == set(FORMS)
        for r in plant["readings"].values():
            # The same budget for both controllers and for the RVI-only search (+2 given points).
            assert r["lqrvi_eq40"]["trials"] == r["lqrvi_so"]["trials"] == doc["budget"]["main"]["k_max"]
            assert r["rvi_only_removed_pct"] >= 0.0
            assert {row["scenario"] for row in r["table2"]} == {"A", "D"}
            lqi = plant["lqi_eq40"]["cost"]
            assert r["improvement_eq40_pct"] == pytest.approx(100 * (lqi - r["lqrvi_eq40"]["cost"]) / lqi)
    assert len(doc["sweep"]["tau_s"]) == 2
    for f in FORMS:
        assert len(doc["sweep"]["improvement_eq40_pct"][f]) == 2


def test_every_number_the_conclusion_states_is_in_study_json(study):
    out, doc = study
    lines = doc["conclusion"]
    # A quick run says so and gives no verdict (issue 25.5).
    assert lines and lines[-1]["text"].startswith("No verdict: this is the quick study"), lines[-1]
    assert not any(line["text"].startswith("Verdict") for line in lines)
    for line in lines:
        assert line["keys"], line
        for key in line["keys"]:
            value = pointer(doc, key)
            assert value is not None, key
            # A percentage the sentence states is the key's value, to one decimal.
            if isinstance(value, float):
                assert f"{abs(value):.1f} %" in line["text"], (key, value, line["text"])
    md = (out / "study.md").read_text()
    assert all(line["text"] in md for line in lines)


def test_lq_rvi_with_its_rvi_terms_off_is_exactly_the_tuned_lqi(study):
    _, doc = study
    for plant in doc["plants"].values():
        for r in plant["readings"].values():
            off, article = r["rvi_only"]["given"]
            assert off["params"][5:] == [0.0, 0.0, 0.0]
            assert off["cost"] == plant["lqi_eq40"]["cost"]
            assert article["params"][5:] == [8.18, 36.8, 25.6]


def test_one_tuned_trial_recomputed_by_a_hand_written_fmpy_loop(study):
    """The tuned LQI of the linear plant: experiment A for 40 s through the packaged FMUs in
    fmpy (zero-delay loop), J_e = sum over the samples before the last of ((r - theta) in deg)^2
    + u^2, times T (Eq. 40, the rectangle rule)."""
    _, doc = study
    best = doc["plants"]["linear"]["lqi_eq40"]
    p = best["params"]
    sig = Slave("ScenarioSignals", "signals")
    ctl = Slave("LqRviController", "controller")
    plant = Slave("AeroPendulum", "plant")
    sig.start({"scenario": "A"}, exit=False)
    ctl.start({"controller": "lqi", "gain_source": "riccati", "Kt": KT_CALIBRATED,
               **{k: p[k] for k in ["q_th", "q_thd", "q_thdd", "q_eps", "R"]}}, exit=False)
    plant.start({"Kt": KT_CALIBRATED}, exit=False)
    rows = np.array(list(strict_gauss_seidel(sig, ctl, plant, 20000, T)))
    for s in (sig, ctl, plant):
        s.close()
    r, theta, u = rows[:-1, 1], rows[:-1, 5], rows[:-1, 8]
    j_e = float(np.sum((np.degrees(r - theta)) ** 2 + u ** 2) * T)
    assert j_e == pytest.approx(best["cost"], rel=1e-9)


def test_the_main_commands_report_quotes_the_studys_verdict(study):
    """Issue 14.5: out/report.md links the study's conclusion when out/study has one."""
    out, doc = study
    r = subprocess.run([str(ROOT / "target/release/fmu-build"), "run", "--scenario", "A", "--controller", "lqi",
                        "--duration", "5", "--dist", str(DIST), "--out", str(out.parent)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    report = (out.parent / "report.md").read_text()
    assert "[study/study.md](study/study.md)" in report
    assert doc["conclusion"][-1]["text"] in report


def guid(name):
    import re
    text = (ROOT / "modelDescription" / f"{name}.xml").read_text()
    return re.search(r'guid="([^"]+)"', text).group(1)


def test_study_json_records_what_ran_and_each_search_its_plant_reading_and_gains(study):
    """Issue 23.3: the configuration record, the designed gains, the range bounds."""
    _, doc = study
    config = doc["config"]
    assert config["preset"] == "calibrated" and config["fmi"] == "FMI 2.0" and config["version"]
    assert {f["identifier"]: f["guid"] for f in config["fmus"]} == {
        n: guid(n) for n in ["ScenarioSignals", "LqRviController", "AeroPendulum"]}
    for plant, master in [("linear", "gauss-seidel"), ("rig-like", "jacobi")]:
        for form in FORMS:
            s = doc["plants"][plant]["readings"][form]["lqrvi_eq40"]
            assert s["tuned_on"]["plant_model"] == plant and s["tuned_on"]["reading"] == form
            assert s["tuned_on"]["master"] == master
            g = s["designed_gains"]
            assert g["riccati_residual"] < 1e-9 and g["k_eps"] < 0, g
            assert isinstance(s["on_bound"], list)


@pytest.mark.parametrize("plant", ["linear", "rig-like"])
def test_a_tuned_pair_runs_as_the_study_tuned_it(study, plant, tmp_path):
    """Issue 23.3: `run --controller-params pairs/PLANT-READING.json` runs the tuned LQI against
    the tuned LQ-RVI without retyping a value; the gains the run's controllers report are the
    ones the pair file says the tuned Q and R design, and the run's record says "tuned"."""
    out, doc = study
    entry = doc["plants"][plant]["readings"]["recursive"]
    pair = json.loads((out / entry["pair"]).read_text())
    assert pair["best"] == entry["lqrvi_eq40"]["params"]
    assert set(pair["lqi"]) == {"q_th", "q_thd", "q_thdd", "q_eps", "R"}
    r = subprocess.run([str(ROOT / "target/release/fmu-build"), "run", "--controller-params", str(out / entry["pair"]),
                        "--plant-model", plant, "--scenario", "A", "--duration", "5", "--dist", str(DIST),
                        "--out", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "Riccati design from tuned Q and R" in r.stdout
    ran = json.loads((tmp_path / "metrics.json").read_text())["config"]
    for c in ["lqi", "lqrvi"]:
        for k in ["k_th", "k_thd", "k_thdd", "k_eps"]:
            assert abs(ran["gains"][c][k] - pair["designed_gains"][c][k]) < 1e-9, (c, k)
    assert ran["master"] == pair["tuned_on"]["master"]


def test_the_smooth_reference_and_the_suite_excite_the_rvi_terms(study):
    """Issue 25.1: each plant and reading tuned against tuned on the smooth reference and on
    A-F; the braking term never acts on the step (backward-difference reference derivatives)
    and does on the smooth reference, whose derivatives the controllers take as inputs."""
    out, doc = study
    md = (out / "study.md").read_text()
    assert "Trials that excite every term" in md
    k_max = doc["budget"]["trials"]["k_max"]
    for name, plant in doc["plants"].items():
        for f in FORMS:
            assert plant["readings"][f]["lqrvi_eq40"]["activity"]["brk_pct"] == 0.0, (name, f)
        for trial in ["smooth", "suite"]:
            t = plant["trials"][trial]
            assert t["lqi"]["trials"] == k_max and t["lqi"]["activity"] is None
            assert t["lqi"]["tuned_on"]["trial"] == ("experiment A, 40 s" if trial == "smooth" else
                                                    "experiments A to F, 60 s each, the cost the mean of the six")
            for f in FORMS:
                r = t["readings"][f]
                assert r["lqrvi"]["trials"] == k_max
                lqi = t["lqi"]["cost"]
                assert r["improvement_pct"] == pytest.approx(100 * (lqi - r["lqrvi"]["cost"]) / lqi)
                assert 0.0 <= r["lqrvi"]["activity"]["brk_pct"] <= 100.0
                assert 0.0 <= r["lqrvi"]["activity"]["m_below_0_99_pct"] <= 100.0
        smooth = plant["trials"]["smooth"]
        assert smooth["lqi"]["tuned_on"]["overrides"] == ["signals.prefilter_tau=0.5", "controller.reference_derivative=inputs"]
        # What brakes is Ka brk (Eq. 37): an optimum with Ka = 0 never brakes, and one that kept
        # a braking gain (Ka >= 0.1, so |brk| >= 1e-3 rad/s^2 counts) brakes on the smooth
        # reference (and never on the step, above).
        for f in FORMS:
            for r in [smooth["readings"][f]["lqrvi"], smooth["readings"][f]["rvi_only"]]:
                if r["params"]["Ka"] == 0.0:
                    assert r["activity"]["brk_pct"] == 0.0, (name, f)
        braking = [smooth["readings"][f]["lqrvi"] for f in FORMS if smooth["readings"][f]["lqrvi"]["params"]["Ka"] >= 0.1]
        assert braking, name
        assert all(r["activity"]["brk_pct"] > 0.0 for r in braking), name


def _batch(path, plan, jobs):
    path.write_text(json.dumps({"quick": plan["quick"], "jobs": jobs}))
    return path


def test_the_plan_run_in_two_batches_and_merged_is_the_local_study_byte_for_byte(study, tmp_path):
    """Issue 25.4: `--plan` writes the jobs, `--job` runs a batch anywhere, `--merge` assembles
    study.json in a fixed order: the same bytes as the local run (the fixture)."""
    out, _ = study
    fb = str(ROOT / "target/release/fmu-build")
    work = tmp_path / "work"
    subprocess.run([fb, "study", "--quick", "--plan", str(work)], check=True, capture_output=True)
    plan = json.loads((work / "plan.json").read_text())
    keys = [j["key"] for j in plan["jobs"]]
    assert len(keys) == len(set(keys)) == 75
    assert all(n in keys[:keys.index(j["key"])] for j in plan["jobs"] for n in j["needs"]), "needs come first"
    first = _batch(tmp_path / "b1.json", plan, [j for j in plan["jobs"] if not j["needs"]])
    second = _batch(tmp_path / "b2.json", plan, [j for j in plan["jobs"] if j["needs"]])
    run = lambda b: subprocess.run([fb, "study", "--job", str(b), "--results", str(work / "results"), "--dist", str(DIST)],
                                   capture_output=True, text=True, timeout=600)
    early = run(second)
    assert early.returncode != 0 and "which neither this batch nor the results hold" in early.stderr, early.stderr
    r = subprocess.run([fb, "study", "--merge", str(work), "--out", str(tmp_path / "early")], capture_output=True, text=True)
    assert r.returncode != 0 and "75 jobs have no result" in r.stderr, r.stderr
    for b in (first, second):
        r = run(b)
        assert r.returncode == 0, r.stderr
    assert len(list((work / "results").glob("*.json"))) == 75
    assert not list((work / "results").glob("*.part")), "results are written whole"
    merged = tmp_path / "merged"
    r = subprocess.run([fb, "study", "--merge", str(work), "--out", str(merged), "--dist", str(DIST)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert (merged / "study.json").read_bytes() == (out / "study.json").read_bytes()
    # A Monte Carlo sample rerun by hand through `fmu-build run` (the article's pair, the
    # sample's plant and sensor delay as --plant-set / --controller-set) gives the J_e the job
    # recorded: the drawn model error reaches the plant and the controller.
    chunk = json.loads((work / "results" / "robust.rig-like.0.json").read_text())["result"]
    sample = chunk["samples"][1]
    x = sample["sample"]
    plant_set = [f"{k}={x[k]!r}" for k in ["Kt", "J", "B", "K", "m_p", "tau_s"]] + [f"tau_c={0.6 * x['tau_s']!r}"]
    cmd = [fb, "run", "--scenario", "A", "--plant-model", "rig-like", "--duration", "40", "--dist", str(DIST),
           "--controller-set", f"sensor_delay={x['sensor_delay']}", "--out", str(tmp_path / "by-hand")]
    for v in plant_set:
        cmd += ["--plant-set", v]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    for law, key in [("lqi", "article/lqi"), ("lqrvi", "article/recursive")]:
        rows = list(csv.DictReader((tmp_path / "by-hand" / "A" / f"{law}.csv").open()))
        assert len(rows) == 20001
        j = sum(((math.degrees(float(w["theta_ref"]) - float(w["theta"]))) ** 2 + float(w["u"]) ** 2) * 0.002
                for w in rows[:-1])
        assert j == pytest.approx(sample["runs"][key]["J_e"], rel=1e-9), law
    # A batch whose results are there already runs nothing again.
    r = run(first)
    assert r.returncode == 0 and "ran 0 of the batch's 40 jobs" in r.stderr, r.stderr


def test_the_dask_driver_on_a_scheduler_and_two_workers_on_loopback_gives_the_local_study_json(study, tmp_path):
    """Issue 25.4: the example driver on a real dask scheduler and two worker processes
    started here on loopback (not a LocalCluster), each job a task: the same study.json."""
    import importlib.util
    import sys
    import time

    from dask.distributed import Client

    out, _ = study
    dask_cli = str(pathlib.Path(sys.executable).parent / "dask")
    sched_file = tmp_path / "scheduler.json"
    procs = [subprocess.Popen([dask_cli, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(sched_file)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        deadline = time.monotonic() + 60
        while not sched_file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        assert sched_file.exists(), "the scheduler did not start"
        procs.append(subprocess.Popen([dask_cli, "worker", "--scheduler-file", str(sched_file), "--nworkers", "2",
                                       "--nthreads", "1", "--no-dashboard", "--local-directory", str(tmp_path / "w")],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        spec = importlib.util.spec_from_file_location("dask_study", ROOT / "fmu-build" / "examples" / "dask_study.py")
        driver = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(driver)
        with Client(scheduler_file=str(sched_file), timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
            assert len(client.scheduler_info()["workers"]) == 2
            progress = tmp_path / "progress.txt"
            with progress.open("w") as p:
                driver.study(client, str(ROOT / "target/release/fmu-build"), DIST, tmp_path / "work",
                             tmp_path / "cluster", True, progress=p)
            workers = set(client.scheduler_info()["workers"])
        lines = progress.read_text().splitlines()
        assert len(lines) == 75 and lines[-1].startswith("[75/75]")
        assert {w for w in workers if any(f" on {w} " in line for line in lines)} == workers, "both workers ran jobs"
        assert (tmp_path / "cluster" / "study.json").read_bytes() == (out / "study.json").read_bytes()
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_every_optimum_on_a_range_end_is_listed_with_its_reason(study):
    """Issue 25.2: R is no axis (the gains depend on Q / R only) and every remaining bound hit
    is listed, with a reason where the end is no choice of ours (a term off, a state unweighed)."""
    out, doc = study
    searches = []

    def walk(v):
        if isinstance(v, dict):
            if "on_bound" in v and "vector" in v:
                searches.append(v)
            for x in v.values():
                walk(x)
    walk(doc["plants"])
    # The main comparison's searches (the sweep's are only in their results).
    assert all(s["params"]["R"] == 0.1 for s in searches), "R held at Section 4's 0.1"
    assert all("R" not in s["on_bound"] for s in searches)
    hits = doc["bounds_hit"]
    main = [h for h in hits if not h["search"].startswith("sweep/")]
    assert len(main) == sum(len(s["on_bound"]) for s in searches)
    for h in hits:
        assert h["end"] in ("lower", "upper")
        if h["reason"] is not None:
            assert h["end"] == "lower" and (h["parameter"].startswith("q_") or h["parameter"] in ("Ka", "alpha_max", "delta_max"))
    assert doc["ranges"]["q"] == [1e-7, 1e5] and doc["ranges"]["R"] == 0.1
    assert "Optima on a range's end" in (out / "study.md").read_text()


def test_the_robustness_monte_carlo_and_the_sensor_sweeps_are_reported(study):
    """Issue 25.3: every contender's spread over the Monte Carlo is ordered and counted, the
    shares are percentages of the samples, and the sweeps' improvements follow from their J_e;
    the report and the figures carry them."""
    out, doc = study
    rob = doc["robustness"]
    assert rob["samples"] == 4 and rob["seed"] == 20250003
    for name, plant in rob["plants"].items():
        assert plant["samples"] == 4, name
        for source in ["tuned", "article"]:
            for law in ["lqi"] + FORMS:
                c = plant["controllers"][source][law]
                j = c["J_e"]
                assert j["n"] == round(4 * (1 - c["unstable_pct"] / 100)), (name, source, law)
                if j["n"]:
                    order = [j[k] for k in ["best", "p5", "q1", "median", "q3", "p95", "worst"]]
                    assert order == sorted(order), (name, source, law, order)
                for share in ["unstable_pct", "unsettled_pct", "saturated_pct"]:
                    assert c[share] in [0.0, 25.0, 50.0, 75.0, 100.0]
                assert c["unsettled_pct"] >= c["unstable_pct"]
                if law != "lqi":
                    lqi = plant["controllers"][source]["lqi"]["J_e"]["worst"]
                    if lqi is not None and j["worst"] is not None:
                        assert c["worst_J_e_improvement_pct"] == pytest.approx(100 * (lqi - j["worst"]) / lqi)
    sweeps = doc["sensors"]["sweeps"]
    assert set(sweeps) == {"encoder_cpr", "sensor_delay", "v_db"}
    for what, w in sweeps.items():
        for source in ["tuned", "article"]:
            lqi = w["J_e"][source]["lqi"]
            for f in FORMS:
                for i, imp in enumerate(w["improvement_pct"][source][f]):
                    rvi = w["J_e"][source][f][i]
                    if lqi[i] is None or rvi is None:
                        assert imp is None
                    else:
                        assert imp == pytest.approx(100 * (lqi[i] - rvi) / lqi[i])
    md = (out / "study.md").read_text()
    assert "## Robustness" in md and "## Sensors" in md
    assert "Does the RVI improve the worst case under model error?" in md and "no verdict (quick study)" in md
    for png in ["robustness.png", "sensors.png"]:
        assert (out / png).stat().st_size > 20_000 and f"]({png})" in md


def test_the_readme_and_the_book_carry_the_committed_full_study():
    """Issue 25.6 (34.7: the tables in the book, the README a sentence and a link): the committed
    full study's tables and summary are the book's, each a copy of a file the study generated
    (docs/book/src/study/), and it is a full run."""
    committed = ROOT / "docs" / "book" / "src" / "study"
    doc = json.loads((committed / "study.json").read_text())
    assert doc["quick"] is False and doc["robustness"]["samples"] >= 500
    assert all(p["samples"] == doc["robustness"]["samples"] for p in doc["robustness"]["plants"].values())
    tables = (committed / "study-tables.md").read_text()
    readme = (ROOT / "README.md").read_text()
    assert "<!-- study-tables -->" not in readme and "](docs/book/src/study.md#the-committed-full-study)" in readme
    chapter = (ROOT / "docs" / "book" / "src" / "study.md").read_text()
    block = chapter.split("<!-- study-tables -->\n")[1].split("<!-- /study-tables -->")[0]
    assert block.strip() == tables.strip()
    summary = (committed / "study-readme.md").read_text()
    book = chapter.split("<!-- study -->\n")[1]
    assert summary.strip() in book
    for sentence in doc["conclusion"]:
        assert sentence["text"] in summary
    for png in ["study.png", "robustness.png", "sensors.png"]:
        assert (committed / png).stat().st_size > 20_000 and f"](study/{png})" in book
