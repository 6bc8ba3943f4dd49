"""Issue 34.2: every sentence of report.md that explains or judges a result is a claim whose
predicate holds on the run's own record. This test runs a matrix of `fmu-build run` calls
(every reading, both plant models, the rig emulator, overrides that remove or add each
nonlinearity, Kt overrides, single scenarios, short durations, a tuned file), each from a
directory other than the checkout, and recomputes every claim's predicate here, from
metrics.json and the CSVs alone (not from the code that wrote them): a claim is written if
and only if its predicate holds, and the numbers it quotes are the files' numbers."""

import json
import math
import pathlib
import subprocess

import numpy as np
import pytest

from conftest import ROOT

RUNNER = ROOT / "target" / "release" / "fmu-build"
KT_TABLE1, KT_CAL, GRAVITY = 0.029, 0.20706, 9.81
K_PUB = np.array([9.57, 3.26, 1.08, -11.24])
TABLE1 = {"J": 0.058, "B": 0.041, "K": 0.320, "Rm": 3.0, "Lm": 0.06}


def g4(x):
    return f"{x:.4g}"


def run(cwd, *args, ok=True):
    """`fmu-build run` from `cwd` (a folder outside the checkout) into the relative folder out/,
    with the FMUs found where the tool was built (no --dist)."""
    cwd.mkdir(parents=True, exist_ok=True)
    r = subprocess.run([str(RUNNER), "run", "--out", "out", *args], cwd=cwd, capture_output=True, text=True,
                       timeout=300)
    if ok:
        assert r.returncode == 0, r.stderr
    return r


class Record:
    """One run's files, as a reader finds them."""

    def __init__(self, out):
        self.out = out
        self.metrics = json.loads((out / "metrics.json").read_text())
        self.report = (out / "report.md").read_text()
        self.config = self.metrics["config"]
        self.claims = {c["id"]: c for c in self.metrics["claims"]}
        self.runs = [(s, c) for s in "ABCDEF" if s in self.metrics for c in ("lqi", "lqrvi") if c in self.metrics[s]]
        self._csv = {}

    def csv(self, s, c):
        if (s, c) not in self._csv:
            p = self.out / s / f"{c}.csv"
            self._csv[(s, c)] = np.genfromtxt(p, delimiter=",", names=True)
        return self._csv[(s, c)]

    def rb(self, s, c, part):
        return self.metrics[s][c]["read_back"][part]


def rise(d):
    r, th, m, t = d["theta_ref"], d["theta"], d["m"], d["t"]
    inside = np.nonzero(np.abs(r - th) <= 0.1 * abs(r[0]))[0]
    end = inside[0] if len(inside) else len(t)
    n = max(end, 1)
    w = m[:n]
    return {"t": t[end] if len(inside) else t[-1], "reached": len(inside) > 0, "mean": w.mean(), "min": w.min(),
            "below": 100.0 * np.count_nonzero(w < 0.99) / len(w), "product": float(np.prod(w))}


def at(d, col, t):
    i = int(np.searchsorted(d["t"], t - 1e-9))
    return d[col][min(i, len(d) - 1)]


def missed(rec, s):
    """The events of scenario s that the run did not reach, from its signals' read-back."""
    sig = rec.rb(s, rec.runs[[x for x, _ in rec.runs].index(s)][1], "signals")
    d = rec.config["duration_s"]
    times = {"D": [sig["t_pulse1"], sig["t_pulse2"]], "E": [sig["t_payload"]], "F": [sig["t_step2"]]}.get(s, [])
    return [t for t in times if t >= d]


