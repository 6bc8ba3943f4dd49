"""`fmu-build study --quick` (issues 14, 25, 36): the files, the structure of study.json, every
claim's numbers and verdict words, and numbers checked independently of the study's code: one
margin's interval recomputed from the replicate costs it records (Student's t from the
tables), one ablation rerun through `fmu-build run` and its J_e summed from the CSV, the
LQ-RVI with its RVI terms off giving exactly its LQI replicate's J_e, a Monte Carlo sample
rerun by hand, and the plan run in batches and on dask giving the same bytes."""

import csv
import json
import math
import pathlib
import subprocess

import pytest

from conftest import DIST, ROOT

FB = str(ROOT / "target/release/fmu-build")
CONTENDERS = ["lqi", "lqi_aw", "recursive", "output_modulation", "increment"]
FORMS = ["recursive", "output_modulation", "increment"]
CASES = ["step", "step_net", "smooth"]
# Student's t_{0.975, df} from the tables (not the study's code).
T975 = {1: 12.7062, 2: 4.30265, 3: 3.18245, 4: 2.77645, 5: 2.57058}
JOBS = 89


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("out") / "study"
    r = subprocess.run([FB, "study", "--quick", "--dist", str(DIST), "--out", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    return out, json.loads((out / "study.json").read_text())


def j_e(rows):
    """Eq. 40 by the rectangle rule over every sample but the last, e in deg, u in V."""
    return sum((math.degrees(float(w["theta_ref"]) - float(w["theta"]))) ** 2 + float(w["u"]) ** 2
               for w in rows[:-1]) * 0.002


def test_the_study_writes_its_files_and_every_case_with_equal_replicates(study):
    out, doc = study
    for png in ["study.png", "robustness.png", "sensors.png"]:
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    md = (out / "study.md").read_text()
    assert "each tuned by replicated searches" in md and "study.png" in md
    assert set(doc["plants"]) == {"linear", "rig-like"}
    n, k_max = doc["budget"]["replicates"], doc["budget"]["main"]["k_max"]
    for plant in doc["plants"].values():
        assert set(plant["cases"]) == set(CASES)
        for case in plant["cases"].values():
            assert set(case["contenders"]) == set(CONTENDERS)
            for c, v in case["contenders"].items():
                reps = v["replicates"]
                assert [r["replicate"] for r in reps] == list(range(n))
                # Equal searches: every replicate spent exactly the budget.
                assert all(r["trials"] == k_max for r in reps), (c, [r["trials"] for r in reps])
                assert v["cost"]["min"] == min(r["cost"] for r in reps)
                assert v["best"]["cost"] == v["cost"]["min"]
                assert reps[0]["tuned_on"]["master"] == "jacobi"
            # Replicates are independent searches: their optima differ somewhere.
    costs = [r["cost"] for p in doc["plants"].values() for c in p["cases"].values()
             for r in c["contenders"]["lqi"]["replicates"]]
    assert len(set(costs)) > len(costs) // 2


def test_one_margin_interval_recomputed_from_the_replicates_it_records(study):
    """vs_lqi_pct of the rig-like plant's LQI-AW on the step: 100 (mean_l - mean_c) / mean_l
    with half-width t_{0.975, n-1} sqrt(s_l^2/n + s_c^2/n) (scaled the same way), from the
    replicate costs study.json records; and the claim quotes it."""
    _, doc = study
    case = doc["plants"]["rig-like"]["cases"]["step"]
    lqi = [r["cost"] for r in case["contenders"]["lqi"]["replicates"]]
    aw = [r["cost"] for r in case["contenders"]["lqi_aw"]["replicates"]]
    n = len(lqi)

    def mean_sd(v):
        m = sum(v) / len(v)
        return m, math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))

    (ml, sl), (mc, sc) = mean_sd(lqi), mean_sd(aw)
    half = T975[n - 1] * math.sqrt(sl ** 2 / n + sc ** 2 / n)
    want = [100 * (ml - mc) / ml, 100 * (ml - mc - half) / ml, 100 * (ml - mc + half) / ml]
    got = case["vs_lqi_pct"]["lqi_aw"]
    assert got["value"] == pytest.approx(want[0], rel=1e-9, abs=1e-12)
    assert got["ci95"] == pytest.approx(want[1:], rel=1e-5, abs=1e-9)
    verdict = "better" if want[1] > 0 else "worse" if want[2] < 0 else "tie"
    assert got["verdict"] == verdict
    claim = next(c for c in doc["conclusion"] if c["id"] == "margins:rig-like:step")
    assert f"{want[0]:.4g} % [{want[1]:.4g}, {want[2]:.4g}]" in claim["text"], claim["text"]


