"""The C host that the book's step-cost breakdown runs under callgrind
(fmu-build/bench/cycle_host.c): it compiles warning-free and runs set/step/get cycles on the
packaged binaries with the value references the book gives, and a failing call stops it."""

import re
import shutil
import subprocess
import zipfile

import pytest
from fmpy import read_model_description

from conftest import ROOT, fmu_path

SOURCE = ROOT / "fmu-build" / "bench" / "cycle_host.c"
BOOK = ROOT / "docs" / "book" / "src" / "benchmarks.md"


@pytest.fixture(scope="module")
def host(tmp_path_factory):
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.fail("no C compiler (cc) on this machine")
    exe = tmp_path_factory.mktemp("cycle") / "cycle_host"
    out = subprocess.run([cc, "-O2", "-Wall", "-Wextra", "-Werror", "-o", str(exe), str(SOURCE), "-ldl", "-lm"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return exe


def binary(name, tmp_path):
    with zipfile.ZipFile(fmu_path(name)) as z:
        z.extract(f"binaries/linux64/{name}.so", tmp_path)
    return tmp_path / "binaries" / "linux64" / f"{name}.so"


def book_vrs(name):
    """The GUID and value-reference lists of the book's callgrind command for `name`'s library."""
    lib = {"AeroPendulum": "aero_pendulum", "LqRviController": "lq_rvi_controller"}[name]
    m = re.search(rf"lib{lib}_fmu\.so '(\{{[^}}]+\}})' \d+ ([\d,]+) ([\d,]+)", BOOK.read_text())
    assert m, f"the book's command for {name} not found"
    return m.group(1), m.group(2), m.group(3)


@pytest.mark.parametrize("name,inputs,outputs", [
    ("AeroPendulum", ["u", "u_dist", "tau_d"], ["theta", "thetadot", "thetaddot"]),
    ("LqRviController", ["theta_ref", "theta", "thetadot", "thetaddot", "e_noise"], ["u"]),
])
def test_the_book_command_runs_the_named_inputs_and_outputs(host, name, inputs, outputs, tmp_path):
    md = read_model_description(str(fmu_path(name)))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    guid, ins, outs = book_vrs(name)
    assert guid == md.guid
    assert ins == ",".join(str(vr[n]) for n in inputs)
    assert outs == ",".join(str(vr[n]) for n in outputs)
    run = subprocess.run([str(host), str(binary(name, tmp_path)), guid, "2000", ins, outs],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout == ""
    assert re.match(r"2000 cycles, sum of the first output [-+0-9.e]+\n", run.stderr), run.stderr


def test_a_refused_call_stops_the_host(host, tmp_path):
    so = binary("AeroPendulum", tmp_path)
    guid = read_model_description(str(fmu_path("AeroPendulum"))).guid
    # theta (vr 3) is an output: fmi2SetReal refuses it on the first cycle.
    run = subprocess.run([str(host), str(so), guid, "10", "3", "3"], capture_output=True, text=True, timeout=60)
    assert run.returncode == 1
    assert "a call failed at cycle 0" in run.stderr
