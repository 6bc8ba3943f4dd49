"""The README and the book (docs/book, issue 23.6): mdbook builds it without a warning, every
relative link and anchor resolves, and every shell and Python block runs from the repository's
root against the built dist/ without an error or a warning in its output. Blocks marked `text`
or `console` are shown, not run (they need the rig or take minutes; each has tests of its own).
"""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

BOOK = ROOT / "docs" / "book"
# The study's generated fragments are spliced into study.md (study-readme.md) and the README
# (study-tables.md), and their links are written for where they land: they are checked there.
FRAGMENTS = {BOOK / "src" / "study" / "study-readme.md", BOOK / "src" / "study" / "study-tables.md"}
PAGES = [ROOT / "README.md"] + sorted(p for p in (BOOK / "src").rglob("*.md") if p not in FRAGMENTS)
RUN = {"sh", "bash", "python"}
SHOWN = {"text", "console", "json", "toml"}
FENCE = re.compile(r"^```(.*)$")


def blocks(path):
    """(first line number, info string, code) of every fenced block of a page."""
    out, info, start, code = [], None, 0, []
    for n, line in enumerate(path.read_text().splitlines(), 1):
        m = FENCE.match(line)
        if m and info is None:
            info, start, code = m.group(1).strip(), n, []
        elif m:
            out.append((start, info, "\n".join(code) + "\n"))
            info = None
        elif info is not None:
            code.append(line)
    assert info is None, f"{path}: a block opened at line {start} is never closed"
    return out


def prose(path):
    """The page without its fenced blocks and inline code (links are read from this)."""
    text = re.sub(r"^```.*?^```", "", path.read_text(), flags=re.S | re.M)
    return re.sub(r"`[^`\n]*`", "", text)


def slug(heading):
    """mdBook's id of a heading: lower case, spaces to '-', only alphanumerics, '-' and '_' kept."""
    text = re.sub(r"`", "", heading.strip()).lower()
    return "".join(c for c in text.replace(" ", "-") if c.isalnum() or c in "-_")


def anchors(path):
    text = re.sub(r"^```.*?^```", "", path.read_text(), flags=re.S | re.M)
    return {slug(m.group(1)) for m in re.finditer(r"^#{1,6} (.*)$", text, flags=re.M)}


CASES = [(p, n, info, code) for p in PAGES for n, info, code in blocks(p)]


def test_every_block_says_whether_it_runs():
    bad = [f"{p.relative_to(ROOT)}:{n} ```{info}" for p, n, info, _ in CASES if info not in RUN | SHOWN]
    assert not bad, "blocks without sh/bash/python (run) or text/console/json/toml (shown): " + ", ".join(bad)
    assert sum(info in RUN for _, _, info, _ in CASES) >= 8, "the book runs too few of its blocks"


def test_every_relative_link_and_anchor_resolves():
    bad = []
    for page in PAGES:
        for target in re.findall(r"\]\(([^)\s]+)\)", prose(page)):
            if re.match(r"[a-z]+:", target):
                continue  # http(s), mailto: no network on the test machines
            file, _, anchor = target.partition("#")
            dest = (page.parent / file).resolve() if file else page
            if not dest.exists():
                bad.append(f"{page.relative_to(ROOT)}: {target} (no such file)")
            elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
                bad.append(f"{page.relative_to(ROOT)}: {target} (no such heading)")
    assert not bad, "\n".join(bad)


def test_every_chapter_is_in_the_summary():
    summary = (BOOK / "src" / "SUMMARY.md").read_text()
    listed = {(BOOK / "src" / t).resolve() for t in re.findall(r"\]\(([^)]+\.md)\)", summary)}
    pages = {p.resolve() for p in (BOOK / "src").rglob("*.md") if p.name != "SUMMARY.md" and p not in FRAGMENTS}
    assert pages == listed, f"not in SUMMARY.md: {pages - listed}; missing: {listed - pages}"


def mdbook():
    for p in [os.environ.get("MDBOOK"), ROOT / "target/tools/bin/mdbook"]:
        if p and Path(p).is_file():
            return str(p)
    pytest.fail("mdbook is not installed: tests/run.sh installs it into target/tools (cargo install mdbook)")


def test_the_book_builds_without_a_warning():
    r = subprocess.run([mdbook(), "build", str(BOOK)], capture_output=True, text=True, timeout=300)
    log = r.stdout + r.stderr
    assert r.returncode == 0, log
    assert not re.search(r"\b(WARN|ERROR)\b", log), log
    summary = (BOOK / "src" / "SUMMARY.md").read_text()
    for chapter in re.findall(r"\]\(([^)]+)\.md\)", summary):
        html = ROOT / "target" / "book" / f"{chapter}.html"
        assert html.is_file(), html
    # The FMU reference carries the generated tables, and the benchmarks page BENCHMARKS.md.
    assert "<table>" in (ROOT / "target/book/reference/AeroPendulum.html").read_text()
    assert "{{#include" not in (ROOT / "target/book/benchmarks.html").read_text()


def untracked():
    r = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"], cwd=ROOT, capture_output=True,
                       text=True)
    return set(r.stdout.splitlines()) if r.returncode == 0 else set()


@pytest.mark.parametrize("page,line,info,code", [c for c in CASES if c[2] in RUN],
                         ids=[f"{c[0].relative_to(ROOT)}:{c[1]}" for c in CASES if c[2] in RUN])
def test_every_block_runs_without_an_error_or_a_warning(page, line, info, code):
    before = untracked()
    env = dict(os.environ, PATH=f"{ROOT / '.venv/bin'}:{os.environ['PATH']}", CARGO_TERM_COLOR="never")
    if info == "python":
        cmd = [str(ROOT / ".venv/bin/python"), "-W", "error", "-c", code]
    else:
        cmd = ["bash", "-euo", "pipefail", "-c", code]
    r = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=900)
    out = r.stdout + r.stderr
    assert r.returncode == 0, f"{page.relative_to(ROOT)}:{line} failed:\n{out}"
    assert not re.search(r"warning", out, flags=re.I), f"{page.relative_to(ROOT)}:{line} warned:\n{out}"
    # A block writes only under the ignored out/ (or target/), never beside the sources.
    assert untracked() <= before, f"{page.relative_to(ROOT)}:{line} left files: {untracked() - before}"


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-q"]))