def test_one_ablation_rerun_through_fmu_build_run(study, tmp_path):
    """The linear plant's increment optimum of the step, replicate 0, with its modulator off
    (alpha_max = 0) at the same Q: `fmu-build run` with the recorded parameters (Jacobi, as
    the study's trials) gives the recorded J_e, summed here from the CSV; so does the optimum
    itself; and the effect's interval is the t interval of the per-replicate effects."""
    _, doc = study
    v = doc["plants"]["linear"]["cases"]["step"]["contenders"]["increment"]
    rep = v["replicates"][0]

    def run(params, name):
        cmd = [FB, "run", "--scenario", "A", "--controller", "lqrvi", "--rvi-form", "increment", "--master", "jacobi",
               "--duration", "40", "--dist", str(DIST), "--out", str(tmp_path / name),
               "--controller-set", "gain_source=riccati", "--controller-set", f"Kt={7.14 * 0.029!r}"]
        for k, x in params.items():
            cmd += ["--controller-set", f"{k}={x!r}"]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        return j_e(list(csv.DictReader((tmp_path / name / "A" / "lqrvi.csv").open())))

    assert run(rep["params"], "optimum") == pytest.approx(rep["cost"], rel=1e-9)
    off = dict(rep["params"], alpha_max=0.0)
    assert rep["ablation"]["modulator_off"]["params"][6] == 0.0
    assert run(off, "off") == pytest.approx(rep["ablation"]["modulator_off"]["cost"], rel=1e-9)
    effects = [100 * (r["ablation"]["modulator_off"]["cost"] - r["cost"]) / r["cost"] for r in v["replicates"]]
    e = v["effects"]["modulator_off"]
    assert e["effects_pct"] == pytest.approx(effects, rel=1e-12, abs=1e-12)
    m = sum(effects) / len(effects)
    sd = math.sqrt(sum((x - m) ** 2 for x in effects) / (len(effects) - 1))
    half = T975[len(effects) - 1] * sd / math.sqrt(len(effects))
    assert e["mean_pct"]["value"] == pytest.approx(m, abs=1e-12)
    assert e["mean_pct"]["ci95"] == pytest.approx([m - half, m + half], rel=1e-5, abs=1e-9)


def test_lq_rvi_with_its_rvi_terms_off_is_exactly_its_lqi_replicate(study):
    """Every LQ-RVI replicate evaluated its LQI replicate's optimum with Ka = alpha_max =
    delta_max = 0: the same J_e to the last bit, so its tuned cost is at most the LQI's."""
    _, doc = study
    for plant in doc["plants"].values():
        for case in plant["cases"].values():
            lqi = case["contenders"]["lqi"]["replicates"]
            for f in FORMS:
                for r, l in zip(case["contenders"][f]["replicates"], lqi):
                    given, on = r["given"]
                    assert given["params"][5:] == [0.0, 0.0, 0.0] and on["params"][:5] == given["params"][:5]
                    assert given["params"][:5] == l["vector"][:5]
                    assert given["cost"] == l["cost"]
                    assert r["cost"] <= l["cost"]
                    assert r["ablation"]["rvi_off"]["params"][5:] == [0.0, 0.0, 0.0]