def link_text(d, period):
    """The link claim's check, from the rig run's diagnostic columns: the counters at the last
    row (the rig's wrapping one summed mod 256), the round trip's percentiles on 10 us bins,
    and the stated thresholds (lost telemetry 1 %, CRC 0.5 %, rig rx 0.5 %, stale and late
    steps 1 %, p99 10 ms)."""
    steps = len(d) - 1
    frames = round(steps * 0.002 / period)
    rx = float(np.sum(np.mod(np.diff(d["rig_rx_errors"]), 256)))
    rtt = d["rtt"][np.isfinite(d["rtt"]) & (d["rtt"] > 0)]
    bins = np.minimum((rtt / 10e-6).astype(int), 10_000)
    hist = np.bincount(bins, minlength=10_001)
    cum = np.cumsum(hist)

    def pct(q):
        want = max(math.ceil(q * len(rtt)), 1)
        return (int(np.searchsorted(cum, want)) + 0.5) * 10e-6
    last = {k: d[k][-1] for k in ("lost_telemetry", "crc_errors", "stale_steps", "late_steps")}
    share = lambda n, of: 100.0 * n / of if of > 0 else 0.0  # noqa: E731
    degraded = (share(last["lost_telemetry"], frames) > 1.0 or share(last["crc_errors"], frames) > 0.5
                or share(rx, steps) > 0.5 or share(last["stale_steps"], steps) > 1.0
                or share(last["late_steps"], steps) > 1.0 or pct(0.99) > 0.010)

    def check(t):
        assert (" was degraded (" in t) == degraded and (" was good" in t) == (not degraded), t
        assert f"lost telemetry {last['lost_telemetry']:g} of {frames:g} frames" in t, t
        assert f"stale steps {last['stale_steps']:g} of {steps}" in t, t
        assert f"round trip p50 {pct(0.5) * 1e3:.2f} ms, p99 {pct(0.99) * 1e3:.2f} ms" in t, t
    return check


