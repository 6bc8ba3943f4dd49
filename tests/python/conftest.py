"""Shared fixtures: where the packaged FMUs and the golden files are."""

import os
import pathlib

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
GOLDEN = pathlib.Path(os.environ.get("VTOL_GOLDEN_DIR", ROOT.parent / "shared" / "golden"))


def fmu_path(name):
    """A packaged FMU; fails (never skips) when it has not been built."""
    p = DIST / f"{name}.fmu"
    assert p.exists(), f"{p} missing: run `cargo run --release -p fmu-build -- build`"
    return str(p)


class Golden:
    """A golden CSV: `# key = value` parameters, a header line, rows of doubles."""

    def __init__(self, name):
        self.params = {}
        lines = (GOLDEN / name).read_text().splitlines()
        body = []
        for line in lines:
            if line.startswith("#"):
                if "=" in line:
                    k, v = line[1:].split("=", 1)
                    self.params[k.strip()] = v.strip()
            else:
                body.append(line)
        self.columns = body[0].split(",")
        self.data = np.array([[float(x) for x in r.split(",")] for r in body[1:] if r.strip()])

    def __getitem__(self, col):
        return self.data[:, self.columns.index(col)]

    def param(self, name):
        return float(self.params[name])


@pytest.fixture
def golden():
    return Golden