def test_every_claim_quotes_its_numbers_and_no_verdict_in_a_quick_study(study):
    out, doc = study
    claims = doc["conclusion"]
    assert claims and claims[-1]["id"] == "verdict" and claims[-1]["text"].startswith("No verdict: this is the quick study")
    md = (out / "study.md").read_text()
    for c in claims:
        assert c["text"] in md
        for word in ["Verdict", " lower [", " higher [", "a tie", "off costs ", "off saves ", ": lower", ": higher"]:
            assert word not in c["text"], (c["id"], word)
        for name, x in c["numbers"].items():
            if x is not None and math.isfinite(x):
                assert f"{abs(x):.4g}" in c["text"], (c["id"], name, x, c["text"])


def test_the_stability_margins_of_every_tuned_design_are_recorded(study):
    _, doc = study
    for name, plant in doc["plants"].items():
        for case in plant["cases"].values():
            for v in case["contenders"].values():
                for r in v["replicates"]:
                    m = r["margins"]
                    assert m["stable"] == (m["spectral_radius"] < 1.0), (name, m)
                    if m["stable"]:
                        assert m["delay_ms"] > 0, (name, m)
                    assert m["gain_up_db"] is None or m["gain_up_db"] > 0, m
                    assert m["gain_down_db"] is None or m["gain_down_db"] < 0, m