def expected(rec, args):
    """Every claim id whose predicate holds on this record, with a check of its text."""
    cfg, out = rec.config, {}
    model = cfg["plant"] == "model"
    s0, c0 = rec.runs[0]
    plant, ctrl = rec.rb(s0, c0, "plant"), rec.rb(s0, c0, "controller")
    ran = {c for _, c in rec.runs}
    if model:
        def plant_text(t):
            for name, unit, word in [("tau_c", "N m", "Coulomb friction"), ("tau_s", "N m", "stiction"),
                                     ("v_db", "V", "dead zone")]:
                v = plant[name]
                assert (f"{name} = {g4(v)} {unit}" in t) if v > 0 else (f"no {word}" in t), (name, t)
            assert ("sin gravity" in t) == (plant["gravity"] == "sin"), t
        out["plant"] = plant_text
    else:
        out["rig"] = lambda t: "The plant is the rig through RigAdapter.fmu" in t
        for s, c in rec.runs:
            d = rec.csv(s, c)
            out[f"link:{s}/{c}"] = link_text(d, rec.rb(s, c, "plant")["telemetry_period_us"] * 1e-6)
            # The two models beside the rig: which is closer (RMS over every row), and where the
            # rig's E_ss (the rows but the last) is a model's within 10 %.
            lin = math.degrees(np.sqrt(np.mean((d["theta"] - d["theta_model"]) ** 2)))
            rl = math.degrees(np.sqrt(np.mean((d["theta"] - d["theta_model_rig_like"]) ** 2)))
            tie = abs(lin - rl) / max(lin, rl) <= 0.1
            near = "rig-like" if rl < lin else "linear"
            out[f"model_fit:{s}/{c}"] = (lambda t, tie=tie, near=near, lin=lin, rl=rl:
                                         (f"as close to the rig-like model as to the linear one" in t) if tie
                                         else f"closer to the {near} model" in t)
            e = lambda col: math.degrees(np.sqrt(np.mean((d["theta_ref"][:-1] - d[col][:-1]) ** 2)))  # noqa: E731
            ess = e("theta")
            for mname, col in [("linear", "theta_model"), ("rig-like", "theta_model_rig_like")]:
                if abs(e(col) - ess) <= 0.1 * abs(ess):
                    out[f"same_on_model:{s}/{c}:{mname}"] = (lambda t, ess=ess, m=e(col):
                                                             f"E_ss {ess:.2f} deg on the rig, {m:.2f} deg" in t)

    def sensor_text(t):
        cpr = ctrl["encoder_cpr"]
        assert (f"{g4(cpr)}-count" in t) if cpr > 0 else ("no encoder quantisation" in t), t
        assert {"dirty": "dirty derivative", "backward": "backward differences", "inputs": "from the plant's outputs"}[
            ctrl["derivative_source"]] in t
        assert ("no sensor delay" in t) == (ctrl["sensor_delay"] == 0), t
    out["sensor"] = sensor_text
    if cfg["master"] != "gauss-seidel":
        out["master"] = lambda t: f"The master, {cfg['master']}, steps every FMU" in t
    if model:
        holds = []
        for s, c in rec.runs:
            p, k = rec.rb(s, c, "plant"), rec.rb(s, c, "controller")
            r = np.abs(rec.csv(s, c)["theta_ref"]).max()
            g = math.sin(r) if p["gravity"] == "sin" else r
            holds.append(((p["K"] + p["m_p"] * GRAVITY * p["l_p"]) * g * p["Rm"] / p["Kt"], r, p["Kt"], k["u_max"], s))
        u_hold, r, kt, u_max, s = max(holds, key=lambda h: h[0])

        def actuator_text(t, u_hold=u_hold, r=r, kt=kt, u_max=u_max, s=s):
            assert f"In {s}, holding {g4(math.degrees(r))} deg takes u = {g4(u_hold)} V" in t, t
            assert f"{g4(kt / KT_TABLE1)}x Table 1's" in t
            assert ("cannot reach" in t) == (u_hold > u_max), t
        out["actuator"] = actuator_text
        if abs(kt - KT_CAL) <= 1e-12:
            out["calibrated"] = lambda t: "34.67 V" in t
    # Gains: one claim per group of laws with the same reported gains and design.
    groups = []
    for c in [c for c in ("lqi", "lqrvi") if c in ran]:
        s = next(x for x, y in rec.runs if y == c)
        key = (json.dumps(cfg["gains"][c], sort_keys=True),
               json.dumps({k: rec.rb(s, c, "controller")[k] for k in
                           ["gain_source", "k_th", "k_thd", "k_thdd", "k_eps", "q_th", "q_thd", "q_thdd", "q_eps", "R",
                            "Kt"]}, sort_keys=True))
        for gr in groups:
            if gr[0] == key:
                gr[1].append(c)
                break
        else:
            groups.append((key, [c]))
    for key, members in groups:
        c = members[0]
        s = next(x for x, y in rec.runs if y == c)
        k = np.array([cfg["gains"][c][n] for n in ("k_th", "k_thd", "k_thdd", "k_eps")])
        src = rec.rb(s, c, "controller")["gain_source"]

        def gains_text(t, k=k, src=src):
            if src == "riccati":
                assert "designed by the Riccati equation" in t, t
            elif np.allclose(K_PUB / (K_PUB[0] / k[0]), k, rtol=1e-9, atol=0):
                assert f"divided by {g4(K_PUB[0] / k[0])}" in t, t
            else:
                assert "explicit and not the published ones" in t, t
        out["gains:" + ",".join(members)] = gains_text
    user = [o for o in cfg["overrides"] if "(tuned)" not in o and "(from the tuned file)" not in o]
    graded = (cfg["duration_s"] == 60 and not user and cfg["tuned_from"] is None
              and (cfg["plant"] == "rig" or cfg["plant_model"] == "linear")
              and all(v.startswith("the ") for v in cfg["gain_sources"].values()))
    assert cfg["graded_against_the_article"] == graded
    if graded:
        out["graded"] = lambda t: "graded against Table 2" in t
    else:
        out["not_graded"] = lambda t: "not graded against it" in t
    if cfg["tuned_from"]:
        out["tuned"] = lambda t: ("untuned LQI" in t) == (not cfg["tuned_from"]["lqi_tuned"])
    if "lqrvi" in ran:
        out["reading"] = lambda t: f"the LQ-RVI ran the {cfg['reading']} reading" in t
        if model and plant["tau_s"] == 0:
            out["stiction"] = lambda t: "(tau_s = 0)" in t
        sr = next(s for s, c in rec.runs if c == "lqrvi")
        d = rec.csv(sr, "lqrvi")
        ri = rise(d)
        if ri["min"] < 0.99:
            eps_rvi = math.degrees(at(d, "eps", ri["t"]))
            lqi = (sr, "lqi") in rec.runs
            eps_lqi = math.degrees(at(rec.csv(sr, "lqi"), "eps", ri["t"])) if lqi else None

            def rise_text(t, ri=ri, eps_rvi=eps_rvi, eps_lqi=eps_lqi, sr=sr):
                assert f"In {sr}, LQ-RVI's modulator m was below 0.99 on {ri['below']:.1f} %" in t, t
                assert f"lowest {ri['min']:.2f}, mean {ri['mean']:.3f}" in t, t
                assert (f"t = 0 to {ri['t']:.2f} s" in t) == ri["reached"], t
                if cfg["reading"] == "recursive":
                    assert f"the product of m over the rise is {g4(ri['product'])}" in t, t
                if eps_lqi is not None:
                    assert f"eps was {g4(eps_rvi)} deg s, the LQI's {g4(eps_lqi)} deg s" in t, t
            out["modulator_rise"] = rise_text
            if model and lqi and sr in "ABCF":
                a, b = rec.metrics[sr]["lqi"]["t_s"], rec.metrics[sr]["lqrvi"]["t_s"]
                later = (a is not None and b is None) or (a is not None and b is not None and (b - a) / a > 0.05)
                if later and abs(eps_rvi) < abs(eps_lqi):
                    out["creep"] = lambda t: "The integral carries the holding voltage" in t
        m_min = min(rec.csv(s, "lqrvi")["m"].min() for s, c in rec.runs if c == "lqrvi")
        brk = max(np.abs(rec.csv(s, "lqrvi")["brk"]).max() for s, c in rec.runs if c == "lqrvi")
        if m_min == 1.0:
            out["modulator_idle"] = lambda t: "m was exactly 1 on every sample" in t
        if brk == 0:
            out["braking_idle"] = lambda t: "brk was 0 on every sample" in t
        else:
            out["braking"] = lambda t, brk=brk: f"|brk| reached {g4(math.degrees(brk))} deg/s^2" in t
        if m_min == 1.0 and brk == 0:
            out["as_lqi"] = lambda t: "ran as an LQI" in t
    for s in "ABCDEF":
        if (s, "lqi") not in rec.runs or (s, "lqrvi") not in rec.runs or missed(rec, s):
            continue
        a, b = rec.metrics[s]["lqi"], rec.metrics[s]["lqrvi"]
        if s in "DE":
            x, y = a["M_p"], b["M_p"]
            if x is None or y is None:
                continue
            rel = (y - x) / x
            word = "alike" if abs(rel) <= 0.05 else "larger" if rel > 0 else "smaller"
            out[f"disturbance:{s}"] = lambda t, w=word, x=x, y=y: w in t and f"M_p {y:.2f} vs {x:.2f} deg" in t
        else:
            x, y = a["t_s"], b["t_s"]
            if x is not None and y is not None:
                rel = (y - x) / x
                word = "settle alike" if abs(rel) <= 0.05 else "later" if rel > 0 else "sooner"
                out[f"settle:{s}"] = lambda t, w=word, x=x, y=y: w in t and f"t_s {y:.2f} vs {x:.2f} s" in t
            else:
                word = {(True, False): "LQ-RVI does not settle", (False, True): "LQI does not settle",
                        (False, False): "neither"}[(x is not None, y is not None)]
                out[f"settle:{s}"] = lambda t, w=word: w in t
    for s in dict.fromkeys(s for s, _ in rec.runs):
        c = next(c for x, c in rec.runs if x == s)
        if missed(rec, s):
            out[f"short:{s}"] = lambda t: "after the run's end" in t
        if s == "B" and model:
            p = rec.rb(s, c, "plant")
            out["mass:B"] = lambda t, p=p: f"m_p = {g4(p['m_p'])} kg at l_p = {g4(p['l_p'])} m" in t
        if s == "E" and not missed(rec, s):
            out["payload:E"] = lambda t: "from t = " in t
        if s == "C":
            std = math.degrees(np.std(rec.csv(s, c)["e_noise"]))
            out["noise:C"] = lambda t, std=std: f"its std is {g4(std)} deg" in t
    return out


