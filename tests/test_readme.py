"""The README's code runs as written: every ```python block of README.md, executed in
order in one fresh namespace (later blocks may use what earlier ones defined). A block
that raises fails the test, with the README line numbers in the traceback."""
import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parent.parent / "README.md"

_BLOCK = re.compile(r"^```python[ \t]*\n(.*?)^```[ \t]*$", re.DOTALL | re.MULTILINE)


def python_blocks(text: str) -> list[tuple[int, str]]:
    """(first line number, code) of every ```python fenced block, in order."""
    return [(text.count("\n", 0, m.start(1)) + 1, m.group(1)) for m in _BLOCK.finditer(text)]


def test_the_readme_has_python_blocks():
    assert python_blocks(README.read_text(encoding="utf-8")), "README.md has no ```python block"


def test_the_extraction_finds_every_block_in_order():
    text = "intro\n```python\na = 1\n```\ntext\n```\nnot python\n```\n```python\nb = a + 1\n```\n"
    assert python_blocks(text) == [(3, "a = 1\n"), (10, "b = a + 1\n")]


def test_readme_python_blocks_run_as_written(capsys):
    namespace: dict = {"__name__": "__readme__"}
    for line, code in python_blocks(README.read_text(encoding="utf-8")):
        # pad so that tracebacks name README.md at the block's own line numbers
        compiled = compile("\n" * (line - 1) + code, str(README), "exec")
        try:
            exec(compiled, namespace)
        except Exception as exc:  # noqa: BLE001 - any failure of the README's code
            pytest.fail(f"the README's python block at line {line} raised {type(exc).__name__}: {exc}")
    assert capsys.readouterr().out  # the example prints its outcome