@pytest.mark.parametrize("plant", ["linear", "rig-like"])
def test_a_tuned_pair_runs_as_the_study_tuned_it(study, plant, tmp_path):
    """Issue 23.3: `run --controller-params pairs/PLANT-READING.json` runs the best tuned LQI
    against the best tuned LQ-RVI without retyping a value; the gains the run's controllers
    report are the ones the pair file says the tuned Q and R design, and it runs on the master
    the pair was tuned on."""
    out, doc = study
    pair = json.loads((out / doc["plants"][plant]["pairs"]["recursive"]).read_text())
    step = doc["plants"][plant]["cases"]["step"]["contenders"]
    assert pair["best"] == step["recursive"]["best"]["params"]
    assert set(pair["lqi"]) == {"q_th", "q_thd", "q_thdd", "q_eps", "R"}
    r = subprocess.run([FB, "run", "--controller-params", str(out / doc["plants"][plant]["pairs"]["recursive"]),
                        "--plant-model", plant, "--master", pair["tuned_on"]["master"], "--scenario", "A",
                        "--duration", "5", "--dist", str(DIST), "--out", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "Riccati design from tuned Q and R" in r.stdout
    ran = json.loads((tmp_path / "metrics.json").read_text())["config"]
    for c in ["lqi", "lqrvi"]:
        for k in ["k_th", "k_thd", "k_thdd", "k_eps"]:
            assert abs(ran["gains"][c][k] - pair["designed_gains"][c][k]) < 1e-9, (c, k)
    assert ran["master"] == pair["tuned_on"]["master"]


def test_braking_is_measured_where_it_can_act_and_every_bound_says_what_lies_beyond(study):
    """Issue 36.5 and 36.3: the step never brakes (every step optimum's brk share is 0); the
    smooth references are run with the braking term on and off; every optimum on an axis's
    end that may bind has the cost beyond it measured."""
    _, doc = study
    for plant in doc["plants"].values():
        for case in ["step", "step_net"]:
            for f in FORMS:
                for r in plant["cases"][case]["contenders"][f]["replicates"]:
                    assert r["optimum"]["measures"]["brk_pct"] == 0.0
        smooth = [r for r in plant["references"] if r["kind"] == "smooth"]
        assert smooth and all(set(r["designs"]) == set(FORMS) for r in smooth)
        assert all("braking_off" in d["ablation"] for r in smooth for d in r["designs"].values())
        for case in plant["cases"].values():
            for h in case["bounds_hit"]:
                assert h["end"] in ("lower", "upper")
                if h["reason"] is None or not h["parameter"].startswith("q_"):
                    assert h["beyond"]["cost"] > 0, h


def test_the_robustness_is_paired_and_counts_unstable_samples(study):
    """Issue 36.4: per sample J / J_lqi - 1 with intervals, the sign test and CVaR, the unstable
    samples in the comparison; the shares are of the samples."""
    out, doc = study
    rob = doc["robustness"]
    assert rob["samples"] == 4 and rob["seed"] == 20250003
    for name, plant in rob["plants"].items():
        for source in ["tuned", "article"]:
            for law in CONTENDERS:
                c = plant["controllers"][source][law]
                assert c["J_e"]["n"] == round(4 * (1 - c["unstable_pct"] / 100)), (name, source, law)
                assert c["unsettled_pct"] >= c["unstable_pct"]
                if law == "lqi":
                    continue
                v = c["vs_lqi"]
                assert v["samples"] == 4
                shares = v["better_pct"] + v["worse_pct"] + v["both_unstable_pct"]
                assert shares <= 100.0 + 1e-9
                lo, hi = v["ratio_median_pct"]["ci95"]
                med = v["ratio_median_pct"]["value"]
                # An end at infinity (an unstable run among the draws) is null.
                assert med is None or ((lo is None or lo <= med) and (hi is None or med <= hi))
                assert "verdict" not in v["ratio_median_pct"]
                assert 0.0 < v["sign_test_p"] <= 1.0
    md = (out / "study.md").read_text()
    assert "## Robustness" in md and "## Sensors" in md and "sign test p" in md


def _batch(path, plan, jobs):
    path.write_text(json.dumps({"quick": plan["quick"], "jobs": jobs}))
    return path


def test_the_plan_run_in_two_batches_and_merged_is_the_local_study_byte_for_byte(study, tmp_path):
    """Issue 25.4: `--plan` writes the jobs, `--job` runs a batch anywhere, `--merge` assembles
    study.json in a fixed order: the same bytes as the local run (the fixture)."""
    out, _ = study
    work = tmp_path / "work"
    subprocess.run([FB, "study", "--quick", "--plan", str(work)], check=True, capture_output=True)
    plan = json.loads((work / "plan.json").read_text())
    keys = [j["key"] for j in plan["jobs"]]
    assert len(keys) == len(set(keys)) == JOBS
    assert all(n in keys[:keys.index(j["key"])] for j in plan["jobs"] for n in j["needs"]), "needs come first"
    first = _batch(tmp_path / "b1.json", plan, [j for j in plan["jobs"] if not j["needs"]])
    second = _batch(tmp_path / "b2.json", plan, [j for j in plan["jobs"] if j["needs"]])
    run = lambda b: subprocess.run([FB, "study", "--job", str(b), "--results", str(work / "results"), "--dist", str(DIST)],
                                   capture_output=True, text=True, timeout=600)
    early = run(second)
    assert early.returncode != 0 and "which neither this batch nor the results hold" in early.stderr, early.stderr
    r = subprocess.run([FB, "study", "--merge", str(work), "--out", str(tmp_path / "early")], capture_output=True, text=True)
    assert r.returncode != 0 and f"{JOBS} jobs have no result" in r.stderr, r.stderr
    for b in (first, second):
        r = run(b)
        assert r.returncode == 0, r.stderr
    assert len(list((work / "results").glob("*.json"))) == JOBS
    assert not list((work / "results").glob("*.part")), "results are written whole"
    merged = tmp_path / "merged"
    r = subprocess.run([FB, "study", "--merge", str(work), "--out", str(merged), "--dist", str(DIST)],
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
    cmd = [FB, "run", "--scenario", "A", "--plant-model", "rig-like", "--duration", "40", "--dist", str(DIST),
           "--controller-set", f"sensor_delay={x['sensor_delay']}", "--out", str(tmp_path / "by-hand")]
    for v in plant_set:
        cmd += ["--plant-set", v]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    for law, key in [("lqi", "article/lqi"), ("lqrvi", "article/recursive")]:
        rows = list(csv.DictReader((tmp_path / "by-hand" / "A" / f"{law}.csv").open()))
        assert len(rows) == 20001
        assert j_e(rows) == pytest.approx(sample["runs"][key]["J_e"], rel=1e-9), law
    # A batch whose results are there already runs nothing again.
    r = run(first)
    n_first = len([j for j in plan["jobs"] if not j["needs"]])
    assert r.returncode == 0 and f"ran 0 of the batch's {n_first} jobs" in r.stderr, r.stderr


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
                driver.study(client, FB, DIST, tmp_path / "work", tmp_path / "cluster", True, progress=p)
            workers = set(client.scheduler_info()["workers"])
        lines = progress.read_text().splitlines()
        assert len(lines) == JOBS and lines[-1].startswith(f"[{JOBS}/{JOBS}]")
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


def test_the_main_commands_report_quotes_the_studys_verdict(study):
    """Issue 14.5: out/report.md links the study's conclusion when out/study has one."""
    out, doc = study
    r = subprocess.run([FB, "run", "--scenario", "A", "--controller", "lqi", "--duration", "5", "--dist", str(DIST),
                        "--out", str(out.parent)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    report = (out.parent / "report.md").read_text()
    assert "[study/study.md](study/study.md)" in report
    assert doc["conclusion"][-1]["text"] in report


def guid(name):
    import re
    text = (ROOT / "modelDescription" / f"{name}.xml").read_text()
    return re.search(r'guid="([^"]+)"', text).group(1)


def test_study_json_records_what_ran(study):
    _, doc = study
    config = doc["config"]
    assert config["preset"] == "calibrated" and config["fmi"] == "FMI 2.0" and config["master"] == "jacobi"
    assert {f["identifier"]: f["guid"] for f in config["fmus"]} == {
        n: guid(n) for n in ["ScenarioSignals", "LqRviController", "AeroPendulum"]}
    for plant in ["linear", "rig-like"]:
        for form in FORMS:
            s = doc["plants"][plant]["cases"]["step"]["contenders"][form]["replicates"][0]
            assert s["tuned_on"]["plant_model"] == plant and s["tuned_on"]["reading"] == form
            g = s["designed_gains"]
            assert g["riccati_residual"] < 1e-9 and g["k_eps"] < 0, g
    smooth = doc["plants"]["linear"]["cases"]["smooth"]["contenders"]["lqi"]["replicates"][0]
    assert smooth["tuned_on"]["overrides"] == ["signals.prefilter_tau=0.5", "controller.reference_derivative=inputs"]
    # The sweeps record their tuned parameters.
    for level in doc["sweep"]["levels"]:
        for v in level["contenders"].values():
            assert all(set(r["params"]) >= {"q_th", "q_eps", "Ka", "alpha_max"} for r in v["replicates"])


def test_the_book_carries_the_committed_full_study():
    """Issue 25.6 (34.7: the tables in the book, the README a sentence and a link): the committed
    full study's tables and summary are the book's, each a copy of a file the study generated
    (docs/book/src/study/), and it is a full run."""
    committed = ROOT / "docs" / "book" / "src" / "study"
    doc = json.loads((committed / "study.json").read_text())
    assert doc["quick"] is False and doc["robustness"]["samples"] >= 500 and doc["budget"]["replicates"] >= 5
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
    # The tuned pairs study.json points at are committed beside it, and `run` takes them.
    for plant in doc["plants"].values():
        for path in plant["pairs"].values():
            pair = json.loads((committed / path).read_text())
            assert pair["tuned_on"]["trial"].startswith("experiment A")


def test_redraw_gives_the_studys_own_figures_from_its_study_json(study, tmp_path):
    """`study --redraw study.json` draws the figures of a study without running it: the same
    bytes as the study drew (how the committed figures follow a change of the figures' code)."""
    out, _ = study
    r = subprocess.run([FB, "study", "--redraw", str(out / "study.json"), "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    for png in ["study.png", "robustness.png", "sensors.png"]:
        assert (tmp_path / png).read_bytes() == (out / png).read_bytes(), png
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robustness.png", "sensors.png", "study.png"]