def check(rec, args=()):
    want = expected(rec, args)
    assert set(rec.claims) == set(want), (sorted(rec.claims), sorted(want))
    for cid, test in want.items():
        text = rec.claims[cid]["text"]
        assert test(text) is not False, (cid, text)
        assert f"- {text}" in rec.report
    return rec


MATRIX = {
    "article": [],
    "increment, D": ["--rvi-form", "increment", "--scenario", "D"],
    "output modulation, A and C": ["--rvi-form", "output_modulation", "--scenario", "A,C"],
    "rig-like, A and E": ["--plant-model", "rig-like", "--scenario", "A,E"],
    "rig-like, every nonlinearity removed": [
        "--plant-model", "rig-like", "--scenario", "A", "--plant-set", "tau_c=0", "--plant-set", "tau_s=0",
        "--plant-set", "v_db=0", "--plant-set", "gravity=linear", "--controller-set", "encoder_cpr=0",
        "--controller-set", "derivative_source=inputs"],
    "linear with Coulomb friction": ["--plant-set", "tau_c=0.03", "--scenario", "A"],
    "linear with stiction and a dead zone": ["--plant-set", "tau_s=0.05", "--plant-set", "v_db=0.5", "--scenario",
                                             "B"],
    "Kt 0.25, A and B": ["--plant-set", "Kt=0.25", "--scenario", "A,B"],
    "table1": ["--preset", "table1", "--scenario", "A"],
    "short D, E, F": ["--scenario", "D,E,F", "--duration", "20", "--allow-short"],
    "LQI alone, C": ["--controller", "lqi", "--scenario", "C"],
    "Riccati gains": ["--controller-set", "gain_source=riccati", "--scenario", "F"],
    "dirty reference derivative": ["--controller-set", "reference_derivative=dirty", "--controller-set", "tau_r=0.2",
                                   "--scenario", "A"],
}


