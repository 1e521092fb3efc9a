"""Every recipe of the README and docs/ works: the Python blocks run, in order within a page
(one namespace, as a reader types them) in a folder with the project's config, and every
``mifluid`` command line of a shell block parses (options renamed or removed would fail)."""

import pathlib
import re
import shlex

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
