"""What a user reads names no issue numbers of the project's tracker: the CLI's output
(the strings of cli.py, and the demo's output), the help() text of every public module
(its docstring and those of everything in it), and the docs."""
import importlib
import pkgutil
import pydoc
import re
from pathlib import Path

import lossofload
import pytest

ISSUE = re.compile(r"\bissues?\s*#?\d", re.IGNORECASE)
ROOT = Path(__file__).resolve().parents[1]


def _public_modules():
    for info in pkgutil.walk_packages(lossofload.__path__, "lossofload."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            yield info.name


def _hits(text: str) -> list[str]:
    return [line.strip() for line in text.splitlines() if ISSUE.search(line)]


def test_the_pattern_finds_an_issue_number():
    assert _hits("Elastic ropes (issue 12): 4 falls\nIssue 3; dissertation\nissues #7") == [
        "Elastic ropes (issue 12): 4 falls", "Issue 3; dissertation", "issues #7"]
    assert _hits("the issue of rope slack; 12 issues") == []


def test_the_cli_prints_no_issue_number():
    assert _hits((ROOT / "python" / "lossofload" / "cli.py").read_text()) == []


@pytest.mark.parametrize("name", sorted(_public_modules()))
def test_help_text_names_no_issue_number(name):
    module = importlib.import_module(name)
    assert _hits(pydoc.plain(pydoc.render_doc(module))) == []


@pytest.mark.parametrize("doc", sorted(p.name for p in (ROOT / "docs").glob("*.md")) + ["README.md"])
def test_the_docs_name_no_issue_number(doc):
    path = ROOT / "docs" / doc if doc != "README.md" else ROOT / doc
    assert _hits(path.read_text()) == []
