"""Every recipe of the README and docs/ works: the Python blocks run, in order within a page
(one namespace, as a reader types them) in a folder with the project's config, and every
``mifluid`` command line of a shell block parses (options renamed or removed would fail)."""

import os
import pathlib
import re
import shlex
import subprocess
import sys

import pytest

from mifluid.apps.cli import _parser

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)


def blocks(page, language):
    return [code for kind, code in BLOCK.findall(page.read_text(encoding="utf-8"))
            if kind == language]


@pytest.mark.parametrize("page", [p for p in PAGES if blocks(p, "python")],
                         ids=lambda p: p.name)
def test_the_python_blocks_run(page, tmp_path, monkeypatch):
    (tmp_path / "config").symlink_to(ROOT / "config")
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": f"docs_{page.stem}"}
    for number, code in enumerate(blocks(page, "python"), start=1):
        exec(compile(code, f"{page.name}, python block {number}", "exec"), namespace)


def command_lines(page):
    """The ``mifluid ...`` lines of a page's shell blocks, comments dropped."""
    for code in blocks(page, "sh"):
        for line in code.replace("\\\n", " ").splitlines():
            words = shlex.split(line, comments=True)
            if words[:1] == ["mifluid"]:
                yield words[1:]


@pytest.mark.parametrize("words", [w for p in PAGES for w in command_lines(p)],
                         ids=lambda w: " ".join(w)[:60])
def test_the_command_lines_parse(words):
    _parser().parse_args(words)


def test_the_readme_s_phenomenon_test_passes_as_a_user_s_test_file(tmp_path):
    """The README's phenomenon test saved as a file outside the project and run with pytest
    from the project's folder (issue 43, item 1): it passes, and its marker is known without
    the project's pytest configuration (mifluid's plugin registers it)."""
    code = next(block for block in blocks(ROOT / "README.md", "python")
                if "@pytest.mark.phenomena" in block)
    (tmp_path / "test_mine.py").write_text(code)
    done = subprocess.run(
        [sys.executable, "-m", "pytest", str(tmp_path / "test_mine.py"), "-q", "-p",
         "no:cacheprovider", "-c", os.devnull, "--rootdir", str(tmp_path),
         "-W", "error::pytest.PytestUnknownMarkWarning"],
        cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert "1 passed" in done.stdout
