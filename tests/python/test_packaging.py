"""What an FMU carries to a user's machine (issue 17): portable binaries (glibc 2.17 at most,
stripped, bit-identical results), documentation/index.html generated from the declarations,
model.png, and archives that are the same bytes for the same sources."""

import json
import re
import struct
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from lxml import etree

from conftest import DIST, FMUS, PORTABLE, ROOT, Golden, Slave, fmu_path
from test_plant_fmpy import CASES, GOLDEN_COLS

RUNNER = ROOT / "target" / "release" / "fmu-build"
XHTML = "{http://www.w3.org/1999/xhtml}"


def extract_so(name, build, tmp_path):
    with zipfile.ZipFile(fmu_path(name, build)) as z:
        return z.extract(f"binaries/linux64/{name}.so", tmp_path / build)


def glibc_versions(so):
    out = subprocess.run(["objdump", "-T", so], capture_output=True, text=True, check=True).stdout
    return sorted({tuple(int(x) for x in v.split(".")) for v in re.findall(r"GLIBC_([0-9.]+)", out)})


@pytest.mark.parametrize("name", FMUS)
def test_portable_binaries_need_glibc_2_17_at_most(name, tmp_path):
    versions = glibc_versions(extract_so(name, "portable", tmp_path))
    assert versions and max(versions) <= (2, 17), versions
    # The host build is what the machine's toolchain gives (2.34 here): the reason for --portable.
    assert glibc_versions(extract_so(name, "host", tmp_path))


@pytest.mark.parametrize("name", FMUS)
def test_portable_fmi3_binaries_need_glibc_2_17_at_most_and_are_stripped(name, tmp_path):
    path = PORTABLE / "fmi3" / f"{name}.fmu"
    assert path.exists(), f"{path} missing: `fmu-build build --portable --out target/dist-portable`"
    with zipfile.ZipFile(path) as z:
        so = z.extract(f"binaries/x86_64-linux/{name}.so", tmp_path)
    versions = glibc_versions(so)
    assert versions and max(versions) <= (2, 17), versions
    sections = subprocess.run(["objdump", "-h", so], capture_output=True, text=True, check=True).stdout
    assert ".symtab" not in sections and ".debug_info" not in sections


@pytest.mark.parametrize("build", ["host", "portable"])
@pytest.mark.parametrize("name", FMUS)
def test_binaries_are_stripped_of_their_local_symbols(name, build, tmp_path):
    sections = subprocess.run(["objdump", "-h", extract_so(name, build, tmp_path)], capture_output=True,
                              text=True, check=True).stdout
    assert ".symtab" not in sections and ".debug_info" not in sections
    assert ".dynsym" in sections


def plant_run(build, file, params, cols):
    """A golden file's voltage sequence through AeroPendulum.fmu of `build`."""
    g = Golden(file)
    T = g.param("T")
    s = Slave("AeroPendulum", f"golden-{build}", build=build)
    s.start(params)
    out = []
    for k, v in enumerate(g["V"]):
        out.append(s.get(cols))
        s.fmu.setReal([s.vrs["u"]], [v])
        s.fmu.doStep(k * T, T)
    s.close()
    return np.array(out)


@pytest.mark.parametrize("file,params,cols,relative", CASES, ids=[c[0] for c in CASES])
def test_portable_plant_gives_bit_identical_golden_results(file, params, cols, relative):
    host, portable = plant_run("host", file, params, cols), plant_run("portable", file, params, cols)
    assert host.shape[0] > 100
    assert host.tobytes() == portable.tobytes()
    g = Golden(file)
    for j, col in enumerate(GOLDEN_COLS.get(cols[2], ["theta", "thetadot", "thetaddot"])):
        scale = max(np.abs(g[col]).max(), 1e-300) if relative else 1.0
        assert np.abs(portable[:, j] - g[col]).max() / scale <= 1e-12, f"{file} {col}"