TUNED = {
    "best": {"q_th": 50.0, "q_thd": 5.0, "q_thdd": 1.0, "q_eps": 60.0, "R": 0.1, "Ka": 0.0, "alpha_max": 0.0,
             "delta_max": 0.0},
    "searched": ["q_th", "q_thd", "q_thdd", "q_eps", "R", "Ka", "alpha_max", "delta_max"],
    "tuned_on": {"preset": "calibrated", "plant_model": "rig-like", "reading": "output_modulation",
                 "master": "jacobi", "trial": "experiment A, 40 s", "overrides": [], "fmi": "FMI 2.0"},
}


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    """Every record of the matrix, run once: the matrix's cases, a tuned file whose optimum
    switched the modulator off, and the rig emulator."""
    recs = {}
    for i, (name, args) in enumerate(MATRIX.items()):
        cwd = tmp_path_factory.mktemp(f"case{i}")
        recs[name] = (run(cwd, *args), Record(cwd / "out"), args)
    cwd = tmp_path_factory.mktemp("tuned")
    (cwd / "best.json").write_text(json.dumps(TUNED))
    recs["tuned, modulator off"] = (run(cwd, "--controller-params", "best.json", "--scenario", "A"),
                                    Record(cwd / "out"), [])
    from test_hardware_day import RIG_SETTINGS, Rig
    cwd = tmp_path_factory.mktemp("rig")
    emu = Rig("emulator", cwd)
    try:
        recs["rig emulator"] = (run(cwd, "--plant", "rig", "--port", emu.port, "--scenario", "A", "--controller",
                                    "lqi", "--view", "lines", "--duration", "2", *RIG_SETTINGS), Record(cwd / "out"), [])
    finally:
        emu.close()
    return recs


@pytest.mark.parametrize("name", [*MATRIX, "tuned, modulator off", "rig emulator"])
def test_every_claim_holds_on_its_run_and_none_is_missing(records, name):
    _, rec, args = records[name]
    check(rec, args)
    # What the FMUs reported is what was asked for.
    for i, a in enumerate(args):
        if a == "--plant-set":
            k, v = args[i + 1].split("=")
            for s, c in rec.runs:
                got = rec.rb(s, c, "plant")[k]
                assert (got == v) if isinstance(got, str) else got == pytest.approx(float(v))
    if "--rvi-form" in args:
        assert rec.config["reading"] == args[args.index("--rvi-form") + 1]


# Every claim family the run report has; "gains", "reading", "sensor", "settle" and
# "disturbance" are written whenever their laws ran and vary in their wording instead.
FAMILIES = {"plant", "rig", "master", "actuator", "calibrated", "graded", "not_graded", "stiction", "modulator_rise",
            "creep", "modulator_idle", "braking_idle", "braking", "as_lqi", "short", "mass", "payload", "noise",
            "tuned", "reading", "link", "model_fit"}


def test_the_matrix_makes_every_predicate_both_true_and_false(records):
    """A claim whose predicate never becomes false in the matrix is untested (CLAIMS.md)."""
    seen = {f: [n for n, (_, rec, _) in records.items() if f in {c.split(":")[0] for c in rec.claims}]
            for f in FAMILIES}
    never = [f for f, names in seen.items() if not names]
    always = [f for f, names in seen.items() if len(names) == len(records)]
    assert not never and not always, (never, always)


def test_a_tuned_file_with_the_modulator_off_says_its_lq_rvi_is_an_lqi(records, tmp_path):
    """A tuned optimum with alpha_max = 0 and Ka = 0: the run says, from m and brk, that its
    LQ-RVI ran as an LQI with retuned Q and R, and that the LQI it is compared with is untuned;
    the record lists as "(tuned)" only what the search varied, the gain source by its item."""
    r, rec, _ = records["tuned, modulator off"]
    cfg = rec.config
    # The tuned-on context applies: rig-like, output modulation, Jacobi; not graded (tuned).
    assert cfg["plant_model"] == "rig-like" and cfg["reading"] == "output_modulation" and cfg["master"] == "jacobi"
    assert {"modulator_idle", "braking_idle", "as_lqi", "tuned"} <= set(rec.claims)
    assert "an LQI with retuned Q and R" in rec.claims["as_lqi"]["text"]
    assert "untuned LQI" in rec.claims["tuned"]["text"]
    tuned = [o for o in cfg["overrides"] if o.endswith("(tuned)")]
    assert sorted(o.split("=")[0] for o in tuned) == sorted(f"lqrvi.{k}" for k in TUNED["searched"])
    assert "lqrvi.gain_source=riccati (from the tuned file)" in cfg["overrides"]
    assert any(o.startswith("lqrvi.Kt=") and o.endswith("(from the tuned file)") for o in cfg["overrides"])
    # The header lists the overrides once, short.
    header = next(line for line in r.stdout.splitlines() if line.startswith("Run: "))
    assert header.count("lqrvi.q_th=") == 1 and "lqrvi.q_th=50 (tuned)" in header
    # An explicit option that contradicts the file is refused with the reason; one that agrees runs.
    (tmp_path / "best.json").write_text(json.dumps(TUNED))
    bad = run(tmp_path, "--controller-params", "best.json", "--plant-model", "linear", ok=False)
    assert bad.returncode != 0 and "--plant-model linear contradicts best.json" in bad.stderr, bad.stderr
    bad = run(tmp_path, "--controller-params", "best.json", "--controller-set", "alpha_max=5", ok=False)
    assert bad.returncode != 0 and "best.json sets alpha_max" in bad.stderr, bad.stderr
    run(tmp_path, "--controller-params", "best.json", "--rvi-form", "output_modulation", "--scenario", "A")


def test_the_rig_run_claims_only_what_a_rig_run_can_show(records):
    _, rec, _ = records["rig emulator"]
    assert "rig" in rec.claims and "plant" not in rec.claims and "actuator" not in rec.claims