def test_portable_fmus_give_bit_identical_a_to_f_runs(tmp_path):
    outs = {}
    for build, dist in [("host", DIST), ("portable", PORTABLE)]:
        out = tmp_path / build
        r = subprocess.run([str(RUNNER), "run", "--dist", str(dist), "--out", str(out)], capture_output=True,
                           text=True)
        assert r.returncode == 0, r.stdout + r.stderr
        outs[build] = out
    assert (outs["host"] / "metrics.json").read_bytes() == (outs["portable"] / "metrics.json").read_bytes()
    for scenario in "ABCDEF":
        for c in ["lqi", "lqrvi"]:
            a = (outs["host"] / scenario / f"{c}.csv").read_bytes()
            assert a == (outs["portable"] / scenario / f"{c}.csv").read_bytes(), f"{scenario} {c}"
    assert json.loads((outs["host"] / "metrics.json").read_text())["A"]["lqi"]["E_ss"] > 0


def documentation(name, build="host"):
    with zipfile.ZipFile(fmu_path(name, build)) as z:
        assert "documentation/index.html" in z.namelist()
        return z.read("documentation/index.html")


@pytest.mark.parametrize("name", FMUS)
def test_documentation_is_valid_html_and_lists_the_model_descriptions_variables(name, tmp_path):
    html = documentation(name)
    assert html == documentation(name, "portable")
    root = etree.fromstring(html)  # well-formed XHTML: an XML parser reads it
    assert root.tag == f"{XHTML}html"
    page = tmp_path / "index.html"
    page.write_bytes(html)
    r = subprocess.run(["xmllint", "--html", "--noout", str(page)], capture_output=True, text=True)
    assert r.returncode == 0 and r.stderr == "", r.stderr  # and the HTML parser without a warning
    assert root.find(f".//{XHTML}h1").text == name
    rows = root.findall(f".//{XHTML}table[@id='variables']/{XHTML}tr")[1:]
    table = [tuple("".join(r[i].itertext()) for i in range(5)) for r in rows]
    md = read_model_description(fmu_path(name))
    assert [t[0] for t in table] == [v.name for v in md.modelVariables]
    for (vname, causality, kind, bounds, start), v in zip(table, md.modelVariables):
        assert causality == v.causality, vname
        if v.type == "Real" and v.unit:
            assert kind.split(" ")[0] == v.unit, vname
        # The declared range: the XML's min (the page says "(" where the model refuses min itself).
        if v.type in ("Real", "Integer") and v.min is not None:
            assert bounds[0] in "[(" and float(bounds[1:].split(",")[0]) == float(v.min), (vname, bounds)
        if v.start is not None and v.type == "Real":
            assert float(start) == float(v.start), vname
    text = "".join(root.itertext())
    if name == "RigAdapter":
        assert "Faults" in text and "STOP" in text and "watchdog" in text
    if name == "LqRviController":
        assert "eps[k]" in text and "never revised" in text


@pytest.mark.parametrize("name", FMUS)
def test_model_png_is_a_picture_the_same_in_every_build(name):
    icons = []
    for build in ["host", "portable"]:
        with zipfile.ZipFile(fmu_path(name, build)) as z:
            icons.append(z.read("model.png"))
    png = icons[0]
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", png[16:24])
    assert (width, height) == (128, 128)
    assert icons[0] == icons[1]


def test_archives_are_the_same_bytes_for_the_same_sources(tmp_path):
    """Packing again (same sources, binaries already built) gives dist/'s archives exactly."""
    r = subprocess.run([str(RUNNER), "build", "--out", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    for name in FMUS:
        assert (tmp_path / f"{name}.fmu").read_bytes() == (DIST / f"{name}.fmu").read_bytes(), name
        assert (tmp_path / "fmi3" / f"{name}.fmu").read_bytes() == (DIST / "fmi3" / f"{name}.fmu").read_bytes(), name
    for ssp in ["AeroPendulumLoop.ssp", "AeroPendulumRigLoop.ssp"]:
        assert (tmp_path / ssp).read_bytes() == (DIST / ssp).read_bytes(), ssp
        assert (tmp_path / "fmi3" / ssp).read_bytes() == (DIST / "fmi3" / ssp).read_bytes(), ssp
